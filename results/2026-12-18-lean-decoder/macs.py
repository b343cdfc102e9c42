# Multiply-adds of one decoder draw, from the layer shapes (norms, softmax and GELU left out).
# t tokens, token width td, width w, L latents, k local points of pd coordinates, K components
# of D dimensions, `blocks` causal blocks, local attention `how`, c rows of the cross-attention
# to the latents computed (the others copied from the row cache).
def macs(t,td,w,L,k,pd,K,D,blocks,how,c):
    w2=w*w; tot=t*td*w
    keysL = L + (k if how=='joint' else 0)
    tot += c*(w2 + 2*keysL*w + w2 + 4*w2)
    if k: tot += k*((pd+1)*w + w2) + k*2*w2
    if how=='separate': tot += t*(w2+2*k*w+w2+4*w2)
    if how=='newest': tot += 1*(w2+2*k*w+w2+4*w2)
    for b in range(blocks):
        if b+1<blocks: tot += t*(3*w2+w2+4*w2) + t*t*w
        else: tot += t*2*w2 + (w2+w2+4*w2) + 2*t*w
    tot += 2*(w2+w*K*D) + ((w2+w*K) if K>1 else 0)
    return tot
print('rigid shipped, no cache', macs(6,4,64,32,8,2,4,3,1,'separate',6))
print('rigid shipped, target cached', macs(6,4,64,32,8,2,4,3,1,'separate',5))
print('rigid lean, 1 new row', macs(6,4,64,32,8,2,4,3,1,'newest',1))
print('snake shipped', macs(6,8,64,32,16,2,1,5,2,'joint',6))
print('snake lean, 1 new row', macs(6,8,64,32,16,2,1,5,1,'newest',1))
print('rigid 16pt sep no cache', macs(6,4,64,32,16,2,4,3,1,'separate',6))

# Held-out NLL of the four rigid models on RRT* demonstrations of the validation set (made on a
# copy, so the set itself keeps only its certificates), and in-sample on the first 20 workspaces
# of rigid-train. Needs the Python package (pip install ./python) and the release binary.
S=${SILRRT:-/tmp/silrrt-exp}
cd /work/main
rm -rf /tmp/rv /tmp/rt && cp -r data/sets/rigid-validation /tmp/rv && $S demos --set /tmp/rv
mkdir -p /tmp/rt && for w in $(seq -f "ws-%04g" 0 19); do cp -r data/sets/rigid-train/$w /tmp/rt/; done
M="shipped=assets/models/rigid a1=out/rigid-anneal-a1 a2=out/rigid-anneal-a2 B=out/rigid-cosine"
P=results/2026-12-23-rigid-cosine/heldout/heldout_nll.py
echo "validation demonstrations (held out)"; python3 $P /tmp/rv $M
echo "rigid-train, workspaces 0-19 (in sample)"; python3 $P /tmp/rt $M

"""The NLL of rigid models on RRT* demonstrations of a set (held out: the validation set's).

For every demonstration (both directions, as training shows them), every transition: the
negative log-likelihood of the next waypoint under the model's mixture for the branch so far and
the path's far end as the target, in configuration space (heading difference wrapped). Prints
the mean per model; differences between models are what matter (the training loss is on scaled
offsets, a constant shift away).
"""
import json, math, os, sys
import numpy as np
import silrrt

set_dir = sys.argv[1]
models = sys.argv[2:]
problems = []
for ws in sorted(os.listdir(set_dir)):
    if not ws.startswith("ws-"):
        continue
    demos = json.load(open(f"{set_dir}/{ws}/demos.json"))["demos"]
    for d in demos:
        scene = silrrt.Scene.load(f"{set_dir}/{ws}/scene-{d['scenario']:02d}.json")
        problems.append((scene, np.array(d["path"])))

def nll(mix, x, newest):
    w, mu, sd = mix["weights"], mix["means"], mix["stds"]
    diff = x[None, :] - mu
    diff[:, 2] = (diff[:, 2] + math.pi) % (2 * math.pi) - math.pi
    logp = -0.5 * (diff / sd) ** 2 - np.log(sd) - 0.5 * math.log(2 * math.pi)
    comp = np.log(w) + logp.sum(axis=1)
    m = comp.max()
    return -(m + math.log(np.exp(comp - m).sum()))

for spec in models:
    name, path = spec.split("=")
    model = silrrt.Model(path=path)
    total, n = 0.0, 0
    for scene, p in problems:
        for path_dir in (p, p[::-1]):
            target = path_dir[-1]
            for i in range(len(path_dir) - 1):
                mix = model.mixture(scene, target, path_dir[: i + 1])
                if len(mix["weights"]) == 0:
                    continue
                total += nll(mix, path_dir[i + 1], path_dir[i])
                n += 1
    print(f"{name}: NLL {total / n:.3f} over {n} transitions", flush=True)

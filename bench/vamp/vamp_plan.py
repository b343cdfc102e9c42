"""Plans one silrrt scene file (point3d) with VAMP's sphere robot.

    python3 bench/vamp/vamp_plan.py SCENE PLANNER SEEDS PATHS_JSONL

PLANNER is `rrtc` (RRT-Connect) or `aorrtc` (AORRTC with `optimize` off:
its first solution, which it simplifies). The robot is VAMP's `sphere` at a tiny radius, bounded by the
scene's bounds; boxes become `vamp.Cuboid` (centre, XYZ Euler angles, half
extents) and balls `vamp.Sphere`. Prints one CSV line per run
(`scene,planner,seed,solved,time_ms,cost,checks`; VAMP does not count
collision checks) and appends each solution path to PATHS_JSONL as one JSON
line, for `silrrt check SCENE --paths PATHS_JSONL`. The time is VAMP's own
(`PlanningResult.nanoseconds`), in one process for all seeds.
"""
import json
import math
import sys

import vamp

# Small enough to be a point at these scales (the workspace is 32 wide).
RADIUS = 1e-4
# silrrt's step (PlanSettings::default, docs/protocol.md section 3).
RANGE = 2.0


def environment(scene):
    env = vamp.Environment()
    for ob in scene["obstacles"]:
        if "box" in ob:
            b = ob["box"]
            env.add_cuboid(vamp.Cuboid(b["center"], b.get("rotation", [0.0, 0.0, 0.0]), b["half_extents"]))
        elif "ball" in ob:
            s = ob["ball"]
            env.add_sphere(vamp.Sphere(s["center"], s["radius"]))
        else:
            raise SystemExit(f"unknown obstacle {ob}")
    return env


def main():
    scene_path, planner, seeds, paths_out = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
    scene = json.load(open(scene_path))
    if scene["robot"]["kind"] != "point3d":
        raise SystemExit(f"{scene_path}: VAMP's sphere robot is the 3D point; this is {scene['robot']['kind']}")
    vamp.sphere.set_lows(scene["bounds"]["min"])
    vamp.sphere.set_highs(scene["bounds"]["max"])
    vamp.sphere.set_radius(RADIUS)
    env = environment(scene)
    if planner == "rrtc":
        settings, plan = vamp.RRTCSettings(), vamp.sphere.rrtc
    elif planner == "aorrtc":
        settings, plan = vamp.AORRTCSettings(), vamp.sphere.aorrtc
        settings.optimize = False
        settings.rrtc.range = RANGE
    else:
        raise SystemExit(f"unknown planner {planner}")
    if hasattr(settings, "range"):
        settings.range = RANGE
    rng = vamp.sphere.xorshift()
    start, goal = scene["start"], scene["goal"]
    with open(paths_out, "a") as paths:
        for seed in range(seeds):
            # One generator for all runs: run k continues its stream.
            result = plan(start, goal, env, settings, rng)
            ms = result.nanoseconds / 1e6
            cost = float("nan")
            if result.solved:
                waypoints = [[float(v) for v in q] for q in result.path.numpy()]
                # VAMP plans in float32: its path starts and ends at the
                # start and goal rounded to float32 (1e-6 off at these
                # scales). The audit wants the scene's own start, so the ends
                # are put back; the edges from them are audited like the rest.
                waypoints[0], waypoints[-1] = list(start), list(goal)
                cost = sum(math.dist(a, b) for a, b in zip(waypoints, waypoints[1:]))
                paths.write(json.dumps(waypoints) + "\n")
            print(f"{scene_path},vamp-{planner},{seed},{int(result.solved)},{ms},{cost},")


if __name__ == "__main__":
    main()

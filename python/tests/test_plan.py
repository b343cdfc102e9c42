"""Plans: every planner's path passes the independent audit, results have numpy shapes, bad
arguments raise, the shipped model plans, and plans run in parallel threads."""

import concurrent.futures
import pickle
import threading

import numpy as np
import pytest

import silrrt
from conftest import ROOT, SCENES

CLASSIC = ["rrt", "rrt-star", "birrt-star", "rrt-connect"]


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.stem)
@pytest.mark.parametrize("planner", CLASSIC)
def test_classic_plans_are_valid(path, planner):
    s = silrrt.Scene.load(str(path))
    r = silrrt.plan(s, planner, seed=3, max_samples=20_000)
    assert r.solved, r
    assert r.path.shape[1] == s.dims and r.path.dtype == np.float64
    assert np.allclose(r.path[0], s.start)
    assert silrrt.validate(s, r.path) is None
    assert r.cost > 0 and r.samples > 0 and r.collision_checks > 0 and r.nodes > 1 and r.time_ms > 0
    # The same seed gives the same plan.
    again = silrrt.plan(str(path), planner, seed=3, max_samples=20_000)
    assert np.array_equal(again.path, r.path) and again.samples == r.samples


def test_an_unsolved_plan_has_an_empty_path():
    s = silrrt.Scene.load(str(ROOT / "scenes" / "2d-two-rooms.json"))
    r = silrrt.plan(s, "rrt", seed=0, max_samples=1)
    assert not r.solved and r.cost is None and r.path.shape == (0, 2)


@pytest.mark.parametrize("planner", ["sil-rrt-star", "sil-rrt-star-paper"])
def test_the_shipped_model_plans_valid_paths(planner):
    for path in SCENES:
        s = silrrt.Scene.load(str(path))
        r = silrrt.plan(s, planner, seed=0, max_samples=20_000)
        assert r.solved and r.planner == planner, (path, r)
        assert silrrt.validate(s, r.path) is None


def test_sil_connect_plans_on_the_clock():
    s = silrrt.Scene.load(str(ROOT / "scenes" / "snake-gap.json"))
    # Within its uniform draws it is RRT-Connect, plan for plan.
    b = silrrt.plan(s, "rrt-connect", seed=1, time_limit_ms=5000)
    a = silrrt.plan(s, "sil-connect", seed=1, time_limit_ms=5000, uniform_first=b.samples)
    assert a.solved and silrrt.validate(s, a.path) is None
    assert np.array_equal(a.path, b.path) and a.samples == b.samples
    # With no uniform draws first it runs the network from the first draw.
    c = silrrt.plan(s, "sil-connect", seed=1, time_limit_ms=5000, uniform_first=0)
    assert c.solved and silrrt.validate(s, c.path) is None
    assert c.samples != b.samples or not np.array_equal(c.path, b.path)
    with pytest.raises(silrrt.PlanError, match="--time-limit-ms"):
        silrrt.plan(s, "sil-connect", time_limit_ms=-1)


def test_a_model_object_plans_and_gives_its_mixture():
    s = silrrt.Scene.load(str(ROOT / "scenes" / "rigid-slot.json"))
    m = silrrt.Model(env="rigid")
    r = silrrt.plan(s, "sil-rrt-star", seed=1, model=m, max_samples=20_000)
    assert r.solved and silrrt.validate(s, r.path) is None
    mix = m.mixture(s, s.goal, np.stack([s.start]))
    k = m.components
    assert mix["weights"].shape == (k,) and mix["means"].shape == (k, 3) and mix["stds"].shape == (k, 3)
    assert abs(mix["weights"].sum() - 1.0) < 1e-9 and (mix["stds"] > 0).all()
    assert m.mixture(s, s.goal, np.zeros((0, 3)))["weights"].shape == (0,)
    called = m(s, s.goal, [s.start])
    assert all(np.array_equal(called[k], mix[k]) for k in ("weights", "means", "stds"))
    assert pickle.loads(pickle.dumps(m)).path == m.path


def test_bridge_draws_count_their_collision_checks():
    """Without obstacles a bridge test's 50 tries each find a free configuration,
    so every draw tests 50 of its own, which the plan counts."""
    d = silrrt.Scene.load(str(ROOT / "scenes" / "2d-forest.json")).to_dict()
    d["obstacles"] = []
    s = silrrt.Scene.from_dict(d)
    r = silrrt.plan(s, "birrt-star+bridge", seed=0, max_samples=30)
    assert r.planner == "birrt-star+bridge"
    assert r.samples >= 1 and r.collision_checks >= 50 * r.samples
    same = silrrt.plan(s, "birrt-star", seed=0, max_samples=30, sampler="bridge")
    assert same.collision_checks == r.collision_checks
    assert silrrt.plan(s, "birrt-star", seed=0, max_samples=30).collision_checks < 50 * r.samples


def test_events_are_records():
    s = silrrt.Scene.load(str(SCENES[0]))
    r = silrrt.plan(s, "birrt-star", seed=0, events=True)
    assert isinstance(r.events, list) and len(r.events) > r.samples
    assert silrrt.plan(s, "birrt-star", seed=0).events is None
    assert r.progress.shape == (1, 2)


def test_bad_arguments_raise(tmp_path):
    s = silrrt.Scene.load(str(SCENES[0]))
    with pytest.raises(silrrt.PlanError, match="unknown planner `birrt`"):
        silrrt.plan(s, "birrt")
    with pytest.raises(silrrt.PlanError, match="rrt grows one"):
        silrrt.plan(s, "rrt+learned")
    with pytest.raises(silrrt.PlanError, match="--step-size"):
        silrrt.plan(s, "rrt", step_size=-1.0)
    with pytest.raises(silrrt.PlanError, match="stepsize: not a plan option; expected one of .*step_size"):
        silrrt.plan(s, "rrt", stepsize=1.0)
    with pytest.raises(silrrt.PlanError, match="--draw uniform-mix"):
        silrrt.plan(s, "sil-rrt-star", draw=["uniform-mix=2.0"])
    with pytest.raises(silrrt.PlanError, match="--draw max-widening"):
        silrrt.plan(s, "sil-rrt-star", draw=["max-widening=0.5"])
    with pytest.raises(silrrt.PlanError, match="--draw free-draw-tries"):
        silrrt.plan(s, "sil-rrt-star", draw=["free-draw-tries=0"])
    with pytest.raises(silrrt.PlanError, match="--draw mixture-draws"):
        silrrt.plan(s, "sil-rrt-star", draw=["mixture-draws=0"])
    with pytest.raises(silrrt.PlanError, match="expected KEY=VALUE"):
        silrrt.plan(s, "sil-rrt-star", draw=["tries=3"])
    with pytest.raises(silrrt.PlanError, match="unknown variant `fast`"):
        silrrt.plan(s, "sil-rrt-star", draws="fast")
    with pytest.raises(silrrt.PlanError, match="--bridge-sigma.*positive"):
        silrrt.plan(s, "birrt-star+bridge", bridge_sigma=0.0)
    assert silrrt.plan_options()["draws"] == "default"
    with pytest.raises(silrrt.ModelError, match=str(tmp_path)):
        silrrt.plan(s, "sil-rrt-star", model=str(tmp_path))
    (tmp_path / "model.json").write_text("{ corrupt")
    with pytest.raises(silrrt.ModelError, match="model.json"):
        silrrt.Model(path=str(tmp_path))
    with pytest.raises(silrrt.ModelError, match="cannot plan for a 2d scene"):
        silrrt.plan(s, "sil-rrt-star", model=silrrt.Model(env="3d"))


def test_the_gil_is_released_while_planning():
    """While a long plan runs on another thread, this thread keeps running Python."""
    s = silrrt.Scene.load(str(ROOT / "scenes" / "rigid-warehouse.json"))
    done = threading.Event()
    ticks = 0

    def work():
        silrrt.plan(s, "rrt-star", seed=0, max_samples=3000, anytime=True)
        done.set()

    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():
        ticks += 1
    t.join()
    assert ticks > 1000, ticks


def test_a_thread_pool_gives_the_same_plans():
    # The speed-up itself is measured by bench/python/threads.py, not here:
    # a timed test fails on a busy machine.
    s = silrrt.Scene.load(str(ROOT / "scenes" / "rigid-warehouse.json"))
    seeds = list(range(12))

    def one(seed):
        return silrrt.plan(s, "rrt-star", seed=seed, max_samples=3000, anytime=True).cost

    alone = [one(k) for k in seeds]
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        pooled = list(pool.map(one, seeds))
    assert pooled == alone

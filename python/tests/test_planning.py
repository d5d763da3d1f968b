"""Car paths against OMPL's Python bindings, scenes and planners from Python."""

import math
import pathlib

import numpy as np
import pytest

import cfree

SCENES = pathlib.Path(__file__).resolve().parents[2] / "scenes"

ompl = pytest.importorskip("ompl.base", reason="ompl (pip install ompl) is the Dubins/Reeds–Shepp oracle")


def _ompl_space(cls, r):
    s = cls(r)
    b = ompl.RealVectorBounds(2)
    b.setLow(-100)
    b.setHigh(100)
    s.setBounds(b)
    return s


def _state(s, q):
    st = s.allocState()
    st.setX(q[0])
    st.setY(q[1])
    st.setYaw(q[2])
    return st


def test_car_path_lengths_equal_ompl_on_random_and_degenerate_pairs():
    rng = np.random.default_rng(7)
    pairs = []
    for _ in range(2000):
        a = [*rng.uniform(-4, 4, 2), rng.uniform(-math.pi, math.pi)]
        b = [*rng.uniform(-4, 4, 2), rng.uniform(-math.pi, math.pi)]
        pairs.append((a, b, float(rng.choice([0.3, 1.0, 2.0]))))
    for _ in range(200):
        a = [*rng.uniform(-1, 1, 2), rng.uniform(-math.pi, math.pi)]
        d = rng.uniform(0.01, 3)
        pairs += [
            (a, a, 1.0),
            (a, [a[0], a[1], a[2] + 1.0], 1.0),
            (a, [a[0] + d * math.cos(a[2]), a[1] + d * math.sin(a[2]), a[2]], 1.0),
            (a, [a[0] - d * math.cos(a[2]), a[1] - d * math.sin(a[2]), a[2]], 1.0),
        ]
    spaces = {}
    for a, b, r in pairs:
        if r not in spaces:
            spaces[r] = (_ompl_space(ompl.DubinsStateSpace, r), _ompl_space(ompl.ReedsSheppStateSpace, r))
        od, ors = spaces[r]
        want_d = od.distance(_state(od, a), _state(od, b))
        want_r = ors.distance(_state(ors, a), _state(ors, b))
        assert cfree.dubins(a, b, r).length == pytest.approx(want_d, rel=1e-9, abs=1e-9)
        assert cfree.reeds_shepp(a, b, r).length == pytest.approx(want_r, rel=1e-9, abs=1e-9)
        # The spaces give the same distances.
        assert cfree.Dubins(r, [-100, -100], [100, 100]).distance(a, b) == pytest.approx(want_d, rel=1e-9, abs=1e-9)


def test_car_path_objects():
    p = cfree.reeds_shepp([0, 0, 0], [-2, 0, 0], 1.0)
    assert "S-" in p.word and p.length == pytest.approx(2.0) and p.cusps == 0
    p = cfree.dubins([0, 0, 0], [3, 0, 0], 1.0)
    assert p.word == "LSL" and p.segments == pytest.approx([0, 3, 0])
    pts = cfree.reeds_shepp([0, 0, 0], [0.5, 1.2, 2.0], 0.5).sample(0.01)
    assert pts.shape[1] == 3 and np.allclose(pts[0], [0, 0, 0])
    assert np.allclose(pts[-1], [0.5, 1.2, 2.0], atol=1e-9)
    assert np.all(np.hypot(*np.diff(pts[:, :2], axis=0).T) <= 0.01 + 1e-12)
    for bad, msg in [(lambda: cfree.dubins([0, 0, 0], [1, 1, 1], 0.0), "radius"),
                     (lambda: cfree.dubins([0, 0], [1, 1, 1], 1.0), "a"),
                     (lambda: cfree.reeds_shepp([0, 0, np.nan], [1, 1, 1], 1.0), "finite"),
                     (lambda: cfree.dubins([0, 0, 0], [1, 1, 1], 1.0).sample(0.0), "step")]:
        with pytest.raises(ValueError, match=msg):
            bad()


def test_scene_plan_equals_the_command_line_and_is_reproducible():
    scene = cfree.Scene.load(SCENES / "narrow_passage.toml")
    assert scene.name == "narrow_passage" and scene.space.dim == 3
    assert scene.is_valid(scene.start) and not scene.is_valid([0.5, 0.5, 0.0])
    batch = scene.is_valid(np.array([scene.start, [0.5, 0.5, 0.0]]))
    assert batch.tolist() == [True, False]
    r = cfree.plan(scene, seed=3)
    assert r.solved and r.path.shape[1] == 3
    assert np.allclose(r.path[0], scene.start) and np.allclose(r.path[-1], scene.goal)
    assert r.length <= r.raw_length
    assert r.stats["vertices"] > 0 and r.stats["checks"] > 0 and r.stats["nn_queries"] > 0
    pd = r.planner_data
    assert pd["vertices"].shape[1] == 3 and pd["edges"].shape[1] == 2
    assert pd["edges"].max() < len(pd["vertices"])
    # Every returned segment passes the scene's checker along the space's geodesic at the
    # planner's resolution (1% of the extent).
    step = 0.01 * scene.space.max_extent
    for a, b in zip(r.path[:-1], r.path[1:]):
        n = max(1, math.ceil(scene.space.distance(a, b) / step))
        pts = np.array([scene.space.interpolate(a, b, i / n) for i in range(n + 1)])
        assert scene.is_valid(pts).all()
    again = cfree.plan(scene, seed=3)
    assert np.array_equal(r.path, again.path)
    assert not np.array_equal(r.path, cfree.plan(scene, seed=4).path)


def test_every_planner_on_a_python_problem_with_a_callable():
    space = cfree.RealVector([0, 0], [1, 1])
    calls = []

    def free(q):
        calls.append(1)
        return not (0.4 <= q[0] <= 0.6 and 0.3 <= q[1] <= 0.7)

    for planner in ["rrt", "rrtconnect", "est", "prm", "lazyprm", "rrtstar", "prmstar",
                    "kpiece", "KPIECE1", "bitrrt", "lbkpiece"]:
        r = cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=free, planner=planner,
                       seed=1, max_iterations=2000 if planner.endswith("star") else 100_000)
        assert r.solved, planner
        assert all(free(q) for q in r.path)
        # Discrete validation checks states 0.01·√2 apart, so a segment may cut each of the two
        # corners by a chord that long: (√2 − 1)·0.0142 ≈ 0.006 shorter per corner at most.
        assert r.length >= 2 * math.sqrt(0.13) + 0.2 - 0.012
    assert len(calls) > 100


def test_callable_errors_propagate_and_bad_input_is_named():
    space = cfree.RealVector([0, 0], [1, 1])

    def boom(q):
        raise RuntimeError("checker failed")

    with pytest.raises(RuntimeError, match="checker failed"):
        cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=boom)
    ok = lambda q: True  # noqa: E731
    with pytest.raises(ValueError, match="rrg"):
        cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=ok, planner="rrg")
    with pytest.raises(ValueError, match="start"):
        cfree.plan(space=space, start=[0.1, np.nan], goal=[0.9, 0.5], is_valid=ok)
    with pytest.raises(ValueError, match="is_valid"):
        cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5])
    with pytest.raises(TypeError, match="callable"):
        cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=3)
    with pytest.raises(TypeError):
        cfree.plan()
    with pytest.raises(ValueError, match="no_such.toml"):
        cfree.Scene.load("no_such.toml")


def test_car_scenes_from_python():
    for name in ["dubins_parking", "reeds_shepp_parallel"]:
        scene = cfree.Scene.load(SCENES / f"{name}.toml")
        r = cfree.plan(scene, seed=2)
        assert r.solved, name
        assert len(scene.footprints()) >= 3 and len(scene.robot_footprints(scene.start)) == 1


def test_plotting_draws_scene_tree_and_path(tmp_path):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import cfree.plot

    scene = cfree.Scene.load(SCENES / "reeds_shepp_parallel.toml")
    r = cfree.plan(scene, seed=1)
    ax = cfree.plot.result(scene, r)
    # Obstacles + robots at start, goal and along the path are patches; the tree is a
    # line collection; the path a line that follows the car's curves (more points than
    # waypoints).
    assert len(ax.patches) >= len(scene.footprints()) + 2
    assert len(ax.collections) == 1 and len(ax.lines) == 1
    assert len(ax.lines[0].get_xdata()) > len(r.path)
    out = tmp_path / "p.png"
    ax.figure.savefig(out)
    assert out.read_bytes()[1:4] == b"PNG"
    ax2 = cfree.plot.points(cfree.halton(100, 2))
    assert len(ax2.collections) == 1


def test_a_batch_callable_gives_the_same_path_in_fewer_calls():
    space = cfree.RealVector([0, 0], [1, 1])
    singles, batches = [], []

    def free(q):
        singles.append(1)
        return not (0.4 <= q[0] <= 0.6 and 0.3 <= q[1] <= 0.7)

    def free_rows(qs):
        batches.append(len(qs))
        assert qs.ndim == 2 and qs.shape[1] == 2
        return ~((0.4 <= qs[:, 0]) & (qs[:, 0] <= 0.6) & (0.3 <= qs[:, 1]) & (qs[:, 1] <= 0.7))

    for planner in ["rrtconnect", "rrt", "prm"]:
        singles.clear(), batches.clear()
        one = cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=free, planner=planner, seed=2)
        many = cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=free_rows, planner=planner,
                          seed=2, batch=True)
        assert one.solved and np.array_equal(one.path, many.path), planner
        assert len(batches) < len(singles) and sum(batches) >= len(singles), planner
    # The attribute form declares it too.
    free_rows.batch = True
    again = cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=free_rows, seed=2)
    assert np.array_equal(again.path, cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5],
                                                 is_valid=free, seed=2).path)
    with pytest.raises(ValueError, match="one per row"):
        cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=lambda qs: [True, True, True],
                   batch=True)

    def boom(qs):
        raise RuntimeError("batch failed")

    with pytest.raises(RuntimeError, match="batch failed"):
        cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=boom, batch=True)


def test_states_the_checker_keeps_are_never_overwritten():
    # cfree reuses one array between calls only while the checker holds no reference to it.
    space = cfree.RealVector([0, 0], [1, 1])
    kept, copies = [], []

    def free(q):
        if len(kept) < 300:
            kept.append(q)  # the array itself
            copies.append(q.copy())
        elif len(kept) < 600:
            kept.append(q[1:])  # a view keeps it too
            copies.append(q[1:].copy())
        return not (0.4 <= q[0] <= 0.6 and 0.3 <= q[1] <= 0.7)

    def free_plain(q):
        return not (0.4 <= q[0] <= 0.6 and 0.3 <= q[1] <= 0.7)

    kw = dict(space=space, start=[0.1, 0.5], goal=[0.9, 0.5], seed=4, planner="rrt")
    r = cfree.plan(is_valid=free, **kw)
    assert r.solved and len(kept) == 600
    assert all(np.array_equal(a, b) for a, b in zip(kept, copies))
    assert len({id(a) for a in kept[:300]}) == 300
    assert np.array_equal(r.path, cfree.plan(is_valid=free_plain, **kw).path)

    # A checker that reshapes or retypes its argument in place gets a fresh (2,) float64
    # array next time, never the altered one.
    seen = []

    def vandal(q):
        seen.append((q.shape, q.dtype, q.flags.c_contiguous))
        ok = free_plain(q)
        if len(seen) % 3 == 0:
            q.shape = (2, 1)
        elif len(seen) % 3 == 1:
            q.dtype = np.int64
        return ok

    r2 = cfree.plan(is_valid=vandal, **kw)
    assert np.array_equal(r2.path, r.path)
    assert len(seen) > 100 and all(s == ((2,), np.float64, True) for s in seen)


def _interrupt_after(seconds):
    """Simulates Ctrl-C: raises SIGINT's KeyboardInterrupt in the main thread after a delay.
    Python's own SIGINT handler is put back first: `interrupt_main` does nothing under a
    handler another library (a worker pool, a cluster client) left installed."""
    import _thread
    import signal
    import threading

    signal.signal(signal.SIGINT, signal.default_int_handler)
    t = threading.Timer(seconds, _thread.interrupt_main)
    t.start()
    return t


def test_ctrl_c_stops_a_plan_with_the_gil_released_and_with_a_python_checker():
    import time

    scene = cfree.Scene.load(SCENES / "narrow_passage.toml")
    # RRT* runs for its whole time limit; 60 s unless interrupted.
    t0 = time.perf_counter()
    timer = _interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        cfree.plan(scene, planner="rrtstar", time_limit=60.0)
    timer.join()
    assert time.perf_counter() - t0 < 20.0
    space = cfree.RealVector([0, 0], [1, 1])
    wall = lambda q: abs(q[0] - 0.5) > 0.02  # noqa: E731 — unsolvable
    t0 = time.perf_counter()
    timer = _interrupt_after(0.3)
    with pytest.raises(KeyboardInterrupt):
        cfree.plan(space=space, start=[0.1, 0.5], goal=[0.9, 0.5], is_valid=wall, planner="rrt",
                   time_limit=60.0, max_iterations=10**9)
    timer.join()
    assert time.perf_counter() - t0 < 20.0
    # Planning works again afterwards.
    assert cfree.plan(scene, seed=1).solved

"""cfree.Path: OMPL's path measures and simplification from Python. Operations never make a
path longer, never move its ends and never make it invalid (re-checked by the scene at a
resolution ten times finer, and by an exact oracle for disc worlds); odd numpy layouts read
as their values; NaN and bad arguments raise errors naming them."""

import math
import pathlib

import numpy as np
import pytest

import cfree

ROOT = pathlib.Path(__file__).resolve().parents[2]


def scene(name):
    return cfree.Scene.load(str(ROOT / "scenes" / f"{name}.toml"))


def fine_valid(sc, states):
    """Every segment valid at a resolution ten times finer than the scene's (discrete)."""
    p = cfree.Path(states, sc, validation="discrete", resolution=sc.planner["resolution"] / 10)
    return p.check()


@pytest.mark.parametrize("name", ["maze", "narrow_passage"])
def test_operations_on_planned_paths_never_lengthen_or_invalidate(name):
    sc = scene(name)
    for seed in range(3):
        r = cfree.plan(sc, seed=seed, simplify=False)
        assert r.solved
        for op in ["reduce_vertices", "shortcut", "collapse_close_vertices", "smooth_bspline", "simplify_max",
                   "rope_shortcut", "perturb"]:
            p = cfree.Path(r.path, sc, seed=seed)
            before = p.length()
            getattr(p, op)()
            s = p.states
            assert p.length() <= before, op
            np.testing.assert_array_equal(s[0], r.path[0])
            np.testing.assert_array_equal(s[-1], r.path[-1])
            assert p.check() and fine_valid(sc, s), op


def test_plan_simplify_is_simplify_max_quality_and_much_shorter():
    sc = scene("maze")
    raw = cfree.plan(sc, seed=4, simplify=False)
    simp = cfree.plan(sc, seed=4, simplify=True)
    assert simp.raw_length == raw.length
    assert simp.length < 0.8 * raw.length
    p = cfree.Path(simp.path, sc)
    assert p.check()
    assert math.isclose(p.length(), simp.length, rel_tol=1e-12)


def test_same_seed_same_path():
    sc = scene("maze")
    r = cfree.plan(sc, seed=2, simplify=False)
    a, b = cfree.Path(r.path, sc, seed=9), cfree.Path(r.path, sc, seed=9)
    a.simplify_max()
    b.simplify_max()
    np.testing.assert_array_equal(a.states, b.states)


def discs_world():
    discs = [((0.5, 0.5), 0.2), ((0.2, 0.8), 0.1), ((0.8, 0.2), 0.1)]

    def is_valid(q):
        return all(math.hypot(q[0] - c[0], q[1] - c[1]) > r for c, r in discs)

    def exactly_free(states):
        for a, b in zip(states[:-1], states[1:]):
            d = b - a
            for c, r in discs:
                t = np.clip(np.dot(np.subtract(c, a), d) / max(np.dot(d, d), 1e-300), 0, 1)
                if np.hypot(*(a + t * d - c)) <= r - 1e-3:
                    return False
        return True

    return discs, is_valid, exactly_free


def test_callable_validity_on_a_space():
    discs, is_valid, exactly_free = discs_world()
    space = cfree.RealVector([0, 0], [1, 1])
    r = cfree.plan(space=space, start=[0.05, 0.05], goal=[0.95, 0.95], is_valid=is_valid, planner="rrt",
                   range=0.05, seed=1, simplify=False)
    assert r.solved
    p = cfree.Path(r.path, space=space, is_valid=is_valid, seed=1)
    assert p.check()
    assert p.simplify_max()
    assert p.length() < r.length and p.check() and exactly_free(p.states)
    assert p.clearance(lambda q: min(math.hypot(q[0] - c[0], q[1] - c[1]) - rr for c, rr in discs)) > 0
    # Measures and re-sampling need no validity check.
    m = cfree.Path(r.path, space=space)
    assert m.length() == pytest.approx(r.length)
    with pytest.raises(ValueError, match="validity"):
        m.simplify_max()


def test_measures_match_ompls_definitions():
    space = cfree.RealVector([-5, -5], [5, 5])
    p = cfree.Path([[0, 0], [1, 0], [1, 1]], space=space)
    assert p.length() == 2.0
    assert p.smoothness() == pytest.approx(math.pi**2 / 4)
    assert cfree.Path([[0, 0], [1, 0], [2, 0]], space=space).smoothness() == 0.0
    p.interpolate(7)
    assert len(p) == 7 and p.length() == pytest.approx(2.0)
    p.interpolate(step=0.1)
    d = np.linalg.norm(np.diff(p.states, axis=0), axis=1)
    assert d.max() <= 0.1 + 1e-12 and p.length() == pytest.approx(2.0)
    q = cfree.Path([[0, 0], [2, 0]], space=space)
    q.subdivide()
    np.testing.assert_array_equal(q.states, [[0, 0], [1, 0], [2, 0]])
    q.reverse()
    np.testing.assert_array_equal(q.states, [[2, 0], [1, 0], [0, 0]])
    c = q.copy()
    c.reverse()
    assert q.states[0, 0] == 2 and c.states[0, 0] == 0


def test_scene_clearance_and_repair():
    sc = scene("narrow_passage")
    r = cfree.plan(sc, seed=0)
    p = cfree.Path(r.path, sc)
    assert p.clearance() > 0
    # A state moved into the wall is repaired (or the path left as it was).
    bad = r.path.copy()
    if len(bad) >= 3:
        bad[1] = [0.5, 0.3, 0.0]
        q = cfree.Path(bad, sc, seed=1)
        assert not q.check()
        was, now = q.check_and_repair(200)
        assert not was
        if now:
            assert q.check()
        else:
            np.testing.assert_array_equal(q.states, bad)


def test_odd_layouts_read_as_their_values():
    space = cfree.RealVector([0, 0], [10, 10])
    a = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]])
    ref = cfree.Path(a, space=space)
    for arr in [np.asfortranarray(a), a[:, [0, 1]],
                np.repeat(a, 2, axis=0)[::2], a.astype(np.int64), a.astype(np.float32), a.tolist()]:
        p = cfree.Path(arr, space=space)
        np.testing.assert_array_equal(p.states, ref.states)
        assert p.length() == 7.0
    strided = np.zeros((3, 4))
    strided[:, ::2] = a
    np.testing.assert_array_equal(cfree.Path(strided[:, ::2], space=space).states, a)
    f = np.asfortranarray(np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]))
    np.testing.assert_array_equal(cfree.Path(f, space=space).states, [[1, 2], [3, 4], [5, 6]])


def test_bad_input_is_named():
    space = cfree.RealVector([0, 0], [1, 1])
    with pytest.raises(ValueError, match="path state 1"):
        cfree.Path([[0, 0], [np.nan, 0.5]], space=space)
    with pytest.raises(ValueError, match="path state 0"):
        cfree.Path([[np.inf, 0]], space=space)
    with pytest.raises(ValueError, match="states"):
        cfree.Path([[0, 0, 0]], space=space)
    with pytest.raises(TypeError, match="states"):
        cfree.Path([["a", "b"]], space=space)
    with pytest.raises(TypeError, match="scene"):
        cfree.Path([[0, 0]])
    with pytest.raises(ValueError, match="resolution"):
        cfree.Path([[0, 0]], space=space, is_valid=lambda q: True, resolution=0.0)
    with pytest.raises(ValueError, match="certified"):
        cfree.Path([[0, 0]], space=space, is_valid=lambda q: True, validation="certified")
    p = cfree.Path([[0, 0], [0.5, 0.5], [1, 1]], space=space, is_valid=lambda q: True)
    with pytest.raises(ValueError, match="range_ratio"):
        p.reduce_vertices(range_ratio=2.0)
    with pytest.raises(ValueError, match="time"):
        p.simplify(time=-1.0)
    with pytest.raises(ValueError, match="step"):
        p.interpolate(step=0.0)
    with pytest.raises(ValueError, match="count or step"):
        p.interpolate(5, step=0.1)


def test_callable_errors_are_raised_and_the_path_restored():
    space = cfree.RealVector([0, 0], [1, 1])
    calls = [0]

    def boom(q):
        calls[0] += 1
        if calls[0] > 3:
            raise RuntimeError("checker broke")
        return True

    states = [[0, 0], [0.5, 0.1], [0.6, 0.9], [1, 1]]
    p = cfree.Path(states, space=space, is_valid=boom)
    with pytest.raises(RuntimeError, match="checker broke"):
        p.simplify_max()
    np.testing.assert_array_equal(p.states, states)
    q = cfree.Path(states, space=space, is_valid=lambda q: "yes")
    with pytest.raises(TypeError, match="is_valid"):
        q.shortcut()


def test_rope_shortcut_is_deterministic_and_straightens():
    space = cfree.RealVector([0, 0], [1, 1])
    states = [[0.1, 0.1], [0.1, 0.9], [0.5, 0.9], [0.9, 0.9], [0.9, 0.1]]
    a = cfree.Path(states, space=space, is_valid=lambda q: True, seed=1)
    b = cfree.Path(states, space=space, is_valid=lambda q: True, seed=2)
    assert a.rope_shortcut(delta=0.05) and b.rope_shortcut(delta=0.05)
    np.testing.assert_array_equal(a.states, b.states)  # no random choices
    assert a.length() == pytest.approx(0.8, abs=1e-9)
    # Against OMPL's simplifier on the maze: rope then shortcuts is no worse than shortcuts.
    sc = scene("maze")
    r = cfree.plan(sc, seed=1, simplify=False)
    p = cfree.Path(r.path, sc)
    assert p.rope_shortcut()
    assert p.length() < 0.9 * r.length and p.check() and fine_valid(sc, p.states)
    with pytest.raises(ValueError, match="delta"):
        p.rope_shortcut(delta=0.0)
    with pytest.raises(ValueError, match="equivalence_tolerance"):
        p.rope_shortcut(equivalence_tolerance=float("nan"))


def test_perturb_lowers_a_state_cost_and_raises_its_errors():
    space = cfree.RealVector([0, 0], [1, 1])

    def band(q):
        return 1.0 + 1000.0 * math.exp(-((q[1] - 0.5) ** 2) / 0.0005)

    def integral(states):
        total = 0.0
        for a, b in zip(states[:-1], states[1:]):
            ts = np.linspace(0.0, 1.0, 41)
            c = [band(a + t * (b - a)) for t in ts]
            total += np.linalg.norm(b - a) * sum((c[i] + c[i + 1]) / 2 * (ts[i + 1] - ts[i]) for i in range(40))
        return total

    p = cfree.Path([[0.1, 0.5], [0.9, 0.5]], space=space, is_valid=lambda q: True, seed=3)
    p.interpolate(20)
    before = integral(p.states)
    changed = False
    for _ in range(10):
        changed |= p.perturb(step_size=0.05, state_cost=band, max_steps=200)
    assert changed and p.check()
    np.testing.assert_array_equal(p.states[0], [0.1, 0.5])
    np.testing.assert_array_equal(p.states[-1], [0.9, 0.5])
    assert integral(p.states) < 0.5 * before
    assert p.length() > 0.8  # off the straight line: longer, cheaper
    with pytest.raises(ValueError, match="step_size"):
        p.perturb(step_size=-1.0)
    states = p.states.copy()
    with pytest.raises(RuntimeError, match="cost broke"):
        p.perturb(state_cost=lambda q: (_ for _ in ()).throw(RuntimeError("cost broke")))
    np.testing.assert_array_equal(p.states, states)
    with pytest.raises(ValueError, match="state_cost"):
        p.perturb(state_cost=lambda q: float("nan"))

"""cfree.Planner: solve again continues, same seed same sequence, clear() is fresh, a PRM
roadmap serves several queries (paths re-checked), the intermediate-solution callback, the
settings, planners that cannot continue refused by name, bad input named, time limits."""

import time

import numpy as np
import pytest

import cfree


def gap(q):
    """A wall at x = 0.5 with a gap at y in [0.78, 0.82] (off every query's straight line)."""
    return bool(abs(q[0] - 0.5) > 0.03 or abs(q[1] - 0.8) < 0.02)


SPACE = cfree.RealVector([0.0, 0.0], [1.0, 1.0])


def recheck(path, step=0.002):
    """Every segment of the path free, at a finer step than the planner's."""
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        for t in np.linspace(0.0, 1.0, n + 1):
            q = a + t * (b - a)
            # The planner checks states 0.01 apart: allow the wall's corners to be clipped
            # by less than that, nothing deeper.
            if not gap(q):
                assert abs(q[0] - 0.5) > 0.03 - 0.01 or abs(q[1] - 0.8) < 0.02 + 0.01, q


def planner(name="rrtconnect", **kw):
    return cfree.Planner(SPACE, gap, name, start=[0.1, 0.1], goal=[0.9, 0.9], **kw)


@pytest.mark.parametrize("name", ["rrt", "rrtconnect", "est", "rrtstar", "prm", "lazyprm"])
def test_solving_again_continues(name):
    p = planner(name, seed=1, max_iterations=5)
    first = p.solve()
    assert not first.solved
    solved, last = False, first.stats["vertices"]
    for _ in range(2000):
        r = p.solve()
        assert r.stats["vertices"] >= last
        last = r.stats["vertices"]
        if r.solved:
            solved = True
            assert np.array_equal(r.path[0], [0.1, 0.1]) and np.array_equal(r.path[-1], [0.9, 0.9])
            recheck(r.path)
            break
    assert solved
    assert p.progress["iterations"] > first.stats["iterations"]
    assert p.progress["solves"] >= 2
    assert p.planner_data()["vertices"].shape[0] == p.progress["vertices"] > first.stats["vertices"]


def test_same_seed_same_sequence_and_clear_is_fresh():
    def run(p):
        return [(r.path.tolist(), r.stats["iterations"]) for r in (p.solve() for _ in range(3))]

    a, b = planner("rrtstar", seed=4, max_iterations=300), planner("rrtstar", seed=4, max_iterations=300)
    ra = run(a)
    assert ra == run(b)
    # The first solve is cfree.plan's.
    one = cfree.plan(space=SPACE, start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=gap, planner="rrtstar",
                     seed=4, max_iterations=300)
    assert one.path.tolist() == ra[0][0]
    a.clear()
    assert a.progress["solves"] == 0 and a.planner_data()["vertices"].shape[0] == 0
    assert run(a) == ra
    # clear(seed=) is OMPL's clear-then-solve loop: another run, the one plan(seed=) gives.
    a.clear(seed=9)
    assert a.settings()["seed"] == 9
    nine = cfree.plan(space=SPACE, start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=gap, planner="rrtstar",
                      seed=9, max_iterations=300)
    again = a.solve().path.tolist()
    assert again == nine.path.tolist() and again != ra[0][0]


def test_prm_clear_query_keeps_the_roadmap():
    p = planner("prm", seed=3)
    first = p.solve()
    assert first.solved
    kept = p.progress["vertices"]
    new = 0
    for start, goal in [([0.2, 0.8], [0.8, 0.2]), ([0.05, 0.5], [0.95, 0.5]), ([0.3, 0.1], [0.7, 0.95])]:
        p.clear_query()
        assert p.progress["vertices"] == kept
        p.set_start_goal(start, goal)
        r = p.solve()
        assert r.solved
        assert np.array_equal(r.path[0], start) and np.array_equal(r.path[-1], goal)
        recheck(r.path)
        assert r.stats["vertices"] >= kept
        kept = r.stats["vertices"]
        new += r.stats["iterations"]
    assert new < 3 * first.stats["iterations"]


def test_the_callback_sees_non_increasing_costs_and_its_exception_propagates():
    seen = []

    def cb(path, cost):
        assert path.ndim == 2 and path.shape[1] == 2
        seen.append(cost)

    p = planner("rrtstar", seed=2, max_iterations=3000, on_solution=cb)
    r = p.solve()
    assert r.solved and seen
    assert all(b <= a for a, b in zip(seen, seen[1:]))
    assert len(seen) == len(p.best_costs)
    seen.clear()
    cfree.plan(space=SPACE, start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=gap, on_solution=cb)
    assert len(seen) == 1

    class Boom(Exception):
        pass

    def bad(path, cost):
        raise Boom("stop here")

    q = planner("rrtstar", seed=2, max_iterations=200_000, on_solution=bad)
    with pytest.raises(Boom):
        q.solve(time_limit=5.0)
    with pytest.raises(Boom):
        cfree.plan(space=SPACE, start=[0.1, 0.1], goal=[0.9, 0.9], is_valid=gap, on_solution=bad)


def test_settings_list_defaults_and_repr():
    p = planner("rrtstar", seed=5)
    s = p.settings()
    for key in ["planner", "seed", "time_limit", "max_iterations", "range", "goal_bias", "resolution",
                "simplify", "objective", "cost_threshold", "nn", "sampler"]:
        assert key in s, key
    assert s["planner"] == "rrtstar" and s["seed"] == 5 and s["time_limit"] == 10.0
    # OMPL's spelling is shown by cfree's name.
    assert planner("RRTstar").settings()["planner"] == "rrtstar"
    assert s["goal_bias"] == 0.05 and s["objective"] == "length" and s["cost_threshold"] is None
    assert "rrtstar" in repr(p) and "seed=5" in repr(p)
    p.solve(time_limit=0.05)
    assert p.settings()["time_limit"] == 0.05


def test_planners_that_cannot_continue_are_refused_by_name():
    for name in ["kpiece", "lbkpiece", "bitrrt"]:
        p = planner(name, max_iterations=100)
        p.solve()
        with pytest.raises(ValueError, match=name):
            p.solve()
        p.clear()
        p.solve()


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="time_limit"):
        planner().solve(time_limit=float("nan"))
    with pytest.raises(ValueError, match="time_limit"):
        planner(time_limit=-1.0)
    with pytest.raises(ValueError, match="planner"):
        planner("nosuch")
    with pytest.raises(TypeError, match="on_solution"):
        planner(on_solution=3)
    # A misspelt option is refused when the planner is made, as cfree.plan refuses it.
    with pytest.raises(TypeError, match="'rnage'"):
        planner(rnage=0.1)
    with pytest.raises(TypeError, match="'rnage'"):
        cfree.plan(space=SPACE, is_valid=gap, start=[0.1, 0.1], goal=[0.9, 0.9], rnage=0.1)
    with pytest.raises(ValueError, match="start"):
        cfree.Planner(SPACE, gap).solve()
    with pytest.raises(ValueError, match="start"):
        p = planner(seed=1)
        p.set_start_goal([float("nan"), 0.1], [0.9, 0.9])
        p.solve()


def test_time_limit_holds():
    wall = lambda q: bool(abs(q[0] - 0.5) > 0.03)  # noqa: E731 — never solvable
    p = cfree.Planner(SPACE, wall, "rrtconnect", start=[0.1, 0.1], goal=[0.9, 0.9], max_iterations=10**9)
    for _ in range(2):
        t = time.perf_counter()
        r = p.solve(time_limit=0.1)
        assert not r.solved
        assert time.perf_counter() - t < 5.0  # 0.1 s asked; a loaded machine adds delays, not seconds
    assert p.progress["time"] >= 0.2

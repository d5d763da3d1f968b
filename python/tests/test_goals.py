"""Goals and samplers of one's own (issue #28 item 4), each against its built-in equivalent:
a list of one goal state is the plain goal, a predicate ball is goal_tolerance, several goal
states reach the reachable one, a user sampler replaying the built-in one gives its path, the
valid-state samplers solve the narrow passage, and bad input is named."""

import pathlib

import numpy as np
import pytest

import cfree

SCENES = pathlib.Path(__file__).resolve().parents[2] / "scenes"
PLANNERS = ["rrt", "rrtconnect", "est", "prm", "lazyprm", "rrtstar", "prmstar"]


def _wall(q):
    return not (0.7 <= q[0] <= 0.72)


def _opts(planner, seed=0):
    return dict(planner=planner, seed=seed, max_iterations=2000 if planner.endswith("star") else 20000)


def _free_problem():
    return dict(space=cfree.RealVector([0, 0], [1, 1]), start=[0.1, 0.5], is_valid=_wall)


def test_a_list_of_one_goal_state_is_the_plain_goal():
    scene = cfree.Scene.load(SCENES / "narrow_passage.toml")
    for planner in ["rrt", "rrtconnect", "prm"]:
        a = cfree.plan(scene, planner=planner, seed=3)
        b = cfree.plan(scene, planner=planner, seed=3, goal=[scene.goal])
        c = cfree.plan(scene, planner=planner, seed=3, goal=np.array([scene.goal]))
        assert a.solved
        np.testing.assert_array_equal(a.path, b.path)
        np.testing.assert_array_equal(a.path, c.path)


def test_a_predicate_ball_behaves_as_goal_tolerance():
    goal = np.array([0.9, 0.5])

    def in_ball(q):
        return bool(np.linalg.norm(q - goal) <= 0.25)

    for planner in PLANNERS:
        r = cfree.plan(**_free_problem(), **_opts(planner), goal=in_ball, goal_sampler=lambda: goal)
        assert r.solved, planner
        end = r.path[-1]
        assert np.linalg.norm(end - goal) <= 0.25 + 1e-12 and end[0] < 0.7, (planner, end)
        if planner in ("rrt", "est", "rrtstar"):
            t = cfree.plan(**_free_problem(), **_opts(planner), goal=goal, goal_tolerance=0.25)
            np.testing.assert_array_equal(r.path, t.path)
    # Without a sampler: no goal bias, still in the region; the distance is reported.
    r = cfree.plan(
        **_free_problem(), **_opts("rrt"), goal=in_ball, goal_distance=lambda q: float(np.linalg.norm(q - goal))
    )
    assert r.solved and np.linalg.norm(r.path[-1] - goal) <= 0.25 + 1e-12
    assert r.stats["goal_distance"] <= 0.25 + 1e-12


def test_several_goal_states_reach_the_reachable_one():
    def valid(q):
        ring = 0.65 <= q[0] <= 0.95 and 0.65 <= q[1] <= 0.95 and not (0.7 <= q[0] <= 0.9 and 0.7 <= q[1] <= 0.9)
        block = 0.45 <= q[0] <= 0.55 and 0.45 <= q[1] <= 0.55
        return not ring and not block

    goals = [[0.8, 0.8], [0.5, 0.5], [0.2, 0.8]]
    for planner in PLANNERS:
        r = cfree.plan(
            space=cfree.RealVector([0, 0], [1, 1]), start=[0.2, 0.2], goal=goals, is_valid=valid, **_opts(planner)
        )
        assert r.solved, planner
        np.testing.assert_array_equal(r.path[-1], [0.2, 0.8])


def test_a_user_sampler_calling_the_built_in_sampler_solves_as_random_sampling_does():
    scene = cfree.Scene.load(SCENES / "narrow_passage.toml")
    for planner in ["rrt", "rrtconnect", "prm"]:
        draws = iter(scene.space.sample(200000, "random", "pcg64", 5))
        calls = []

        def sampler():
            calls.append(1)
            return next(draws)

        a = cfree.plan(scene, planner=planner, seed=5)
        b = cfree.plan(scene, planner=planner, seed=5, sampler=sampler)
        assert a.solved and b.solved and calls, planner
        np.testing.assert_array_equal(a.path, b.path)


@pytest.mark.parametrize("kind", ["uniform", "obstacle", "gaussian", "bridge"])
def test_prm_with_a_valid_sampler_solves_the_narrow_passage(kind):
    scene = cfree.Scene.load(SCENES / "narrow_passage.toml")
    r = cfree.plan(scene, planner="prm", valid_sampler=kind, seed=2, time_limit=20)
    assert r.solved
    again = cfree.plan(scene, planner="prm", valid_sampler=kind, seed=2, time_limit=20)
    np.testing.assert_array_equal(r.path, again.path)


def test_bad_goals_and_samplers_are_named():
    base = dict(_free_problem(), planner="rrt")
    with pytest.raises(ValueError, match="goal"):
        cfree.plan(**base, goal=[[0.5, 0.5], [np.nan, 0.5]])
    with pytest.raises(ValueError, match="goal"):
        cfree.plan(**base, goal=[[0.5, 0.5], [0.5]])  # ragged
    with pytest.raises(ValueError, match="goal"):
        cfree.plan(**base, goal=np.zeros((0, 2)))
    with pytest.raises(ValueError, match="goal_sampler"):
        cfree.plan(**base, goal=[0.5, 0.5], goal_sampler=lambda: [0.5, 0.5])
    with pytest.raises(ValueError, match="goal.*sampler"):
        cfree.plan(**dict(base, planner="rrtconnect"), goal=lambda q: q[0] > 0.9)
    with pytest.raises(ValueError, match="valid sampler"):
        cfree.plan(**base, goal=[0.5, 0.5], valid_sampler="nope")
    with pytest.raises(TypeError, match="goal"):
        cfree.plan(**base, goal=lambda q: None)

    def raising(q):
        raise RuntimeError("my goal broke")

    with pytest.raises(RuntimeError, match="my goal broke"):
        cfree.plan(**base, goal=raising)
    with pytest.raises(ZeroDivisionError):
        cfree.plan(**base, goal=lambda q: q[0] > 0.9, goal_sampler=lambda: 1 / 0)
    with pytest.raises(TypeError, match="goal_sampler"):
        cfree.plan(**base, goal=lambda q: q[0] > 0.9, goal_sampler=lambda: None)
    with pytest.raises(TypeError, match="goal_distance"):
        cfree.plan(**base, goal=lambda q: q[0] > 0.9, goal_distance=lambda q: None)
    # User state samplers: shape, finiteness, bounds, None, exceptions.
    for bad, exc, what in [
        (lambda: [0.5], ValueError, "shape"),
        (lambda: [np.nan, 0.5], ValueError, "finite"),
        (lambda: [1.5, 0.5], ValueError, "bounds"),
        (lambda: None, TypeError, "None"),
    ]:
        with pytest.raises(exc, match=f"sampler.*{what}"):
            cfree.plan(**base, goal=[0.5, 0.5], sampler=bad)

    def boom():
        raise KeyError("sampler broke")

    with pytest.raises(KeyError, match="sampler broke"):
        cfree.plan(**base, goal=[0.5, 0.5], sampler=boom)
    with pytest.raises(TypeError, match="sampler"):
        cfree.plan(**base, goal=[0.5, 0.5], sampler=3)


def test_samples_and_a_scenes_goal_states_and_valid_sampler_from_python(tmp_path):
    scene = cfree.Scene.load(SCENES / "narrow_passage.toml")
    with pytest.raises(ValueError, match="samples.*rrtconnect"):
        cfree.plan(scene, samples=100)
    r = cfree.plan(scene, planner="fmt", samples=300, seed=1, time_limit=5)
    assert r.stats["vertices"] <= 302  # one batch of 300, the start and the goal
    p = cfree.Planner(planner="fmt", scene=scene, samples=300, seed=1)
    assert p.settings()["samples"] == 300
    text = (SCENES / "maze.toml").read_text()
    assert "goal = [0.9, 0.9, 0.0]" in text
    text = text.replace("goal = [0.9, 0.9, 0.0]", "goals = [[0.9, 0.9, 0.0], [0.3, 0.9, 0.0]]")
    path = tmp_path / "two.toml"
    path.write_text(text.replace("[planner]", '[planner]\nvalid_sampler = "obstacle"'))
    two = cfree.Scene.load(path)
    assert two.goals == [[0.9, 0.9, 0.0], [0.3, 0.9, 0.0]] and two.goal == [0.9, 0.9, 0.0]
    assert two.planner["valid_sampler"] == "obstacle"
    r = cfree.plan(two, seed=2)
    assert r.solved and list(r.path[-1]) in two.goals

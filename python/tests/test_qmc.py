"""Quasi-random samplers through the planner: scrambled by the seed by default (randomised
quasi-Monte Carlo), the plain sequence on request (deterministic=True)."""

import pathlib

import pytest

import cfree

SCENES = pathlib.Path(__file__).resolve().parents[2] / "scenes"


@pytest.mark.parametrize("sampler", ["halton", "sobol"])
def test_quasi_random_samplers_are_randomised_per_seed(sampler):
    scene = cfree.Scene.load(SCENES / "narrow_passage.toml")

    # Scrambled Halton fails on this scene for about half the seeds (its base-2 coordinate
    # alternates halves with the sample index, as RRT-Connect alternates its trees; see
    # bench/results/demo-qmc-2026-12-17.md), so seeded runs are compared solved or not.
    def run(seed, **kw):
        r = cfree.plan(scene, sampler=sampler, seed=seed, **kw)
        return r.solved, r.stats["iterations"], r.stats["vertices"]

    seeded = [run(s) for s in range(4)]
    assert len({(it, v) for _, it, v in seeded}) > 1, seeded
    assert run(2) == seeded[2]
    plain = [run(s, deterministic=True) for s in range(3)]
    assert plain[0][0], plain
    assert len(set(plain)) == 1, plain
    assert scene.planner["deterministic"] is False

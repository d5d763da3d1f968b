"""Quasi-random samplers through the planner: scrambled by the seed by default (randomised
quasi-Monte Carlo), the plain sequence on request (deterministic=True)."""

import pathlib

import pytest

import cfree

SCENES = pathlib.Path(__file__).resolve().parents[2] / "scenes"


@pytest.mark.parametrize("sampler", ["halton", "sobol"])
def test_quasi_random_samplers_are_randomised_per_seed(sampler):
    scene = cfree.Scene.load(SCENES / "narrow_passage.toml")

    def run(seed, **kw):
        r = cfree.plan(scene, sampler=sampler, seed=seed, **kw)
        assert r.solved
        return r.stats["iterations"], r.stats["raw_length"]

    seeded = [run(s) for s in range(4)]
    assert len({it for it, _ in seeded}) > 1, seeded
    assert run(2) == seeded[2]
    plain = [run(s, deterministic=True) for s in range(3)]
    assert len(set(plain)) == 1, plain
    assert scene.planner["deterministic"] is False

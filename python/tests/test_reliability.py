"""Issue #22 from Python: sizes that used to abort the interpreter raise, impossible
parameters are errors naming them, car radii and mesh coordinates outside their valid range
are refused, and plans return within their time limit under adversarial parameters."""

import pathlib
import time

import pytest

import cfree
from cfree import kino

SCENES = pathlib.Path(__file__).resolve().parents[2] / "scenes"


def test_huge_sizes_raise_instead_of_aborting():
    with pytest.raises((ValueError, MemoryError), match="n"):
        cfree.halton(10**9, 4)
    with pytest.raises((ValueError, MemoryError, OverflowError)):
        cfree.halton(2**63, 1)
    with pytest.raises((ValueError, MemoryError), match="n"):
        cfree.Rng().random(10**12)
    with pytest.raises(ValueError, match="leaf_size"):
        cfree.KDTree(cfree.RealVector([0, 0], [1, 1]), leaf_size=2**40)
    t = cfree.KDTree(cfree.RealVector([0, 0], [1, 1]))
    t.add([[0.1, 0.1], [0.5, 0.5]])
    with pytest.raises((ValueError, MemoryError), match="k"):
        t.knn([[0.1, 0.1], [0.2, 0.2]], 2**40)
    with pytest.raises(ValueError, match="segments"):
        cfree.Circle(1.0).outline(segments=10**9)
    with pytest.raises(ValueError, match="subdivisions"):
        cfree.Mesh.icosphere(1.0, 40)
    with pytest.raises(ValueError, match="torus"):
        cfree.Mesh.torus(2.0, 0.5, 2**20, 2**20)


def test_car_radii_and_mesh_coordinates_outside_their_range_are_errors():
    with pytest.raises(ValueError, match="radius"):
        cfree.dubins([0, 0, 0], [5, 0, 0], 1e-155)
    with pytest.raises(ValueError, match="radius"):
        cfree.reeds_shepp([0, 0, 0], [5, 0, 0], 1e20)
    assert abs(cfree.dubins([0, 0, 0], [5, 0, 0], 1.0).length - 5.0) < 1e-9
    big = 1e154
    with pytest.raises(ValueError, match="vertex"):
        cfree.Triangle([-big, -big, 0], [big, -big, 0], [0, big, 0])


def test_impossible_plan_parameters_are_named():
    scene = cfree.Scene.load(SCENES / "narrow_passage.toml")
    with pytest.raises(ValueError, match="range"):
        cfree.plan(scene, range=1e-300)
    with pytest.raises(ValueError, match="resolution"):
        cfree.plan(scene, resolution=1e-9, time_limit=1.0)


def test_plans_return_within_their_time_limit_under_adversarial_parameters():
    scene = cfree.Scene.load(SCENES / "narrow_passage.toml")
    allowance = 0.1 + 0.4  # the margin, plus room for a loaded machine
    for limit in (0.01, 0.1):
        for planner, extra in (("rrtconnect", {"range": 1e-9}), ("prm", {"resolution": 1e-7})):
            t0 = time.perf_counter()
            cfree.plan(scene, planner=planner, time_limit=limit, max_iterations=10**9, **extra)
            elapsed = time.perf_counter() - t0
            assert elapsed <= limit + allowance, (planner, limit, elapsed)


def test_kinodynamic_contact_tolerance_below_the_float_spacing_is_an_error():
    car = kino.Car([0.0, 0.0], [10.0, 10.0], speed=(0.0, 1.0), max_steer=0.6, wheelbase=0.5)
    sim = kino.OdeSimulator(car, [1.0, 1.0, 0.0])
    with pytest.raises(ValueError, match="contact tolerance"):
        kino.plan(sim, [1.0, 1.0, 0.0], [9.0, 9.0, 0.0], 0.5, contact_tolerance=1e-18, time_limit=1.0)

"""Sampling from Python: published values, shapes, seeds, quality measures, bad input."""

import numpy as np
import pytest

import cfree


def test_halton_matches_published_radical_inverses():
    h = cfree.halton(9, 2)
    assert h.shape == (9, 2) and h.dtype == np.float64
    np.testing.assert_array_equal(h[:, 0], [0, 1 / 2, 1 / 4, 3 / 4, 1 / 8, 5 / 8, 3 / 8, 7 / 8, 1 / 16])
    np.testing.assert_array_equal(h[:, 1], [0, 1 / 3, 2 / 3, 1 / 9, 4 / 9, 7 / 9, 2 / 9, 5 / 9, 8 / 9])
    np.testing.assert_array_equal(cfree.halton(2, 2, start=5)[0], [5 / 8, 7 / 9])
    s = cfree.halton(100, 5, scramble=True, seed=3)
    assert ((s >= 0) & (s < 1)).all()
    assert not np.array_equal(s, cfree.halton(100, 5, scramble=True, seed=4))


def test_hammersley_and_sobol():
    h = cfree.hammersley(8, 2)
    np.testing.assert_array_equal(h[:, 0], np.arange(8) / 8)
    np.testing.assert_array_equal(h[:, 1], [0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875])
    s = cfree.sobol(4, 3)
    np.testing.assert_array_equal(s, [[0, 0, 0], [0.5, 0.5, 0.5], [0.75, 0.25, 0.25], [0.25, 0.75, 0.75]])
    a, b = cfree.sobol(64, 2, seed=1), cfree.sobol(64, 2, seed=1)
    np.testing.assert_array_equal(a, b)
    # A (0, 6, 2)-net: one point in each of the 8×8 cells.
    cells = (a[:, 0] * 8).astype(int) * 8 + (a[:, 1] * 8).astype(int)
    assert len(set(cells)) == 64


def test_engines_match_published_outputs():
    r = cfree.Rng("mt19937", 5489)
    for _ in range(9999):
        r.next_u32()
    assert r.next_u32() == 4123659995
    lcg = cfree.Rng("lcg", 1)
    assert lcg.random(1)[0] == 1103527590 / 2**31
    for name in ["lcg", "minstd", "mt19937", "pcg64", "xoshiro256pp"]:
        x = cfree.Rng(name, 7).random(1000)
        np.testing.assert_array_equal(x, cfree.Rng(name, 7).random(1000))
        assert ((x >= 0) & (x < 1)).all() and abs(x.mean() - 0.5) < 0.05


def test_next_raw_reproduces_c_rand_and_minstd_rand0():
    # The lecture's generators, computed here by their recurrences: glibc's TYPE_0 rand()
    # x <- (1103515245 x + 12345) mod 2^31 (srand(0) behaves as srand(1)) and C++
    # minstd_rand0 x <- 16807 x mod (2^31 - 1) (seed 0 -> 1).
    for seed in [1, 0, 42, 2**31 + 5]:
        lcg, ms = cfree.Rng("lcg", seed), cfree.Rng("minstd", seed)
        x = seed % 2**31 or 1
        y = seed % (2**31 - 1) or 1
        for _ in range(1000):
            x = (1103515245 * x + 12345) % 2**31
            y = 16807 * y % (2**31 - 1)
            assert lcg.next_raw() == x
            assert ms.next_raw() == y
    lcg = cfree.Rng("lcg", 1)
    assert [lcg.next_raw() >> 16 for _ in range(5)] == [16838, 5758, 10113, 17515, 31051]
    ms = cfree.Rng("minstd", 1)
    assert ms.next_raw() == 16807
    for _ in range(9998):
        ms.next_raw()
    assert ms.next_raw() == 1043618065, "C++ minstd_rand0: 10000th output"
    # next_u32 of a 31-bit engine joins the high 16 bits of two raw outputs.
    a, b = cfree.Rng("lcg", 9), cfree.Rng("lcg", 9)
    hi, lo = a.next_raw() >> 15, a.next_raw() >> 15
    assert b.next_u32() == (hi << 16) | lo
    # The other engines' raw output is their native word.
    r = cfree.Rng("mt19937", 5489)
    for _ in range(9999):
        r.next_raw()
    assert r.next_raw() == 4123659995
    for name in ["pcg64", "xoshiro256pp"]:
        assert cfree.Rng(name, 3).next_raw() == cfree.Rng(name, 3).next_u64()


def test_quality_measures_order_as_the_lecture_says():
    rand = cfree.Rng("lcg", 1).random(2000).reshape(1000, 2)
    halton = cfree.halton(1000, 2)
    assert cfree.dispersion(halton) < cfree.dispersion(rand)
    assert cfree.discrepancy(halton) < cfree.discrepancy(rand) / 2
    center, radius, exact = cfree.largest_empty_ball(np.array([[0.5, 0.5]]))
    assert exact and radius == pytest.approx(np.sqrt(0.5))
    assert center.shape == (2,)
    assert cfree.discrepancy(np.array([[0.5]])) == pytest.approx(np.sqrt(1 / 12))


@pytest.mark.parametrize(
    "call, needle",
    [
        (lambda: cfree.halton(10, 0), "dim"),
        (lambda: cfree.sobol(10, 41), "dim"),
        (lambda: cfree.Rng("rand48", 0), "rand48"),
        (lambda: cfree.dispersion(np.array([[0.1, np.nan]])), "NaN"),
        (lambda: cfree.dispersion(np.zeros(3)), "points"),
        (lambda: cfree.discrepancy(np.zeros((0, 2))), "point"),
        (lambda: cfree.hammersley(0, 2), "n"),
        (lambda: cfree.dispersion(np.array([[0.5, 0.5]]), metric="l0.5"), "p"),
    ],
)
def test_bad_input_raises_value_error_naming_the_problem(call, needle):
    with pytest.raises((ValueError, TypeError), match=needle):
        call()

"""Issue 28, "Speed": Matignon's test of a sparse high-degree commensurate polynomial without all the
roots of Q (``foanalysis.systems.sheet_roots``: the zeros on the principal sheet only).

Oracles: the companion eigenvalues (``numpy.roots`` of the dense Q) on random small degrees, the
Aberth iteration on every root of Q, and mpmath's root finder started all over the sheet.
"""
import math

import mpmath as mp
import numpy as np
import pytest

from foanalysis.systems.fopoly import FOPoly
from foanalysis.systems.stability import fo_stability, matignon_test


def _roots(res):
    return np.array([complex(*z) for z in res.roots_s], dtype=complex)


def _same_roots(a, b, rtol=1e-8):
    if a.size != b.size:
        return False
    return a.size == 0 or bool(np.all(np.abs(a[:, None] - b[None, :]).min(axis=1) <= rtol * np.maximum(1, np.abs(a))))


def test_sheet_roots_against_companion_eigenvalues_on_random_polynomials():
    from fractions import Fraction as F

    rng = np.random.default_rng(28)
    checked = unstable = 0
    for _ in range(120):
        den = int(rng.integers(2, 25))
        k = int(rng.integers(2, 5))
        nums = sorted(set(int(v) for v in rng.integers(1, 2 * den + 1, size=k)), reverse=True)
        coefs = rng.uniform(0.2, 3.0, size=len(nums) + 1) * rng.choice([-1.0, 1.0], size=len(nums) + 1)
        coefs[0] = abs(coefs[0])
        poly = FOPoly.from_terms([(F(n, den), c) for n, c in zip(nums, coefs[:-1])] + [(0, coefs[-1])])
        dense = matignon_test(poly, solver="dense")
        sheet = matignon_test(poly, solver="sheet")
        if not sheet.applicable:  # a zero on the cut, or a multiple one: Aberth/dense take over
            continue
        assert sheet.n_unstable == dense.n_unstable and sheet.stable == dense.stable, str(poly)
        assert _same_roots(_roots(sheet), _roots(dense), 1e-7), str(poly)
        checked += 1
        unstable += not dense.stable
    assert checked >= 110 and 10 <= unstable <= checked - 10  # both verdicts well represented


def _mp_sheet_roots(terms, lo, hi):
    """Zeros of sum c s^a on |arg s| < pi by mpmath.findroot from a polar grid of starts."""
    f = lambda s: sum(c * s ** mp.mpf(a) for a, c in terms)  # principal powers
    found = []
    with mp.workdps(30):
        for r in np.geomspace(lo, hi, 4):
            for th in np.linspace(-0.95 * math.pi, 0.95 * math.pi, 10):
                try:
                    z = mp.findroot(f, mp.mpc(r * math.cos(th), r * math.sin(th)), solver="muller", maxsteps=80)
                except (ValueError, ZeroDivisionError):
                    continue
                if abs(mp.arg(z)) < mp.pi * (1 - 1e-9) and abs(f(z)) < mp.mpf(10) ** -20:
                    if all(abs(z - w) > 1e-12 * max(1, abs(w)) for w in found):
                        found.append(z)
    return np.array([complex(z) for z in found], dtype=complex)


@pytest.mark.parametrize("terms", [
    [("1.234", 1.0), ("0.567", 2.0), ("0", 3.0)],     # the case: stable, no zero on the sheet
    [("1.234", 1.0), ("0.567", -2.0), ("0", 0.5)],    # two real zeros in the right half-plane
    [("1.987", 1.0), ("0.913", 0.4), ("0", 1.0)],     # degree 1987: a complex pair near the axis
])
def test_big_case_against_aberth_and_mpmath(terms):
    poly = FOPoly.from_terms(terms)
    res = fo_stability(poly)
    assert "principal sheet" in res.matignon.root_solver and res.matignon.degree_w > 1000
    aberth = matignon_test(poly, solver="aberth")
    assert res.matignon.n_unstable == aberth.n_unstable == res.argument_principle.n_unstable
    assert _same_roots(_roots(res.matignon), _roots(aberth))
    mine = _roots(res.matignon)
    oracle = _mp_sheet_roots([(a, c) for a, c in terms], 0.05, 20.0)
    assert _same_roots(mine, oracle, 1e-10) and _same_roots(oracle, mine, 1e-10), (mine, oracle)
    assert res.stable is bool(np.all(np.abs(np.angle(oracle)) > math.pi / 2))


def test_the_count_along_the_cut_is_the_number_of_sheet_zeros():
    from foanalysis.systems.sheet_roots import sheet_zero_count

    # s^a + 1: zeros s = exp(i (pi + 2 pi k) / a) with |arg| < pi, counted in closed form
    for a in (0.3, 0.5, 0.9, 1.5, 1.9, 2.5, 3.7):
        closed = sum(1 for k in range(-10, 10) if abs((math.pi + 2 * math.pi * k) / a) < math.pi)
        assert sheet_zero_count([a, 0.0], [1.0, 1.0]) == closed, a


def test_sheet_solver_refuses_what_it_cannot_find():
    # s^0.5 - 1/2 ... a double zero: (s^0.5 - 1)^2 = s - 2 s^0.5 + 1 has s = 1 twice
    res = matignon_test("s - 2 s^0.5 + 1", solver="sheet")
    assert not res.applicable and "could not all be found" in res.note
    assert matignon_test("s - 2 s^0.5 + 1", solver="dense").n_unstable == 2

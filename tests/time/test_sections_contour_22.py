"""The whole cascade's kernel from its generating function on a circle (issue 22, the cost criterion).

:func:`foanalysis.time.sections.contour_kernel` replaces the sections' Toeplitz solves where every pole
is stable for the scheme (:func:`~foanalysis.time.sections.contour_applies`).  Oracles, none of them the
code under test: the O(N^2) recursion of the same discrete scheme in extended precision (80-bit long
double, the column from its exact recurrences: the double recursion's own column rounding is up to 1e-9
of the response at q = 1.9), the double ``recursive_solve`` where it is well conditioned, and closed forms
(partial fractions of Mittag-Leffler functions, mpmath at 40 digits, checked against mpmath's Talbot
inversion).
"""
from fractions import Fraction

import mpmath as mp
import numpy as np
import pytest

from foanalysis.systems import fotf
from foanalysis.time import convolution, sections
from foanalysis.time.sections import (SCHEME_SECTOR, Realisation, contour_applies, realise,
                                      solve_realisation)
from test_sections_speed_22 import rhs  # the step's right-hand side (Lubich: the starting correction)

L, CL = np.longdouble, np.clongdouble
extended = pytest.mark.skipif(np.finfo(np.longdouble).eps > 1e-18, reason="long double is not extended here")


def _gl(q, n):
    k = np.arange(1, n, dtype=L)
    return np.concatenate(([L(1)], np.cumprod(L(1) - (L(q) + 1) / k)))


def column(q, n, dt, p):
    """The column of lambda = s^q: the series of c^q (1 - zeta)^q prod_r (1 - zeta/r)^q, in long double."""
    w = _gl(q, n).astype(CL)
    lead, roots = {1: (1, ()), 2: (L(3) / 2, (L(3),)),
                   3: (L(11) / 6, ((7 + 1j * np.sqrt(L(39))) / 4, (7 - 1j * np.sqrt(L(39))) / 4))}[p]
    for r in roots:
        w = np.convolve(w, _gl(q, n) * (CL(1) / CL(r)) ** np.arange(n))[:n]
    return w * L(lead) ** L(q) * L(dt) ** (-L(q))


def oracle(q, poles, zeros, f, dt, scheme):
    """prod (lambda - z) / prod (lambda - p) on f: one O(N^2) recursion per pole, long double."""
    n = f.size
    W = column(q, n, dt, 1 if scheme == "gl" else int(scheme[-1]))
    y = np.asarray(f, dtype=CL)
    for k, p in enumerate(poles):  # (W - z)/(W - p) x = x + (p - z) x/(W - p)
        A = W.copy()
        A[0] -= CL(p)
        v, rev = np.zeros(n, dtype=CL), A[::-1]
        for i in range(n):
            v[i] = (y[i] - (np.dot(rev[n - 1 - i: n - 1], v[:i]) if i else 0)) / A[0]
        y = y + (CL(p) - CL(zeros[k])) * v if k < len(zeros) else v
    return y.real.astype(float)


def sectioned(q, poles, zeros=()):
    return Realisation(Fraction(q).limit_denominator(100), (), (), np.array(zeros, dtype=complex),
                       np.array(poles, dtype=complex), 1.0)


def count_solves(monkeypatch):
    calls = []
    solve = convolution.toeplitz_solve
    monkeypatch.setattr(convolution, "toeplitz_solve", lambda A, r: calls.append(1) or solve(A, r))
    return calls


def edge_pair(q, scheme, margin):
    """A conjugate pole pair of modulus 2 at `margin` rad outside the scheme's sector q theta_p (or half
    way to the negative axis where that is nearer)."""
    sector = q * SCHEME_SECTOR[1 if scheme == "gl" else int(scheme[-1])]
    p = 2.0 * np.exp(1j * min(sector + margin, (sector + np.pi) / 2))
    return [p, p.conjugate()]


# --- the scheme's samples, against the extended-precision recursion --------------------------------

@extended
@pytest.mark.parametrize("scheme", ["gl", "lubich1", "lubich2", "lubich3"])
@pytest.mark.parametrize("q", [0.3, 0.8, 1.2, 1.5, 1.9])
def test_contour_equals_the_scheme(q, scheme):
    n = 600
    cases = [([-1.0, -2.0, -3.0, -4.0, -5.0], []),  # distinct real poles
             ([-1.0, -1.0, -1.0], []),  # a triple pole
             ([-1.0, -3.0], [-2.0]),  # a zero
             (edge_pair(q, scheme, 0.01) + [-1.0], []),  # a pair 0.01 rad from the stability edge
             (edge_pair(q, scheme, 0.05) * 2, []),  # a double pair near it
             (edge_pair(q, scheme, 0.3), [0.5 * np.exp(2j), 0.5 * np.exp(-2j)])]  # a pair of zeros
    for poles, zeros in cases:
        real = sectioned(q, poles, zeros)
        for dt in (1e-1, 1e-2, 1e-4):
            assert contour_applies(real, scheme, n)
            f = rhs(n, scheme)
            ref = oracle(q, poles, zeros, f, dt, scheme)
            err = np.max(np.abs(solve_realisation(real, f, dt, scheme) - ref))
            assert err <= 2e-12 * np.max(np.abs(ref)), (poles, zeros, dt, err / np.max(np.abs(ref)))


def test_contour_equals_the_double_recursion_where_it_is_well_conditioned(monkeypatch):
    # five distinct FO poles (the benchmark's system): no solve, the double O(N^2) recursion to 1e-12
    real = realise(fotf("1/((s^0.8+1)*(s^0.8+2)*(s^0.8+3)*(s^0.8+4)*(s^0.8+5))").num.to_fopoly(),
                   fotf("1/((s^0.8+1)*(s^0.8+2)*(s^0.8+3)*(s^0.8+4)*(s^0.8+5))").den.to_fopoly())
    assert real.sectioned and len(set(complex(p) for p in real.poles)) == 5
    n = 1500
    for scheme in ("gl", "lubich2", "lubich3"):
        f = rhs(n, scheme)
        ref = solve_realisation(real, f, 1e-3, scheme, method="recursive")
        calls = count_solves(monkeypatch)
        got = solve_realisation(real, f, 1e-3, scheme)
        assert not calls
        assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref)), scheme


# --- against closed forms --------------------------------------------------------------------------

def _ml_step(q, poles, t):
    """Step response of 1/prod(s^q - p_k), distinct p_k: sum_k r_k t^q E_(q,q+1)(p_k t^q), 40 digits."""
    out = []
    with mp.workdps(40):
        qm = mp.mpf(q)
        for x in t:
            total = 0
            for k, p in enumerate(poles):
                r = 1 / mp.fprod(mp.mpf(p) - mp.mpf(o) for j, o in enumerate(poles) if j != k)
                z = mp.mpf(p) * mp.mpf(x) ** qm
                total += r * mp.mpf(x) ** qm * mp.nsum(lambda j: z ** j / mp.gamma(qm * j + qm + 1), [0, mp.inf])
            out.append(float(total))
    return np.array(out)


def test_mittag_leffler_oracle_agrees_with_talbot():
    with mp.workdps(30):
        talbot = float(mp.invertlaplace(lambda s: 1 / (s * mp.fprod(s ** mp.mpf(0.8) + k for k in range(1, 6))),
                                        1.5, method="talbot"))
    assert abs(_ml_step(0.8, [-1, -2, -3, -4, -5], [1.5])[0] - talbot) < 1e-14


@pytest.mark.parametrize("scheme, order", [("gl", 1), ("lubich2", 2), ("lubich3", 3)])
def test_five_distinct_poles_converge_at_the_scheme_order(scheme, order):
    g = fotf("1/((s^0.8+1)*(s^0.8+2)*(s^0.8+3)*(s^0.8+4)*(s^0.8+5))")
    t_check = np.array([0.5, 1.0, 2.0])
    exact = _ml_step(0.8, [-1, -2, -3, -4, -5], t_check)
    errs = []
    for dt in (1e-2, 5e-3, 2.5e-3):
        t = np.arange(round(2.0 / dt) + 1) * dt
        y = g.step_response(t, method=scheme).y
        errs.append(np.max(np.abs(y[np.round(t_check / dt).astype(int)] - exact)))
    rates = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(rates > order - 0.3), (errs, rates)


# --- the rule: where the contour does not apply, the solves ----------------------------------------

def test_rule_is_the_scheme_sector():
    # BDF3's sector, pi - 86.03 deg: the largest |arg delta_3| on the unit circle
    theta = np.linspace(1e-9, np.pi, 200001)
    delta3 = np.polyval(np.array(sections.BDF_POLYNOMIALS[3])[::-1], np.exp(1j * theta))
    assert abs(np.max(np.abs(np.angle(delta3))) - SCHEME_SECTOR[3]) < 1e-9
    assert abs(np.degrees(np.pi - SCHEME_SECTOR[3]) - 86.03) < 0.01
    for scheme in ("gl", "lubich1", "lubich2", "lubich3"):
        assert contour_applies(sectioned(0.8, edge_pair(0.8, scheme, 1e-3)), scheme, 1000)
        assert not contour_applies(sectioned(0.8, edge_pair(0.8, scheme, -1e-3)), scheme, 1000)
    assert not contour_applies(sectioned(0.8, [0.0, -1.0]), "gl", 1000)  # a pole at the origin
    assert not contour_applies(sectioned(2.0, [-1.0]), "gl", 1000)  # no stable sector left
    assert not contour_applies(sectioned(0.8, [-1.0] * 20), "gl", 1000)  # too fast a growth: round-off
    assert contour_applies(sectioned(0.8, [-1.0] * 5), "gl", 1000)


@extended
def test_inside_the_bdf3_sector_the_solves_give_the_scheme(monkeypatch):
    # continuous-time stable (|arg p| > q pi/2) but within BDF3's sector: discrete-unstable at dt = 0.1
    q, n = 0.8, 400
    p = 2.0 * np.exp(1j * (q * SCHEME_SECTOR[3] - 0.02))
    assert abs(np.angle(p)) > q * np.pi / 2
    real = sectioned(q, [p, p.conjugate()])
    assert not contour_applies(real, "lubich3", n) and contour_applies(real, "lubich2", n)
    for dt in (1e-1, 1e-3):
        f = rhs(n, "lubich3")
        calls = count_solves(monkeypatch)
        got = solve_realisation(real, f, dt, "lubich3")
        assert calls
        ref = oracle(q, [p, p.conjugate()], [], f, dt, "lubich3")
        assert np.max(np.abs(got - ref)) <= 1e-11 * np.max(np.abs(ref))


def test_long_kernel_keeps_one_minus_zeta_accurate(monkeypatch):
    # N = 1e5, 1 - rho = 4e-5: 1 - zeta formed as it stands would lose 3e-13 of the response; here the
    # divide-and-conquer solve (a different algorithm, well conditioned for one pole at q = 0.5) is the
    # reference, to 1e-13 (measured 1.5e-14)
    real = sectioned(0.5, [-1.0])
    n, dt = 100_000, 1e-4
    got = solve_realisation(real, np.ones(n), dt, "gl")
    monkeypatch.setattr(sections, "contour_applies", lambda *a: False)
    ref = solve_realisation(real, np.ones(n), dt, "gl")
    assert np.max(np.abs(got - ref)) <= 1e-13 * np.max(np.abs(ref))

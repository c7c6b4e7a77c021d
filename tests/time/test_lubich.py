"""Lubich convolution quadrature (BDF-1/2/3 generating functions, Jin-Lazarov-Zhou starting
correction), Caputo initial conditions and biproper systems, against oracles that are not the code:
the BDF coefficients, binomial series and J.C.P. Miller's power recurrence in mpmath, sympy for the
starting-correction identity, Mittag-Leffler series in mpmath, closed forms (cos, sin, exp) and
mpmath's invertlaplace for the observed orders of convergence.

Issue 12.  Bugs found in review of 2af71bb (fixed in 3e2701f) are kept as regression tests
(comments "review of 2af71bb").
"""
import math
import warnings
from fractions import Fraction
from functools import lru_cache

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

import foanalysis
from foanalysis.errors import ParameterError, StabilityWarning
from foanalysis.time.weights import gl_weights
from foanalysis.time.lubich import STARTING_CORRECTION
from foanalysis.time.weights import lubich_weights

M = mp.mpf

# --------------------------------------------------------------------------------------------
# oracles
# --------------------------------------------------------------------------------------------


@lru_cache(maxsize=None)
def ml(z, alpha, beta="1", K=800, dps=60):
    """E_{alpha,beta}(z) for real z, |z| <= ~6: a fixed K-term series in mpmath."""
    a, b = Fraction(alpha), Fraction(beta)
    with mp.workdps(dps):
        A, B = M(a.numerator) / a.denominator, M(b.numerator) / b.denominator
        z = M(z)
        s, zk = M(0), M(1)
        for k in range(K):
            s += zk * mp.rgamma(A * k + B)
            zk *= z
        assert abs(zk) * abs(mp.rgamma(A * K + B)) < M(10) ** -40
        return float(s)


def ml_step(alpha, t):
    return 1.0 - ml(-(M(t) ** M(alpha)), alpha)


def invlap(F, t):
    with mp.workdps(30):
        return float(mp.invertlaplace(F, M(t), method="talbot"))


def bdf_poly(p):
    """delta_p(z) = sum_{i=1}^p (1 - z)^i / i as exact rational coefficients of z^0..z^p (sympy)."""
    z = sp.symbols("z")
    d = sp.expand(sum((1 - z) ** i / sp.Integer(i) for i in range(1, p + 1)))
    return [sp.Rational(c) for c in sp.Poly(d, z).all_coeffs()[::-1]]


def power_coeffs(poly, alpha, n, dps=30):
    """First n Taylor coefficients of poly(z)^alpha by Miller's recurrence (mpmath):
    w_0 = P_0^alpha, w_m = 1/(m P_0) sum_{k=1}^{min(m, deg)} ((alpha + 1) k - m) P_k w_{m-k}."""
    with mp.workdps(dps):
        P = [M(c.p) / c.q for c in poly]
        a = M(alpha)
        w = [P[0] ** a]
        for m in range(1, n):
            s = M(0)
            for k in range(1, min(m, len(P) - 1) + 1):
                s += ((a + 1) * k - m) * P[k] * w[m - k]
            w.append(s / (m * P[0]))
        return np.array([float(x) for x in w])


def observed_order(Ns, errs):
    """Least-squares slope of -log(err) against log(N)."""
    return -np.polyfit(np.log(Ns), np.log(errs), 1)[0]


# --------------------------------------------------------------------------------------------
# weights
# --------------------------------------------------------------------------------------------

BDF = {1: [1, -1], 2: [Fraction(3, 2), -2, Fraction(1, 2)], 3: [Fraction(11, 6), -3, Fraction(3, 2), Fraction(-1, 3)]}


@pytest.mark.parametrize("p", [1, 2, 3])
def test_weights_of_alpha_1_are_the_bdf_coefficients(p):
    w = lubich_weights(1.0, 12, p)
    ref = np.zeros(12)
    ref[: p + 1] = [float(c) for c in BDF[p]]
    assert np.max(np.abs(w - ref)) <= 4e-16 * 11 / 6
    # and the oracle is the BDF-p polynomial delta_p(z) = sum (1 - z)^i / i
    assert [float(c) for c in bdf_poly(p)] == [float(c) for c in BDF[p]]


@pytest.mark.parametrize("p", [1, 2, 3])
def test_weights_of_alpha_2_are_the_squared_polynomial(p):
    z = sp.symbols("z")
    d = sum(c * z**i for i, c in enumerate(bdf_poly(p)))
    ref = [float(c) for c in sp.Poly(sp.expand(d**2), z).all_coeffs()[::-1]]
    w = lubich_weights(2.0, 2 * p + 4, p)
    assert np.max(np.abs(w[: 2 * p + 1] - ref)) < 1e-14 and np.max(np.abs(w[2 * p + 1:])) < 1e-14


@pytest.mark.parametrize("alpha", [0.37, 1.3, -0.6, 2.5])
def test_order_1_weights_are_the_grunwald_letnikov_binomials(alpha):
    n = 40
    w = lubich_weights(alpha, n, 1)
    with mp.workdps(30):
        ref = np.array([float((-1) ** j * mp.binomial(M(alpha), j)) for j in range(n)])
    assert np.max(np.abs(w - ref)) < 1e-15 * max(1.0, np.abs(ref).max())
    assert np.array_equal(w, gl_weights(alpha, n))


@pytest.mark.parametrize("p", [2, 3])
@pytest.mark.parametrize("alpha", ["0.5", "1.8", "-0.7"])
def test_weights_against_miller_recurrence(alpha, p):
    # n = 5000 > 4096 exercises the FFT products
    n = 5000
    w = lubich_weights(float(alpha), n, p)
    ref = power_coeffs(bdf_poly(p), alpha, n)
    assert np.max(np.abs(w - ref)) < 1e-13 * np.abs(ref).max()
    big = np.abs(ref) > 1e-3 * np.abs(ref).max()
    assert np.max(np.abs(w - ref)[big] / np.abs(ref[big])) < 1e-13


@pytest.mark.parametrize("p", [1, 2, 3])
@pytest.mark.parametrize("alpha, n", [(0.63, 10), (1.4, 300), (0.63, 5000)])
def test_weights_of_alpha_and_minus_alpha_convolve_to_the_identity(alpha, n, p):
    a, b = lubich_weights(alpha, n, p), lubich_weights(-alpha, n, p)
    c = np.convolve(a, b)[:n]
    delta = np.zeros(n)
    delta[0] = 1.0
    # round-off of the sums: a few eps times sum |a_i| max |b_j| (the -1.4 weights grow like n^0.4)
    assert np.max(np.abs(c - delta)) < 1e-15 * np.abs(a).sum() * np.abs(b).max()


@pytest.mark.parametrize("args, match", [((0.5, 0, 2), "n must"), ((0.5, 5, 4), "order must"),
                                         ((0.5, 5, 0), "order must"), ((float("nan"), 5, 2), "alpha"),
                                         ((0.5, 2.5, 2), "n must"), (("x", 5, 2), "alpha")])
def test_weights_bad_input(args, match):
    with pytest.raises(ParameterError, match=match):
        lubich_weights(*args)


@pytest.mark.parametrize("p", [2, 3])
def test_starting_correction_identity_sympy(p):
    # delta_p(z) (z/(1-z) + sum_j a_j z^j) = 1 + O((1-z)^p), and the a_j are the unique solution
    z, x = sp.symbols("z x")
    a = sp.symbols(f"a1:{p}")
    d = sum(c * z**i for i, c in enumerate(bdf_poly(p)))
    expr = sp.expand(sp.cancel(d * (z / (1 - z) + sum(aj * z ** (j + 1) for j, aj in enumerate(a)))).subs(z, 1 - x))
    coeffs = sp.Poly(expr, x).all_coeffs()[::-1]
    sol = sp.solve([coeffs[0] - 1] + coeffs[1:p], a, dict=True)
    assert len(sol) == 1
    exact = [sol[0][aj] for aj in a]
    assert len(STARTING_CORRECTION[p]) == p - 1
    assert all(abs(float(e) - c) < 1e-15 for e, c in zip(exact, STARTING_CORRECTION[p]))
    # the identity with the module's coefficients (as rationals): order p exactly, not p + 1
    ar = [sp.Rational(Fraction(c).limit_denominator(1000)) for c in STARTING_CORRECTION[p]]
    e2 = sp.expand(sp.cancel(d * (z / (1 - z) + sum(c * z ** (j + 1) for j, c in enumerate(ar)))).subs(z, 1 - x))
    c2 = sp.Poly(e2, x).all_coeffs()[::-1]
    assert c2[0] == 1 and all(c == 0 for c in c2[1:p]) and c2[p] != 0
    assert STARTING_CORRECTION[1] == ()


# --------------------------------------------------------------------------------------------
# observed orders of convergence at a fixed time (step inputs)
# --------------------------------------------------------------------------------------------

T = 2.0
NS = {1: [1000, 2000, 4000, 8000], 2: [500, 1000, 2000, 4000], 3: [100, 200, 400, 800]}


def _errors_at_T(g, ref, p, kind="step"):
    errs = []
    for N in NS[p]:
        t = np.linspace(0, T, N + 1)
        errs.append(abs(getattr(g, f"{kind}_response")(t, method=f"lubich{p}").y[-1] - ref))
    return np.array(errs)


@pytest.mark.parametrize("p", [1, 2, 3])
@pytest.mark.parametrize("alpha", ["0.5", "1.3", "1.8"])
def test_observed_order_on_a_step(alpha, p):
    g = foanalysis.fotf(f"1/(s^{alpha}+1)")
    errs = _errors_at_T(g, ml_step(alpha, T), p)
    assert abs(observed_order(NS[p], errs) - p) < 0.1, errs
    assert errs[-1] < {1: 2e-4, 2: 1e-6, 3: 1e-8}[p]


@pytest.mark.parametrize("p", [1, 2, 3])
@pytest.mark.parametrize("alpha", ["1.3", "1.8"])
def test_observed_order_on_an_impulse(alpha, p):
    # impulse of 1/(s^a + 1) = t^(a-1) E_{a,a}(-t^a)
    g = foanalysis.fotf(f"1/(s^{alpha}+1)")
    ref = T ** (float(alpha) - 1) * ml(-(M(T) ** M(alpha)), alpha, alpha)
    errs = _errors_at_T(g, ref, p, "impulse")
    assert abs(observed_order(NS[p], errs) - p) < 0.1, errs


@pytest.mark.parametrize("p", [1, 2, 3])
def test_observed_order_multi_term(p):
    g = foanalysis.fotf("(s^0.5+2)/(s^1.5+s^0.7+3)")
    ref = invlap(lambda s: (s ** M("0.5") + 2) / (s * (s ** M("1.5") + s ** M("0.7") + 3)), T)
    errs = _errors_at_T(g, ref, p)
    assert abs(observed_order(NS[p], errs) - p) < 0.1, errs


@pytest.mark.parametrize("p", [2, 3])
def test_observed_order_multi_term_biproper(p):
    # (s^1.5 + 2 s^0.5 + 1)/(s^1.5 + s^0.7 + 3): biproper, feedthrough 1 and a fractional rest;
    # BDF-3 is pre-asymptotic below N = 400 here (local orders 2.4, 2.8, 2.9, 3.1 from N = 100)
    g = foanalysis.fotf("(s^1.5+2s^0.5+1)/(s^1.5+s^0.7+3)")
    ref = invlap(lambda s: (s ** M("1.5") + 2 * s ** M("0.5") + 1) / (s * (s ** M("1.5") + s ** M("0.7") + 3)), T)
    Ns = NS[p] if p == 2 else [400, 800, 1600]
    errs = []
    for N in Ns:
        t = np.linspace(0, T, N + 1)
        errs.append(abs(g.step_response(t, method=f"lubich{p}").y[-1] - ref))
    assert abs(observed_order(Ns, errs) - p) < 0.1, errs


def test_observed_order_3_on_a_smooth_forced_input():
    # u = cos t: u - u(0) = O(t^2), so BDF-3 with the u(0) correction keeps order 3;
    # oracle L^-1[G(s) s/(s^2+1)] at t = 2
    g = foanalysis.fotf("1/(s^1.3+1)")
    ref = invlap(lambda s: s / ((s**2 + 1) * (s ** M("1.3") + 1)), T)
    errs = []
    for N in NS[3]:
        t = np.linspace(0, T, N + 1)
        errs.append(abs(g.forced_response(t, np.cos(t), method="lubich3").y[-1] - ref))
    assert abs(observed_order(NS[3], errs) - 3) < 0.1, errs


# --------------------------------------------------------------------------------------------
# Caputo initial conditions
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("ic, closed", [([1.0, 0.0], np.cos), ([0.0, 1.0], np.sin)])
def test_caputo_ic_oscillator_lubich(ic, closed):
    # y'' + y = 0 with y(0), y'(0): observed order p at t = 4 and y(0) exact
    g = foanalysis.fotf("1/(s^2+1)")
    for p in (1, 2, 3):
        errs = []
        for N in NS[p][:3] if p > 1 else NS[p][:2]:
            t = np.linspace(0, 4.0, N + 1)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", StabilityWarning)
                y = g.forced_response(t, np.zeros(N + 1), method=f"lubich{p}", ic=ic).y
            assert abs(y[0] - ic[0]) < 1e-14
            errs.append(abs(y[-1] - closed(4.0)))
        Ns = (NS[p][:3] if p > 1 else NS[p][:2])
        assert abs(observed_order(Ns, errs) - p) < 0.1, (p, errs)


def test_caputo_ic_oscillator_combination():
    # y(0) = 2, y'(0) = -3: 2 cos t - 3 sin t, and linear in the initial conditions
    g = foanalysis.fotf("1/(s^2+1)")
    t = np.linspace(0, 4.0, 401)
    u = np.zeros(t.size)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)
        y = g.forced_response(t, u, method="lubich3", ic=[2.0, -3.0]).y
        y1 = g.forced_response(t, u, method="lubich3", ic=[1.0, 0.0]).y
        y2 = g.forced_response(t, u, method="lubich3", ic=[0.0, 1.0]).y
    assert np.max(np.abs(y - (2 * y1 - 3 * y2))) < 1e-10
    late = t >= 0.5  # O(h) on the first steps (non-uniform convergence of convolution quadrature)
    assert np.max(np.abs(y - (2 * np.cos(t) - 3 * np.sin(t)))[late]) < 1e-5


def test_caputo_ic_oscillator_exact():
    g = foanalysis.fotf("1/(s^2+1)")
    t = np.array([0.0, 0.3, 1.7, 4.2, 11.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)
        # step input plus y(0) = 1: y = 1 - cos t + cos t = 1
        r = g.step_response(t, method="exact", ic=[1.0, 0.0])
        assert np.max(np.abs(r.y - 1.0)) < 1e-13
        r = g.impulse_response(t, method="exact", ic=[0.0, 2.0])  # sin t + 2 sin t
        assert np.max(np.abs(r.y - 3 * np.sin(t))) < 1e-13


def test_caputo_ic_half_order_relaxation():
    # D^0.5 y + y = 0, y(0) = 2  ->  y = 2 E_0.5(-t^0.5)
    g = foanalysis.fotf("1/(s^0.5+1)")
    t = np.array([0.0, 0.01, 0.5, 2.0, 7.0])
    r = g.step_response(t, method="exact", ic=[2.0])
    ref = np.array([2.0] + [2 * ml(-mp.sqrt(x), "0.5") + ml_step("0.5", x) for x in t[1:]])
    assert np.max(np.abs(r.y - ref)) < 1e-12
    ref_T = 2 * ml(-mp.sqrt(T), "0.5")
    for p in (2, 3):
        errs = []
        for N in NS[p][:3]:
            tt = np.linspace(0, T, N + 1)
            y = g.forced_response(tt, np.zeros(N + 1), method=f"lubich{p}", ic=[2.0]).y
            assert y[0] == 2.0
            errs.append(abs(y[-1] - ref_T))
        assert abs(observed_order(NS[p][:3], errs) - p) < 0.1, (p, errs)


def test_caputo_ic_multi_term():
    # D^1.5 y + 0.5 D^0.5 y + y = 0, y(0) = 1, y'(0) = -0.5:
    # Y = (s^0.5 y0 + s^-0.5 y1 + 0.5 s^-0.5 y0) / (s^1.5 + 0.5 s^0.5 + 1)
    g = foanalysis.fotf("1/(s^1.5+0.5s^0.5+1)")
    y0, y1 = 1.0, -0.5

    def Y(s):
        return (s ** M("0.5") * y0 + s ** M("-0.5") * (y1 + 0.5 * y0)) / (s ** M("1.5") + M("0.5") * s ** M("0.5") + 1)

    t = np.array([0.4, 1.5, 3.0])
    ref = np.array([invlap(Y, x) for x in t])
    r = g.forced_response(np.linspace(0, 3, 301), np.zeros(301), method="lubich3", ic=[y0, y1])
    assert np.max(np.abs(r.y[[40, 150, 300]] - ref)) < 1e-5
    e = g.impulse_response(np.concatenate(([0.0], t)), method="exact", ic=[y0, y1]).y - np.concatenate(
        ([0.0], [invlap(lambda s: 1 / (s ** M("1.5") + M("0.5") * s ** M("0.5") + 1), x) for x in t]))
    assert abs(e[0] - y0) < 1e-14 and np.max(np.abs(e[1:] - ref)) < 1e-10


def test_caputo_ic_of_a_stable_system_gives_no_stability_warning():
    # review of 2af71bb: warned "(2) / (s + s^0.5) is not stable" -- the internal initial-condition system,
    # whose s^-0.5 numerator became a pole at 0; 2 E_0.5(-t^0.5) settles (fixed in 3e2701f)
    with warnings.catch_warnings():
        warnings.simplefilter("error", StabilityWarning)
        r = foanalysis.fotf("1/(s^0.5+1)").step_response(np.array([0.5, 2.0]), method="exact", ic=[2.0])
    assert np.all(np.isfinite(r.y))


def test_caputo_ic_three_values_above_order_two():
    # (s^1.1 + 1)^2 = s^2.2 + 2 s^1.1 + 1 (a double pole), step input, y(0), y'(0), y''(0) = 1, -0.5, 0.3:
    # Caputo: Y = (1/s + P(s)) / D(s), P = sum_k c_k sum_{j < ceil(a_k)} y^(j)(0) s^(a_k - 1 - j)
    ic = [1.0, -0.5, 0.3]
    g = foanalysis.fotf("1/(s^2.2+2s^1.1+1)")
    a, b = M("2.2"), M("1.1")

    def Y(s):
        P = sum(v * s ** (a - 1 - j) for j, v in enumerate(ic)) + 2 * sum(v * s ** (b - 1 - j) for j, v in enumerate(ic[:2]))
        return (1 / s + P) / (s**a + 2 * s**b + 1)

    probe = [1.0, 2.0, 4.0]
    ref = np.array([invlap(Y, x) for x in probe])
    r = g.step_response(np.array([0.0] + probe), method="exact", ic=ic)
    assert r.y[0] == 1.0 and np.max(np.abs(r.y[1:] - ref)) < 1e-10
    t = np.linspace(0, 4, 801)
    y = g.step_response(t, method="lubich3", ic=ic).y
    assert y[0] == 1.0 and np.max(np.abs(y[[200, 400, 800]] - ref)) < 1e-8


@pytest.mark.parametrize("ic, match", [([1.0, 2.0, 3.0], "at most 2"), ([float("nan")], "finite"),
                                       ("ab", "ic must"), ([1.0, 1.0], "at most 1")])
def test_caputo_ic_bad_input(ic, match):
    system = "1/(s^0.5+1)" if match == "at most 1" else "1/(s^1.3+1)"
    with pytest.raises(ParameterError, match=match):
        foanalysis.fotf(system).step_response(np.linspace(0, 1, 11), method="lubich2", ic=ic)


# --------------------------------------------------------------------------------------------
# biproper systems, delays, bad input
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("method", ["lubich1", "lubich2", "lubich3", "exact"])
def test_biproper_step_is_exp(method):
    # s/(s+1) step = e^-t, value 1 at t = 0+
    N = 400
    t = np.linspace(0, T, N + 1)
    y = foanalysis.fotf("s/(s+1)").step_response(t, method=method).y
    assert y[0] == 1.0
    # convolution quadrature is accurate to O(h^p) away from t = 0 (O(h) on the first steps)
    late = t >= 0.5
    tol = {"lubich1": 2e-3, "lubich2": 2e-5, "lubich3": 5e-8, "exact": 1e-14}[method]
    assert np.max(np.abs(y[late] - np.exp(-t[late]))) < tol
    assert np.max(np.abs(y[1:] - np.exp(-t[1:]))) < (1e-14 if method == "exact" else 1e-3)


@pytest.mark.parametrize("p", [1, 2, 3])
def test_biproper_fractional_step(p):
    # (s^0.5 + 2)/(s^0.5 + 1) = 1 + 1/(s^0.5 + 1): step = 2 - E_0.5(-t^0.5)
    g = foanalysis.fotf("(s^0.5+2)/(s^0.5+1)")
    errs = _errors_at_T(g, 1.0 + ml_step("0.5", T), p)
    assert abs(observed_order(NS[p], errs) - p) < 0.1, errs


@pytest.mark.parametrize("method", ["lubich1", "lubich2", "lubich3"])
def test_delay_on_the_grid_is_an_exact_shift(method):
    t = np.linspace(0, 3, 301)
    a = foanalysis.fotf("exp(-0.7s)/(s^1.3+1)").step_response(t, method=method).y
    b = foanalysis.fotf("1/(s^1.3+1)").step_response(t, method=method).y
    assert np.all(a[:70] == 0.0) and np.max(np.abs(a[70:] - b[:-70])) < 1e-15


@pytest.mark.parametrize("method, order", [("lubich2", 2), ("lubich3", 3)])
def test_delay_off_the_grid_is_interpolated_to_the_order(method, order):
    # 0.7 s is 0.7/0.012 = 58.3 and 116.7 steps: a Lagrange shift of degree p, against the exact method
    import warnings

    g = foanalysis.fotf("exp(-0.7s)/(s^1.3+1)")
    ts = np.array([1.596, 2.196, 3.096])  # on both grids
    exact = g.step_response(ts, method="exact").y
    errs = []
    for n in (300, 600):
        t = np.linspace(0, 3.6, n + 1)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            r = g.step_response(t, method=method)
        assert "interpolated" in r.scheme
        errs.append(np.max(np.abs(r.y[np.round(ts / (3.6 / n)).astype(int)] - exact)))
    assert np.log2(errs[0] / errs[1]) > order - 0.3, errs


@pytest.mark.parametrize("t, match", [([0.0, 1.0, 3.0], "uniformly"), ([1.0, 2.0, 3.0], "start at 0"),
                                      ([0.0], "at least 2"), ([0.0, float("nan")], "finite"),
                                      ([-1.0, 0.0, 1.0], "start at 0")])
def test_lubich_bad_grids(t, match):
    with pytest.raises(ParameterError, match=match):
        foanalysis.fotf("1/(s^1.3+1)").step_response(t, method="lubich2")


def test_lubich_bad_input_shape_and_impulse_singular():
    g = foanalysis.fotf("1/(s^1.3+1)")
    t = np.linspace(0, 1, 11)
    with pytest.raises(ParameterError, match="shape"):
        g.forced_response(t, np.ones(10), method="lubich3")
    with pytest.raises(ParameterError, match="singular"):
        foanalysis.fotf("1/(s^0.5+1)").impulse_response(t, method="lubich2")
    with pytest.raises(ParameterError, match="not strictly proper"):
        foanalysis.fotf("(s+1)/(s+2)").impulse_response(t, method="lubich2")


@pytest.mark.parametrize("method", ["lubich1", "lubich2", "lubich3"])
def test_lubich_refuses_improper_systems(method):
    # review of 2af71bb: garbage values without error; fast and exact refused it (fixed in 3e2701f)
    with pytest.raises(ParameterError, match="proper"):
        foanalysis.fotf("(s^2+1)/(s+1)").step_response(np.linspace(0, 1, 11), method=method)


@pytest.mark.parametrize("system", ["1/(s-1)", "1/(s^2+1)", "1/(s^2.5+1)"])
def test_lubich_warns_on_unstable_systems(system):
    # review of 2af71bb: no StabilityWarning from lubich1-3 (fast and exact warned; fixed in 3e2701f)
    with pytest.warns(StabilityWarning):
        foanalysis.fotf(system).step_response(np.linspace(0, 5, 101), method="lubich2")


def test_lubich_unstable_system_is_computed():
    # 1/(s - 1): step e^t - 1, third order at t = 2
    g = foanalysis.fotf("1/(s-1)")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)
        errs = _errors_at_T(g, math.expm1(T), 3)
    assert abs(observed_order(NS[3], errs) - 3) < 0.1, errs

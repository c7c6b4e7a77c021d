"""Exact sampled-data stability (foanalysis.paper.sampled_data) against independent oracles.

Oracles: a brute-force time-domain iteration of each recursion written directly from the
difference equations (RK4 for the ZOH filter, explicit/implicit Euler and trapezoidal steps),
scipy's matrix exponential, sympy-derived characteristic polynomials with an exact
Routh test after the bilinear map, closed-form limits (T -> 0), and eigenvalue perturbation.
"""
import math

import numpy as np
import pytest
import scipy.linalg
import sympy as sp
from hypothesis import given, settings, strategies as st

from foanalysis.errors import ParameterError
from foanalysis.paper.sampled_data import (
    METHODS,
    UPDATES,
    characteristic_polynomial,
    critical_sigma,
    spectral_radius,
    state_matrix,
    zoh_matrices,
)

PAPER = dict(beta=0.3, dt=0.004, m_d=1.0, b_d=44.0, k_e=8000.0)
CASES = [
    PAPER,
    dict(beta=0.7, dt=0.001, m_d=2.0, b_d=10.0, k_e=20000.0),
    dict(beta=0.1, dt=0.01, m_d=0.5, b_d=100.0, k_e=3000.0),
    dict(beta=0.5, dt=0.002, m_d=1.0, b_d=44.0, k_e=50000.0),
]
VARIANTS = [(m, u) for m in METHODS for u in UPDATES]


def _args(p):
    return p["beta"], p["dt"], p["m_d"], p["b_d"], p["k_e"]


# --------------------------------------------------------------------------------------------
# Brute force: iterate the loop in the time domain with plain floats, no matrices from the code.
# --------------------------------------------------------------------------------------------
def simulate(sigma, p, method, update, steps=3000, substeps=10):
    """Return |e_k| of the perturbation loop (f_d = 0) from e_0 = 1e-3, e'_0 = 0, rho = 0."""
    M = p["m_d"] / p["beta"]
    B = p["b_d"] / (p["beta"] * (1 - p["beta"]))
    T, ke = p["dt"], p["k_e"]
    g = sigma / B  # eq. 11: rho_k = rho_{k-1} + sigma beta (1-beta) c / b_d
    e, v, rho, c_prev = 1e-3, 0.0, 0.0, 0.0
    out = np.empty(steps)

    def rho_now(c_k):
        return rho + g * (c_prev if update == "previous" else c_k)

    if method == "zoh":
        h = T / substeps
        for k in range(steps):
            c = ke * e  # c = f_d - f_e with f_e = -k_e e (perturbation)
            rho = rho_now(c)
            u = -c - B * rho  # e_f - B rho, held over the period
            for _ in range(substeps):  # RK4 on e' = v, v' = (u - B v)/M
                k1e, k1v = v, (u - B * v) / M
                k2e, k2v = v + h / 2 * k1v, (u - B * (v + h / 2 * k1v)) / M
                k3e, k3v = v + h / 2 * k2v, (u - B * (v + h / 2 * k2v)) / M
                k4e, k4v = v + h * k3v, (u - B * (v + h * k3v)) / M
                e += h / 6 * (k1e + 2 * k2e + 2 * k3e + k4e)
                v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
            c_prev = c
            out[k] = abs(e)
        return out
    if method == "forward_euler":
        for k in range(steps):
            c = ke * e
            rho = rho_now(c)
            u = -c - B * rho
            e, v = e + T * v, v + T * (u - B * v) / M
            c_prev = c
            out[k] = abs(e)
        return out
    # implicit schemes: u_{k+1} = -k_e e_{k+1} - B rho_{k+1} enters the step; solve 2x2 per step.
    cur = update == "current"
    for k in range(steps):
        c = ke * e
        rho = rho_now(c)
        u = -c - B * rho
        # rho_{k+1} = rho_k + g c_k (previous) or rho_k + g k_e e_{k+1} (current)
        rho_base = rho + (0.0 if cur else g * c)
        kx = ke * (1 + sigma) if cur else ke  # coefficient of e_{k+1} in -u_{k+1}
        if method == "backward_euler":
            # e1 - T v1 = e ;  (M + B T) v1 + T kx e1 = M v - T B rho_base
            a11, a12, r1 = 1.0, -T, e
            a21, a22, r2 = T * kx, M + B * T, M * v - T * B * rho_base
        else:  # tustin (trapezoidal)
            # e1 - T/2 v1 = e + T/2 v ; (M + B T/2) v1 + T/2 kx e1 = (M - B T/2) v + T/2 (u - B rho_base)
            a11, a12, r1 = 1.0, -T / 2, e + T / 2 * v
            a21, a22, r2 = T / 2 * kx, M + B * T / 2, (M - B * T / 2) * v + T / 2 * (u - B * rho_base)
        det = a11 * a22 - a12 * a21
        e, v = (r1 * a22 - a12 * r2) / det, (a11 * r2 - a21 * r1) / det
        c_prev = c
        out[k] = abs(e)
    return out


def growth_rate(amp, window=100, skip=1000):
    """Per-step growth factor from the slope of the log of windowed maxima (after a transient)."""
    amp = amp[skip:]
    n = len(amp) // window
    peaks = np.log(amp[: n * window].reshape(n, window).max(axis=1))
    slope = np.polyfit(np.arange(n) * window, peaks, 1)[0]
    return math.exp(slope)


@pytest.mark.parametrize("method,update", VARIANTS)
@pytest.mark.parametrize("case", [0, 1, 2])
def test_critical_sigma_against_brute_force_iteration(method, update, case):
    p = CASES[case]
    crit = critical_sigma(*_args(p), method=method, update=update)
    if crit == 0:  # forward Euler at T B / M > 2: the filter discretisation itself is unstable
        assert (method, case) == ("forward_euler", 2)
        assert growth_rate(simulate(1e-3, p, method, update)) > 1.01
        return
    if crit == np.inf:  # backward Euler / Tustin with the current-sample law at case 2
        assert update == "current"
        for sigma in (1.0, 100.0):
            amp = simulate(sigma, p, method, update)
            assert amp[-100:].max() < 1e-2 * amp[:100].max()
        return
    for factor in (0.97, 1.03):
        sigma = factor * crit
        amp = simulate(sigma, p, method, update)
        rate = growth_rate(amp)
        # the iteration decays below the bound and grows above it ...
        assert (rate < 1) == (factor < 1), (factor, rate)
        # ... at the rate the spectral radius predicts
        assert rate == pytest.approx(spectral_radius(sigma, *_args(p), method, update), abs=2e-4)


def test_paper_zoh_bound_and_iteration_at_the_paper_range():
    # sigma = 0.05 (top of the paper's range) decays; the exact bound is 0.1901 for Sec. 4.1
    crit = critical_sigma(*_args(PAPER))
    assert crit == pytest.approx(0.19009, abs=1e-5)
    assert growth_rate(simulate(0.05, PAPER, "zoh", "previous")) < 0.95


# --------------------------------------------------------------------------------------------
# Exact ZOH discretisation against scipy's matrix exponential (and mpmath for tiny x)
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("beta,T,m_d,b_d", [(0.3, 0.004, 1, 44), (0.9, 0.02, 0.2, 300), (0.3, 1e-7, 1, 44),
                                            (0.5, 1e-4, 3, 1)])
def test_zoh_matrices_against_expm(beta, T, m_d, b_d):
    M, B = m_d / beta, b_d / (beta * (1 - beta))
    aug = np.zeros((3, 3))
    aug[0, 1], aug[1, 1], aug[1, 2] = 1.0, -B / M, 1.0 / M
    E = scipy.linalg.expm(aug * T)  # [[Phi, Gamma], [0, 1]]
    Phi, Gamma = zoh_matrices(beta, T, m_d, b_d)
    np.testing.assert_allclose(Phi, E[:2, :2], rtol=1e-12, atol=0)
    np.testing.assert_allclose(Gamma, E[:2, 2], rtol=1e-10, atol=0)


def test_zoh_series_branch_against_mpmath():
    import mpmath as mp

    mp.mp.dps = 40
    beta, m_d, b_d = 0.3, 1.0, 44.0
    M, B = m_d / beta, b_d / (beta * (1 - beta))
    for T in (1e-9, 1e-6, 1.5e-4, 1.7e-4):  # x = B T / M on both sides of the 1e-2 switch
        a = mp.mpf(B) / mp.mpf(M)
        Tm = mp.mpf(T)
        g1 = (Tm - (1 - mp.exp(-a * Tm)) / a) / (a * mp.mpf(M))
        g2 = (1 - mp.exp(-a * Tm)) / (a * mp.mpf(M))
        _, Gamma = zoh_matrices(beta, T, m_d, b_d)
        assert float(Gamma[0]) == pytest.approx(float(g1), rel=1e-13)
        assert float(Gamma[1]) == pytest.approx(float(g2), rel=1e-13)


# --------------------------------------------------------------------------------------------
# Characteristic polynomials against an independent sympy derivation + exact Routh test
# --------------------------------------------------------------------------------------------
z, s = sp.symbols("z s")


def sympy_char_poly(sigma, p, method, update):
    """1 + k_e H(w(z)) (1 + sigma D(z)) with D = 1/(z-1) or z/(z-1), as an exact polynomial."""
    beta, T, m_d, b_d, k_e = (sp.nsimplify(v) for v in _args(p))
    sig = sp.nsimplify(sigma)
    M, B = m_d / beta, b_d / (beta * (1 - beta))
    w = {"tustin": 2 / T * (z - 1) / (z + 1), "backward_euler": (z - 1) / (T * z),
         "forward_euler": (z - 1) / T}[method]
    H = 1 / (M * w**2 + B * w)
    D = 1 / (z - 1) if update == "previous" else z / (z - 1)
    num, _ = sp.fraction(sp.together(1 + k_e * H * (1 + sig * D)))
    return sp.Poly(sp.expand(num), z)


def routh_hurwitz(coeffs):
    """Exact Routh test: True iff every root of the polynomial (highest power first) has Re < 0."""
    c = [sp.nsimplify(v) for v in coeffs]
    if c[0] < 0:
        c = [-v for v in c]
    rows = [c[0::2], c[1::2]]
    while len(rows) < len(c):
        a, b = rows[-2], rows[-1] + [0] * (len(rows[-2]) - len(rows[-1]))
        if b[0] == 0:
            return False
        rows.append([(b[0] * a[i + 1] - a[0] * b[i + 1]) / b[0] for i in range(len(a) - 1)] or [0])
    return all(r[0] > 0 for r in rows)


def exact_schur_stable(poly):
    """All roots in |z| < 1, decided exactly: z = (1 + x)/(1 - x) then Routh-Hurwitz in x."""
    x = sp.symbols("x")
    n = poly.degree()
    q = sp.Poly(sp.expand(sp.cancel(poly.as_expr().subs(z, (1 + x) / (1 - x)) * (1 - x) ** n)), x)
    assert q.degree() == n  # no root at z = -1
    return routh_hurwitz(q.all_coeffs())


def test_routh_hurwitz_oracle_itself():
    # (s+1)(s+2)(s+3) stable; (s-1)(s+2)(s+3) not; s^3 + s^2 + 2 s + 8 not (a2 a1 < a3 a0)
    assert routh_hurwitz([1, 6, 11, 6])
    assert not routh_hurwitz([1, 4, 1, -6])
    assert not routh_hurwitz([1, 1, 2, 8])
    assert routh_hurwitz([1, 2, 2, 2]) and not routh_hurwitz([1, 1, 1, 1])  # a2 a1 = a3 a0: marginal


@pytest.mark.parametrize("method", ["tustin", "backward_euler", "forward_euler"])
@pytest.mark.parametrize("update", UPDATES)
def test_characteristic_polynomial_against_sympy(method, update):
    p, sigma = CASES[1], 0.123
    ref = np.array([float(v) for v in sympy_char_poly(sigma, p, method, update).all_coeffs()])
    got = characteristic_polynomial(sigma, *_args(p), method, update)
    np.testing.assert_allclose(got / got[0], ref / ref[0], rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("method", ["tustin", "backward_euler", "forward_euler"])
@pytest.mark.parametrize("update", UPDATES)
@pytest.mark.parametrize("case", [0, 2])
def test_critical_sigma_against_exact_jury(method, update, case):
    p = CASES[case]
    crit = critical_sigma(*_args(p), method=method, update=update)
    if crit == 0:  # forward Euler at case 2: unstable for every sigma > 0
        assert not exact_schur_stable(sympy_char_poly(sp.Rational(1, 1000), p, method, update))
        return
    if crit == np.inf:  # no crossing: stable for every sigma > 0
        for sigma in (sp.Rational(1, 1000), 1, 10**6):
            assert exact_schur_stable(sympy_char_poly(sigma, p, method, update))
        return
    below = sympy_char_poly(sp.Rational(repr(crit * (1 - 1e-6))), p, method, update)
    above = sympy_char_poly(sp.Rational(repr(crit * (1 + 1e-6))), p, method, update)
    assert exact_schur_stable(below)
    assert not exact_schur_stable(above)


@pytest.mark.parametrize("update", UPDATES)
@pytest.mark.parametrize("case", range(4))
def test_state_matrix_eigenvalues_are_the_polynomial_roots(update, case):
    p = CASES[case]
    eig = np.sort_complex(np.linalg.eigvals(state_matrix(0.07, *_args(p), update=update)))
    roots = np.sort_complex(np.roots(characteristic_polynomial(0.07, *_args(p), "zoh", update)))
    np.testing.assert_allclose(eig, roots, atol=1e-9)


# --------------------------------------------------------------------------------------------
# Closed forms and limits
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("case", range(4))
def test_tustin_previous_equals_routh_bound_of_tustin_approximation(case):
    # Tustin maps Re s < 0 onto |z| < 1 bijectively, and 1/(z-1) = (1 - Ts/2)/(Ts) there; Routh on
    # M T s^3 + B T s^2 + k_e T (1 - sigma/2) s + sigma k_e gives sigma < B T / (M + B T / 2).
    p = CASES[case]
    M, B = p["m_d"] / p["beta"], p["b_d"] / (p["beta"] * (1 - p["beta"]))
    assert critical_sigma(*_args(p), method="tustin") == pytest.approx(B * p["dt"] / (M + B * p["dt"] / 2), rel=1e-9)


@pytest.mark.parametrize("method,update", VARIANTS)
def test_small_T_limit_is_the_continuous_integral_law_bound(method, update):
    # T -> 0: rho' = sigma c / (B T); M T s^3 + B T s^2 + k_e T s + sigma k_e is Hurwitz iff
    # sigma < B T / M = b_d T / ((1 - beta) m_d) (Routh), independent of k_e.
    p = dict(PAPER)
    errs = []
    for T in (1e-3, 1e-4, 1e-5, 1e-6):
        p["dt"] = T
        limit = p["b_d"] * T / ((1 - p["beta"]) * p["m_d"])
        errs.append(abs(critical_sigma(*_args(p), method=method, update=update) / limit - 1))
    assert errs[-1] < 2e-4
    assert all(a > b for a, b in zip(errs, errs[1:]))  # converges monotonically, O(T)
    assert errs[1] / errs[2] == pytest.approx(10, rel=0.05)


def test_integrator_root_and_sign_of_the_adaptive_law():
    # near sigma = 0 the rho-integrator root is z = 1 - sigma + O(sigma^2): eq. 11 as printed is a
    # negative feedback; the opposite sign (sigma < 0) is unstable for every sigma.
    for sig in (1e-4, -1e-4):
        eig = np.linalg.eigvals(state_matrix(sig, *_args(PAPER)))
        assert np.min(np.abs(eig - (1 - sig))) < 1e-6
    sig = -np.geomspace(1e-6, 10, 200)
    for method, update in VARIANTS:
        for p in CASES:
            assert np.all(spectral_radius(sig, *_args(p), method, update) > 1)


def test_no_stable_sigma_when_the_proportional_loop_is_unstable():
    p = dict(PAPER, k_e=2e6)  # sampled spring loop alone (sigma = 0) already unstable
    assert critical_sigma(*_args(p)) == 0.0
    assert np.all(spectral_radius(np.geomspace(1e-6, 1, 50), *_args(p)) > 1)


@settings(max_examples=60, deadline=None)
@given(beta=st.floats(0.02, 0.98), T=st.floats(1e-4, 2e-2), m_d=st.floats(0.1, 10), b_d=st.floats(1, 300),
       k_e=st.floats(100, 1e5), variant=st.sampled_from(VARIANTS))
def test_critical_sigma_is_the_first_crossing(beta, T, m_d, b_d, k_e, variant):
    method, update = variant
    crit = critical_sigma(beta, T, m_d, b_d, k_e, method, update)
    if crit == 0:
        assert spectral_radius(1e-9, beta, T, m_d, b_d, k_e, method, update) >= 1 - 1e-12
        return
    if crit == np.inf:  # only the current-sample Tustin/backward-Euler variants never cross
        assert method in ("tustin", "backward_euler") and update == "current"
        assert np.all(spectral_radius(np.geomspace(1e-4, 1e3, 400), beta, T, m_d, b_d, k_e, method, update) < 1)
        return
    scan = np.linspace(crit * 1e-3, crit * (1 - 1e-4), 400)  # dense scan: stable all the way
    assert np.all(spectral_radius(scan, beta, T, m_d, b_d, k_e, method, update) < 1)
    assert spectral_radius(crit * (1 + 1e-4), beta, T, m_d, b_d, k_e, method, update) > 1


def test_broadcasting_equals_pointwise():
    sig = np.array([[0.01], [0.1], [0.3]])
    beta = np.array([0.2, 0.5, 0.8, 0.95])
    grid = spectral_radius(sig, beta, 0.004, 1.0, 44.0, 8000.0)
    crit = critical_sigma(beta, np.array([[0.001], [0.004]]), 1.0, 44.0, 8000.0, method="tustin")
    assert grid.shape == (3, 4) and crit.shape == (2, 4)
    for i in range(3):
        for j in range(4):
            assert grid[i, j] == spectral_radius(float(sig[i, 0]), float(beta[j]), 0.004, 1.0, 44.0, 8000.0)
    assert crit[1, 2] == critical_sigma(0.8, 0.004, 1.0, 44.0, 8000.0, method="tustin")


# --------------------------------------------------------------------------------------------
# Bad input
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs,match", [
    (dict(dt=0.0), r"dt must be in \(0, inf\), got 0"),
    (dict(dt=-1e-3), r"dt must be in \(0, inf\)"),
    (dict(beta=0.0), r"beta must be in \(0, 1\)"),
    (dict(beta=1.0), r"beta must be in \(0, 1\).*got 1"),
    (dict(beta=1.7), r"beta must be in \(0, 1\).*got 1.7"),
    (dict(m_d=0.0), r"m_d must be in \(0, inf\)"),
    (dict(b_d=-44.0), r"b_d must be in \(0, inf\)"),
    (dict(k_e=0.0), r"k_e must be in \(0, inf\)"),
    (dict(dt=float("nan")), r"dt must be finite, got nan"),
    (dict(k_e=float("inf")), r"k_e must be finite, got inf"),
    (dict(beta=[0.3, 1.2]), r"beta must be in \(0, 1\).*got 1.2"),
    (dict(dt="abc"), r"dt must be a real number"),
])
def test_bad_parameters(kwargs, match):
    p = dict(PAPER, **kwargs)
    with pytest.raises(ParameterError, match=match):
        spectral_radius(0.1, **p)
    with pytest.raises(ParameterError, match=match):
        critical_sigma(**p)


def test_bad_sigma_method_update():
    with pytest.raises(ParameterError, match=r"sigma must be finite, got nan"):
        spectral_radius(float("nan"), **PAPER)
    with pytest.raises(ParameterError, match=r"method must be one of zoh, tustin.*got 'euler'"):
        critical_sigma(**PAPER, method="euler")
    with pytest.raises(ParameterError, match=r"update must be one of previous, current, got 'next'"):
        spectral_radius(0.1, **PAPER, update="next")


# --------------------------------------------------------------------------------------------
# Which discretisation the paper's S ~ (1 - Ts)/(Ts) is
# --------------------------------------------------------------------------------------------
def test_paper_approximation_is_the_backward_euler_loop():
    # Laurent series: 1/(e^{Ts} - 1) = 1/(Ts) - 1/2 + Ts/12 + ...; the paper's (1 - Ts)/(Ts) has -1
    T_, w = sp.symbols("T w", positive=True)
    laurent = sp.series(1 / (sp.exp(T_ * w) - 1), w, 0, 2).removeO()
    assert sp.simplify(laurent - (1 / (T_ * w) - sp.Rational(1, 2) + T_ * w / 12)) == 0
    # 1/(z - 1) under the backward-Euler map z = 1/(1 - T w) is exactly (1 - T w)/(T w)
    assert sp.simplify(1 / (1 / (1 - T_ * w) - 1) - (1 - T_ * w) / (T_ * w)) == 0
    # so the backward-Euler loop (previous-sample law), written in w = (z - 1)/(T z), has the corrected
    # eq. 17 polynomial (1-b) m T w^3 + b_d T w^2 + b(1-b) k_e T (1 - sigma) w + b(1-b) sigma k_e
    p, sigma = CASES[0], sp.Rational(1, 10)
    Pz = sympy_char_poly(sigma, p, "backward_euler", "previous").as_expr()
    beta, T, m_d, b_d, k_e = (sp.nsimplify(v) for v in _args(p))
    eq17 = ((1 - beta) * m_d * T * w**3 + b_d * T * w**2 + beta * (1 - beta) * k_e * T * (1 - sigma) * w
            + beta * (1 - beta) * sigma * k_e)
    ratio = sp.cancel(Pz.subs(z, 1 / (1 - T * w)) * (1 - T * w) ** 3 / eq17)
    assert ratio.free_symbols == set() and ratio != 0
    # ... yet its |z| < 1 region, |1 - T w| > 1, is larger than Re w < 0: the discrete loop's bound is
    # above the Routh bound of eq. 17 (= derived)
    from foanalysis.paper.bounds import sigma_bound_derived

    assert critical_sigma(*_args(p), method="backward_euler") > float(sigma_bound_derived(*_args(p)[:4]))


@pytest.mark.parametrize("beta", [1e-9, 1e-6, 1e-3])
def test_critical_sigma_at_tiny_beta_matches_bisection_of_the_spectral_radius(beta):
    # A crossing near z = +1 (cos theta -> 1) must not be rejected as round-off.
    from foanalysis.paper.sampled_data import critical_sigma, spectral_radius

    lo, hi = 0.0, 1.0
    assert spectral_radius(hi, beta, 0.004, 1.0, 44.0, 8000.0) > 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if spectral_radius(mid, beta, 0.004, 1.0, 44.0, 8000.0) < 1.0 else (lo, mid)
    assert float(critical_sigma(beta, 0.004, 1.0, 44.0, 8000.0)) == pytest.approx(0.5 * (lo + hi), rel=1e-6)

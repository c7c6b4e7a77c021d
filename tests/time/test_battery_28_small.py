"""Issue 28, "Smaller" findings in time/: the Mittag-Leffler function far from the origin, and the
order of ``lubich3`` on inputs that do not start as a step.

Oracles: mpmath at high precision (closed forms E_{1/2}(z) = exp(z^2) erfc(-z), E_1 = exp,
E_2(z) = cosh(sqrt z), their beta-shifts by E_{a,a+b}(z) = (E_{a,b}(z) - 1/Gamma(b)) / z, and the
power series where the cancellation is affordable).
"""
import warnings

import mpmath as mp
import numpy as np
import pytest

from foanalysis import mittag_leffler


def _closed(z, alpha, beta):
    """E_{alpha,beta}(z) in mpmath for alpha in {1/2, 1, 2} and beta = 1 + j alpha."""
    z = mp.mpc(z)
    base = {0.5: lambda: _half(z), 1.0: lambda: mp.exp(z),
            2.0: lambda: mp.cosh(mp.sqrt(z))}[alpha]()
    b = mp.mpf(1)
    while b < beta - 1e-12:
        base = (base - 1 / mp.gamma(b)) / z
        b += alpha
    return base


def _half(z):
    """exp(z^2) erfc(-z); for Re z < 0 as U(1/2, 1/2, z^2) / sqrt(pi) (mpmath's erfc fails at 1e50)."""
    if mp.re(z) < 0:
        return mp.hyperu(0.5, 0.5, z * z) / mp.sqrt(mp.pi)
    return mp.exp(z * z) * mp.erfc(-z)


def _series(z, alpha, beta):
    """The power series, summed at the working precision until well past its largest term."""
    z, a, b = mp.mpc(z), mp.mpf(alpha), mp.mpf(beta)
    total, power, k = mp.mpc(0), mp.mpc(1), 0
    past = 2 * abs(z) ** (1 / a) / a + 30  # the terms peak near k = |z|^(1/alpha) / alpha
    while True:
        term = power * mp.rgamma(a * k + b)
        total += term
        k += 1
        power *= z
        if k > past and abs(term) < mp.eps * abs(total):
            return total


def _close(value, exact, rtol):
    exact = complex(exact)
    return abs(value - exact) <= rtol * abs(exact)


@pytest.mark.parametrize("alpha,beta", [(0.5, 1.0), (0.5, 1.5), (0.5, 2.0), (1.0, 1.0), (1.0, 2.0),
                                        (2.0, 1.0), (2.0, 3.0)])
def test_large_arguments_against_closed_forms(alpha, beta):
    """Negative, imaginary and oblique arguments out to 1e300, wherever the value is finite."""
    with mp.workdps(50):
        checked = 0
        for r in (1e3, 1e8, 1e50, 1e300):
            for unit in (-1, 1j, -1j, np.exp(0.75j * np.pi), np.exp(0.9j * np.pi), np.exp(-0.6j * np.pi)):
                z = r * unit
                exact = _closed(z, alpha, beta)
                if not 1e-300 < abs(exact) < 1e300:
                    continue
                with warnings.catch_warnings():
                    warnings.simplefilter("error")
                    value = mittag_leffler(z, alpha, beta)
                # The condition number of E at large |z| is about |s| = |z|^(1/alpha) (the phase
                # of exp(s)): the rounding of z itself costs |s| * 1e-16.
                cond = np.exp(min(np.log(abs(z)) / alpha, 700.0))
                assert _close(value, exact, 1e-12 + 1e-15 * cond), (z, value, exact)
                checked += 1
        assert checked >= 8


def test_the_reported_case_overflows_to_inf_with_a_warning():
    # E_{1/2}(1e300) = exp(1e600) erfc(-1e300): beyond the float range, a real +inf.
    with pytest.warns(RuntimeWarning, match=r"overflows.*1e\+300"):
        value = mittag_leffler(1e300, 0.5)
    assert value.real == np.inf and value.imag == 0.0
    with pytest.warns(RuntimeWarning, match="overflows"):
        values = mittag_leffler(np.array([700.0, 1e10, -3.0]), 0.9)
    assert np.all(values[:2].real == np.inf)
    assert _close(values[2], _series(-3.0, 0.9, 1.0), 1e-12)


@pytest.mark.parametrize("z", [40 * np.exp(1j * np.pi / 8), 50 * np.exp(-1j * np.pi / 7), 100 * np.exp(0.3j)])
def test_complex_overflow_keeps_the_signs_of_its_components(z):
    with mp.workdps(40):
        exact = _closed(z, 0.5, 1.0)
        assert abs(exact) > mp.mpf("1e309")
        sign = (mp.sign(mp.re(exact)), mp.sign(mp.im(exact)))
    with pytest.warns(RuntimeWarning, match="overflows"):
        value = mittag_leffler(z, 0.5)
    assert np.isinf(value.real) and np.isinf(value.imag)
    assert (np.sign(value.real), np.sign(value.imag)) == sign


def test_large_negative_arguments_keep_their_asymptotic_value():
    # E_{a,b}(-x) ~ 1 / (x Gamma(b - a)): the library returned 0 below 1e-200.
    for alpha, beta in [(0.5, 1.0), (0.9, 1.0), (1.5, 2.0), (0.7, 0.4)]:
        for x in (1e200, 1e300):
            value = mittag_leffler(-x, alpha, beta)
            assert _close(value, 1 / (x * mp.gamma(beta - alpha)), 1e-13), (alpha, beta, x, value)


@pytest.mark.parametrize("alpha,beta", [(0.3, 1.0), (0.9, 1.0), (0.9, 2.3), (1.5, 0.5), (1.5, 1.0), (1.9, 2.7)])
def test_general_orders_against_the_series_across_the_switch(alpha, beta):
    """|z|^(1/alpha) from 30 to 60, around the switch to the asymptotic expansion, every direction."""
    with mp.workdps(70):
        for rho in (30.0, 39.9, 40.1, 60.0):
            for angle in np.linspace(-np.pi, np.pi, 7):
                z = rho ** alpha * complex(np.cos(angle), np.sin(angle))
                exact = _series(z, alpha, beta)
                value = mittag_leffler(z, alpha, beta)
                assert _close(value, exact, 3e-13), (rho, angle, value, complex(exact))


def test_a_nan_never_comes_silently(monkeypatch):
    import pymittagleffler

    monkeypatch.setattr(pymittagleffler, "mittag_leffler", lambda z, a, b: np.full(np.shape(z), np.nan + 0j))
    with pytest.warns(RuntimeWarning, match="NaN at z = "):
        mittag_leffler(0.5, 0.8)


# --- lubich3 on inputs with u'(0) != 0 -------------------------------------------------------


def test_slope_correction_is_the_one_the_bdf_identity_needs():
    """delta_p(z)^(m+1) (sum_n n^m z^n / m! + corrections) = 1 + O((1 - z)^p), derived with sympy."""
    import sympy as sp

    from foanalysis.time.lubich import SLOPE_CORRECTION

    z, x = sp.symbols("z x")  # x = 1 - z

    def residual(p, m, corr):
        delta = sum((1 - z) ** i / sp.Integer(i) for i in range(1, p + 1))
        moment = z / (1 - z)  # sum_{n>=1} n^m z^n = (z d/dz)^m z/(1 - z)
        for _ in range(m):
            moment = z * sp.diff(moment, z)
        expr = delta ** (m + 1) * (moment / sp.factorial(m) + sum(c * z ** j for j, c in enumerate(corr, 1)))
        return sp.expand(sp.series(sp.simplify(expr.subs(z, 1 - x)), x, 0, p).removeO() - 1)

    b = sp.Symbol("b")
    assert sp.solve(residual(3, 1, [b]), b) == [sp.Rational(1, 12)]
    assert abs(SLOPE_CORRECTION[3][0] - 1 / 12) < 1e-16
    assert residual(3, 1, []) != 0  # uncorrected: second order (what issue 28 measured)
    for p, m in [(2, 1), (3, 2), (3, 3)]:
        assert residual(p, m, []) == 0  # nothing needed there
    # The causal estimate h u'(0) ~ u_1 - u_0 errs by c h^2 z, harmless to the t^2 term at order 3.
    assert residual(3, 2, [sp.Symbol("c")]) == 0
    assert SLOPE_CORRECTION[1] == SLOPE_CORRECTION[2] == ()


def _ramp_exact(t):
    # Y = 1/(s^2 (s^0.5 + 1)): L[t^(b-1) E_{a,b}(-t^a)] = s^(a-b)/(s^a + 1) with a = 0.5, b = 2.5.
    return float(t ** 1.5 * _series(-mp.sqrt(t), 0.5, 2.5).real)


def _sin_exact(t):
    return float(mp.invertlaplace(lambda s: 1 / ((s * s + 1) * (mp.sqrt(s) + 1)), t, method="talbot"))


@pytest.mark.parametrize("name,u,exact", [("ramp", lambda t: t, _ramp_exact), ("sin", np.sin, _sin_exact)])
def test_lubich3_is_third_order_on_inputs_that_start_as_a_ramp(name, u, exact):
    from foanalysis import fotf

    g = fotf("1/(s^0.5+1)")
    times = (1.0, 2.0)
    with mp.workdps(30):
        ref = np.array([exact(x) for x in times])
    errors = []
    for n in (40, 80, 160):
        t = np.arange(2 * n + 1) / n
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the step-doubling estimate's own verdict is not the point
            y = g.forced_response(t, u(t), method="lubich3").y
        errors.append(np.max(np.abs(y[[n * int(x) for x in times]] - ref)))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 2.7), (errors, orders)  # 2.0 before the slope correction

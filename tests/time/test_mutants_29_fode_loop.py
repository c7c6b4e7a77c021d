"""Issue 29: oracle tests for mutants of the time responses that the suite let through.

The FODE solver's grid check, its handling of what f returns and its nominal (cap) order against the
observed order of closed forms; FOTimeResponse.as_dict's keys; the loop with a nonlinear plant and a
delay that is not a whole number of steps against the method of steps; mittag_leffler's message.
"""
import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.special import erfcx, gamma

from foanalysis.errors import ParameterError
from foanalysis.time.fode import solve_fode
from foanalysis.time.fode_plant import fode_plant
from foanalysis.time.loop import simulate_loop
from foanalysis.time.mittag_leffler import mittag_leffler


@pytest.mark.parametrize("t", [np.linspace(0, 1, 12).reshape(2, 6), np.linspace(0, 1, 11)[None, :], 1.0])
def test_fode_grid_must_be_1d(t):
    with pytest.raises(ParameterError, match=r"t must be a 1-D array, got shape"):
        solve_fode(lambda s, y: -y, 0.5, 1.0, t, estimate=False)


@pytest.mark.parametrize("bad", ["abc", None])
def test_fode_f_returning_a_non_number_is_named(bad):
    with pytest.raises(ParameterError, match=r"f\(t, y\) must return a number|f\(t, y\) is not finite"):
        solve_fode(lambda s, y: bad, 0.5, 1.0, np.linspace(0, 1, 9), estimate=False)
    with pytest.raises(ParameterError, match=r"f\(t, y\) must return a number, got 'abc' at t = 0"):
        solve_fode(lambda s, y: "abc", 0.5, 1.0, np.linspace(0, 1, 9), estimate=False)


def test_fode_system_with_f_returning_a_list_matches_closed_form():
    # D^0.5 y_i = -c_i y_i, y_i(0) = 1: y_i = E_{1/2}(-c_i t^0.5) = erfcx(c_i sqrt t); f returns a list
    c = np.array([1.0, 2.0])
    t = np.linspace(0, 1, 129)
    res = solve_fode(lambda s, y: [-c[0] * y[0], -c[1] * y[1]], 0.5, [1.0, 1.0], t, estimate=False)
    want = erfcx(np.sqrt(t)[:, None] * c[None, :])
    np.testing.assert_allclose(res.y.reshape(t.size, 2), want, atol=1e-2)  # O(h^1.5) near t = 0
    np.testing.assert_allclose(res.y[-1], want[-1], atol=1e-4)


def _errors(f, alpha, y0, exact, t, method):
    out = []
    for tt in (t, t[::2], t[::4]):
        r = solve_fode(f, alpha, y0, tt, method=method, estimate=False)
        out.append(abs(float(np.ravel(r.y)[-1]) - float(exact(tt[-1:])[0])))  # at t = 1
    return out


def test_abm_reported_order_follows_observed_order_of_a_linear_equation():
    # D^0.5 y = -y: f(t, y(t)) ~ t^0.5, so ABM converges with order 1 + alpha = 1.5 (Diethelm et al.)
    t = np.linspace(0, 1, 257)
    e = _errors(lambda s, y: -y, 0.5, 1.0, lambda tt: erfcx(np.sqrt(tt)), t, "abm")
    p_true = math.log2(e[1] / e[0])
    assert 1.4 < p_true < 1.7
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = solve_fode(lambda s, y: -y, 0.5, 1.0, t, method="abm")
    assert 1.0 < res.order <= 1.5 + 1e-12  # near the observed order, never above the nominal one
    assert res.error_estimate[-1] >= e[0]


def test_abm_reported_order_capped_at_nominal_1_plus_alpha():
    # D^0.3 y = t^2, y(0) = 0: y = 2 t^2.3 / Gamma(3.3).  f does not depend on y, so the corrector
    # is the product trapezoidal rule and converges with order 2 here, above ABM's nominal
    # min(2, 1 + alpha) = 1.3; the estimate must still use at most the nominal order
    a = 0.3
    t = np.linspace(0, 1, 257)
    exact = lambda tt: 2 * tt ** (2 + a) / gamma(3 + a)  # noqa: E731
    e = _errors(lambda s, y: s * s, a, 0.0, exact, t, "abm")
    assert math.log2(e[1] / e[0]) > 1.8
    res = solve_fode(lambda s, y: s * s, a, 0.0, t, method="abm", tol=1e-2)
    assert 1.0 < res.order <= 1 + a + 1e-12
    assert res.error_estimate[-1] >= e[0]


def test_gl_time_response_as_dict_keys():
    from foanalysis.time.gl import step_response

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = step_response("1", "s + 1", 2.0, 0.01, tol=0.05)
    d = r.as_dict()
    assert {"t", "y", "num", "den", "dt", "method"} <= set(d)
    np.testing.assert_allclose(d["t"], np.linspace(0, 2, 201), atol=1e-12)
    np.testing.assert_allclose(d["y"], 1 - np.exp(-d["t"]), atol=1e-2)  # first-order GL of y' + y = 1


K, L, T = 2.0, 0.255, 3.0  # the delay is 25.5 steps of dt = 0.01


def _reference(t):
    return 1.0 - np.cos(t)  # smooth start: v = K (r - x) is C^1 through t = 0, where it leaves 0


def _method_of_steps(t):
    """x' = -x + v(t - L), v = K (r - x), v = 0 before t = 0 (x = 0 on [0, L]): solve_ivp per interval."""
    segs = []

    def x_at(s):
        for a, b, sol in segs:
            if a <= s <= b + 1e-15:
                return float(sol(s)[0])
        return 0.0

    a = L
    while a < T:
        b = min(a + L, T)

        def rhs(s, x):
            tau = s - L
            v = K * (_reference(tau) - x_at(tau)) if tau >= 0 else 0.0
            return [-x[0] + v]

        segs.append((a, b, solve_ivp(rhs, (a, b), [x_at(a)], rtol=1e-12, atol=1e-14, dense_output=True).sol))
        a = b
    return np.array([x_at(s) for s in t])


@pytest.mark.parametrize("method", ["gl", "lubich2"])
def test_loop_nonlinear_plant_fractional_step_delay_matches_method_of_steps(method):
    t = np.linspace(0, T, 301)
    want = _method_of_steps(t)
    P = fode_plant(lambda s, x, u: -x + u, 1.0, 0.0)  # D^1 x = -x + u, y = x
    res = simulate_loop(K, P, t, reference=_reference, delay=L, method=method, estimate=False)
    np.testing.assert_allclose(res.y, want, atol=3e-5)


def test_mittag_leffler_non_finite_z_message():
    for z in (np.nan, [1.0, np.inf]):
        with pytest.raises(ParameterError, match=r"^z must be finite, got NaN or inf$"):
            mittag_leffler(z, 0.5, 1.0)

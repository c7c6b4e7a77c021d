"""Issue 29: oracle tests for surviving mutants in foanalysis.time (closed forms, documented behaviour)."""
import math
import warnings

import numpy as np
import pytest

import foanalysis as fa
from foanalysis import ParameterError


def _quiet(fn, *a, **k):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fn(*a, **k)


# exact._base_radius: a lone pole at s = 0 has no positive gap (default=math.inf, not None)
@pytest.mark.parametrize("system, closed", [("1/s", lambda t: np.ones_like(t)), ("1/s^2", lambda t: t)])
def test_exact_impulse_of_pole_at_origin_matches_closed_form(system, closed):
    t = np.linspace(0.0, 2.0, 21)
    r = _quiet(fa.fotf(system).impulse_response, t, method="exact")
    assert r.method == "exact"
    np.testing.assert_allclose(r.y[1:], closed(t)[1:], rtol=1e-9, atol=1e-12)


def test_exact_step_of_integrator_is_ramp():
    t = np.linspace(0.0, 2.0, 21)
    r = _quiet(fa.fotf("1/s").step_response, t, method="exact")
    np.testing.assert_allclose(r.y, t, rtol=1e-9, atol=1e-12)


# fode._adapt: a time-dependent Jacobian is called with the time, not None
def test_solve_fode_time_dependent_jacobian_closed_form():
    a = 0.6
    # y = t^2 solves D^a y = 2 t^(2-a)/Gamma(3-a) + t (t^2 - y), y(0) = 0; df/dy = -t
    def f(t, y):
        return 2.0 * t ** (2.0 - a) / math.gamma(3.0 - a) + t * (t * t - y)

    def jac(t, y):
        return -t

    t = np.linspace(0.0, 1.0, 201)
    res = _quiet(fa.solve_fode, f, a, 0.0, t, jac=jac)
    y = np.asarray(res.y).reshape(-1)
    np.testing.assert_allclose(y, t ** 2, atol=2e-4)


# loop._run (gl): e[0] = r(0) - y_m(0) for a reference that moves at t = 0
def test_simulate_loop_gl_error_first_sample_of_ramp():
    t = np.linspace(0.0, 1.0, 101)
    res = _quiet(fa.simulate_loop, "1", "1/(s+1)", t, reference=t.copy(), method="gl")
    # strictly proper plant: y(0) = 0, so e(0) = r(0) = 0 (not r(dt) = 0.01)
    assert res.y_m[0] == pytest.approx(0.0, abs=1e-15)
    assert res.e[0] == pytest.approx(0.0, abs=1e-15)
    np.testing.assert_allclose(np.asarray(res.e), t - np.asarray(res.y_m), atol=1e-12)


# loop.simulate_loop: a bad tracking_gain is named as the parameter users pass
@pytest.mark.parametrize("kb", [0.0, -1.0])
def test_simulate_loop_bad_tracking_gain_names_parameter(kb):
    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ParameterError, match="tracking_gain"):
        fa.simulate_loop("1", "1/(s+1)", t, saturation=(-1.0, 1.0), anti_windup="back-calculation",
                         tracking_gain=kb)


# responses._estimated: a forced response is not refined (only step and impulse are)
def test_forced_response_with_tol_keeps_its_input_and_grid():
    t = np.linspace(0.0, 2.0, 41)
    u = np.sin(3.0 * t)
    res = _quiet(fa.fotf("1/(s^0.5+1)").forced_response, t, u, method="lubich1", tol=1e-14)
    np.testing.assert_array_equal(np.asarray(res.u), u)
    np.testing.assert_array_equal(np.asarray(res.t), t)
    assert res.kind == "forced"
    assert "chosen by tol" not in str(res.scheme)
    assert res.within_tol is False


# SystemTimeResponse.as_dict: the keys dt and method_choice users read
def test_system_time_response_as_dict_keys():
    t = np.linspace(0.0, 1.0, 101)
    r = _quiet(fa.fotf("1/(s^0.5+1)").step_response, t)
    d = r.as_dict()
    assert d["dt"] == pytest.approx(0.01, rel=1e-12)
    assert d["method_choice"].startswith("auto: exact")
    assert d["kind"] == "step"


# mittag_leffler._asymptotic: a log-modulus of exactly 709 is finite (exp overflows only beyond 709.78)
@pytest.mark.parametrize("z, alpha, closed", [(709.0, 1.0, math.exp(709.0)), (709.0 ** 2, 2.0, math.cosh(709.0))])
def test_mittag_leffler_at_log_modulus_709_is_finite(z, alpha, closed):
    # E_1(z) = exp(z), E_2(z) = cosh(sqrt(z)); both are below the float maximum 1.8e308 at 709
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow warning either
        v = complex(np.asarray(fa.mittag_leffler(z, alpha)).reshape(-1)[0])
    assert math.isfinite(v.real)
    assert v.real == pytest.approx(closed, rel=1e-12)
    assert v.imag == pytest.approx(0.0, abs=1e-12 * closed)


# sections.pole_groups: a complex zero left with only real poles goes to the plain complex cascade
def test_cascade_with_a_zero_left_over_equals_expanded_form():
    from foanalysis.time import sections as S

    # lambda = s^0.5: (lambda + 1.2)(lambda^2 + 4 lambda + 4.25) / ((lambda^2 + 2 lambda + 2)(lambda + 3)):
    # the real zero goes to the pair, the complex zero pair finds only the real pole -3 for one of them
    num = fa.parse_fo_poly("s^1.5 + 5.2 s + 9.05 s^0.5 + 5.1")
    den = fa.parse_fo_poly("s^1.5 + 5 s + 8 s^0.5 + 6")
    real = S.realise(num, den)
    assert real.sectioned and len(real.poles) == 3
    groups = S.pole_groups(real.zeros, real.poles)
    assert sum(len(z) for _, z in groups) == 3 and sum(len(p) for p, _ in groups) == 3
    expanded = S.realise(num, den, max_degree=0)
    assert not expanded.sectioned
    dt, f = 0.005, np.ones(401)
    for method in ("fast", "recursive"):
        y = S.solve_realisation(real, f, dt, "gl", method)
        ref = S.solve_realisation(expanded, f, dt, "gl", "recursive")
        np.testing.assert_allclose(y, ref, rtol=0, atol=1e-11)
    # the GL samples approach the exact step response (inverse Laplace) at this step
    t = np.arange(401) * dt
    ex = _quiet(fa.fotf("(s^1.5 + 5.2 s + 9.05 s^0.5 + 5.1)/(s^1.5 + 5 s + 8 s^0.5 + 6)").step_response, t,
                method="exact")
    assert np.max(np.abs(y[40:] - ex.y[40:])) < 0.03

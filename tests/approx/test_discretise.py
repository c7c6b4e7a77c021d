"""Discretisation against oracles: closed forms (binomial weights, Tustin's frequency warping),
sympy series of the generating functions, scipy.signal's bilinear map, the exact response."""
import math
import warnings

import control
import mpmath as mp
import numpy as np
import pytest
import scipy.signal
import sympy as sp

from foanalysis.approx.discretise import (DISCRETE_METHODS, discretisation, discretise, generating_pade,
                                          generating_series)
from foanalysis.approx.oustaloup import oustaloup, oustaloup_zpk
from foanalysis.errors import ParameterError, StabilityWarning
from foanalysis.systems import fotf

FOPID = "1.2 + 0.8s^-0.9 + 0.3s^0.7"
X = sp.symbols("x")
RULES = {"tustin": sp.Integer(1), "al-alaoui": sp.Rational(1, 7), "euler": sp.Integer(0)}


def db(ratio):
    return np.abs(20 * np.log10(np.abs(ratio)))


@pytest.mark.parametrize("alpha", [0.3, 0.5, -0.7, 1.4])
def test_euler_series_are_the_binomial_grunwald_letnikov_weights(alpha):
    got = generating_series(alpha, 12, "euler")
    ref = [float((-1) ** k * mp.binomial(alpha, k)) for k in range(13)]
    assert np.allclose(got, ref, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("rule", ["tustin", "al-alaoui"])
@pytest.mark.parametrize("alpha", [sp.Rational(1, 2), sp.Rational(-3, 10)])
def test_series_and_pade_against_sympy(rule, alpha):
    f = ((1 - X) / (1 + RULES[rule] * X)) ** alpha
    n = 4
    ref = sp.Poly(sp.series(f, X, 0, 2 * n + 1).removeO(), X).all_coeffs()[::-1]
    assert np.allclose(generating_series(float(alpha), 2 * n, rule), [float(c) for c in ref], rtol=1e-12)
    # the [n/n] approximant: P - f Q = O(x^(2n+1)), checked by sympy on the exact function
    p, q = generating_pade(float(alpha), n, rule)
    P = sum(sp.Float(c, 30) * X**k for k, c in enumerate(p))
    Q = sum(sp.Float(c, 30) * X**k for k, c in enumerate(q))
    resid = sp.Poly(sp.series(P - f * Q, X, 0, 2 * n + 1).removeO(), X).all_coeffs()
    assert max(abs(float(c)) for c in resid) < 1e-11
    if rule == "tustin":  # ((1-x)/(1+x))^a = 1/f(-x): Q(x) = P(-x)/P(0)
        assert np.allclose(q, p * (-1.0) ** np.arange(n + 1) / p[0], rtol=1e-12)


@pytest.mark.parametrize("dt, N", [(0.01, 1), (0.001, 2)])
def test_bilinear_matches_scipy_on_low_orders(dt, N):
    band = (0.1, 100.0)
    z, p, k = oustaloup_zpk(0.5, band, N)
    for prewarp in (None, 30.0):
        fs = 1 / dt if prewarp is None else prewarp / math.tan(prewarp * dt / 2) / 2  # scipy's s = 2 fs (z-1)/(z+1)
        zr, pr, kr = scipy.signal.bilinear_zpk(z, p, k, fs)
        d = discretisation("s^0.5", dt, "oustaloup-bilinear", order=N, band=band, prewarp=prewarp)
        assert np.allclose(np.sort(d.zeros.real), np.sort(zr.real), rtol=1e-12)
        assert np.allclose(np.sort(d.poles.real), np.sort(pr.real), rtol=1e-12)
        assert d.gain == pytest.approx(kr, rel=1e-10)


@pytest.mark.parametrize("r", [0.5, -0.5])
def test_indirect_beats_sample_system_on_the_band(r):
    dt, band, N = 1e-3, (0.1, 1000.0), 5
    w = np.logspace(0, 2, 120)  # a decade inside each band edge
    exact = fotf(f"s^{r}").freqresp(w)
    for method in ("oustaloup-bilinear", "oustaloup-matched"):
        d = discretisation(f"s^{r}", dt, method, order=N, band=band)
        assert d.stable and d.sys.dt == dt
        assert np.max(db(d.response(w) / exact)) < 0.05
        assert d.error(w)["max_mag_db"] == pytest.approx(np.max(db(d.response(w) / exact)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        base = control.sample_system(oustaloup(r, band, N), dt, "tustin")
    base_err = np.max(db(base(np.exp(1j * w * dt)) / exact))
    assert base_err > 20.0  # the known-wrong baseline: polynomial coefficients, 20-80 dB off


def test_state_space_sections_and_sosfilt_agree_with_the_zpk_response():
    d = discretisation(FOPID, 1e-3, "oustaloup-bilinear", order=5, band=(0.1, 1000.0), rolloff=1e4)
    w = np.logspace(-1, 3, 25)
    sysd = d.sys
    assert isinstance(sysd, control.StateSpace) and sysd.dt == 1e-3
    h = np.array([complex(sysd(np.exp(1j * x * 1e-3))) for x in w])
    assert np.allclose(h, d.response(w), rtol=1e-7)
    # impulse response: python-control's state space against scipy's sosfilt on the sections
    u = np.zeros(200)
    u[0] = 1.0
    y_sos = scipy.signal.sosfilt(d.sos, u)
    y_ss = control.forced_response(sysd, T=np.arange(200) * 1e-3, U=u).outputs
    assert np.allclose(y_ss, y_sos, rtol=1e-8, atol=1e-8 * np.max(np.abs(y_sos)))
    assert d.error()["max_mag_db"] < 1.5 and d.continuous.rolloff == (1e4, 1)


@pytest.mark.parametrize("method, scale, a", [("tustin-cfe", 2.0, 1.0), ("al-alaoui-cfe", 8 / 7, 1 / 7)])
def test_direct_cfe_converges_to_its_generating_function(method, scale, a):
    dt, alpha = 1e-3, 0.5
    w = np.logspace(2, 3, 30)
    x = np.exp(-1j * w * dt)
    gen = (scale / dt * (1 - x) / (1 + a * x)) ** alpha
    errs = [np.max(db(discretisation("s^0.5", dt, method, order=n, band=(1.0, 1000.0)).response(w) / gen))
            for n in (3, 5, 9)]
    assert errs[0] > errs[1] > errs[2] and errs[2] < 0.05
    if method == "tustin-cfe":
        # against the exact (j w)^alpha what is left is Tustin's warping, in closed form
        d = discretisation("s^0.5", dt, method, order=15, band=(1.0, 1000.0))
        warp = alpha * 20 * np.log10(np.tan(w * dt / 2) / (w * dt / 2))
        assert np.allclose(d.error(w)["mag_db"], warp, atol=2e-3)


def test_direct_methods_on_an_fopid_near_nyquist():
    dt = 1e-3
    w = np.logspace(1.5, 2.5, 30)
    for method in ("tustin-cfe", "al-alaoui-cfe"):
        d = discretisation(FOPID, dt, method, order=7, band=(10.0, 1000.0))
        assert d.stable and d.sys.dt == dt
        assert d.error(w)["max_mag_db"] < 0.5


def test_unstable_realisation_is_reported():
    with pytest.warns(StabilityWarning, match="unstable"):
        d = discretisation("s^-0.5", 1e-3, "tustin-pse", order=5, band=(1.0, 1000.0))
    assert not d.stable


def test_discretise_returns_the_python_control_system():
    sysd = discretise("1/(s^0.5 + 1)", 0.01, order=4, band=(0.01, 100.0))
    assert isinstance(sysd, control.StateSpace) and sysd.dt == 0.01
    assert len(DISCRETE_METHODS) == 9 and {"zoh", "gl-fir", "lubich-fir"} <= set(DISCRETE_METHODS)


@pytest.mark.parametrize("kw, match", [
    ({"dt": 0.1, "band": (0.1, 100.0)}, "too coarse"),
    ({"dt": -1.0}, "dt"),
    ({"method": "foh"}, "method"),
    ({"order": 0}, "order"),
    ({"prewarp": 1e4}, "prewarp"),
    ({"band": (10.0, 1.0)}, "wb < wh"),
])
def test_bad_input(kw, match):
    args = {"system": "s^0.5", "dt": 0.01, **kw}
    with pytest.raises(ParameterError, match=match):
        discretisation(**args)


def test_delays_and_improper_without_rolloff_are_refused():
    with pytest.raises(ParameterError, match="delay"):
        discretisation("exp(-0.1s)/(s^0.5+1)", 0.01)
    with pytest.raises(ParameterError, match="rolloff"):
        discretisation(FOPID, 0.01)


def test_the_system_method_is_the_module_function():
    import numpy as np

    import foanalysis
    from foanalysis.approx.discretise import discretise

    G = foanalysis.fotf("1/(s^0.5 + 1)")
    a = G.discretise(1e-3, band=(0.1, 1e3))
    b = discretise(G, 1e-3, band=(0.1, 1e3))
    w = np.logspace(-1, 2, 7)
    assert a.dt == 1e-3 and np.allclose(a(np.exp(1j * w * 1e-3)), b(np.exp(1j * w * 1e-3)), rtol=1e-14)

"""gl-fir / lubich-fir (short-memory FIR of s^a) and the zoh indirect method, against independent oracles."""
import math

import numpy as np
import pytest
import sympy
from scipy.special import binom

from foanalysis.approx.discretise import discretisation
from foanalysis.approx.fir import fir_weights
from foanalysis.errors import ParameterError


@pytest.mark.parametrize("alpha", [0.5, -0.9, 1.3, 2.0])
def test_gl_weights_are_the_binomial_coefficients(alpha):
    k = np.arange(40)
    assert np.allclose(fir_weights(alpha, 40, "gl"), (-1.0) ** k * binom(alpha, k), rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("alpha", [0.5, -0.7])
def test_lubich_weights_are_the_bdf2_series(alpha):
    x = sympy.symbols("x")
    a = sympy.Rational(str(alpha))
    ser = sympy.series(((1 - x) + (1 - x) ** 2 / 2) ** a, x, 0, 8).removeO()
    want = [float(ser.coeff(x, j)) for j in range(8)]
    assert np.allclose(fir_weights(alpha, 8, "lubich2"), want, rtol=1e-12)


def _truncated(alpha, memory, dt, w):
    # the GL series of s^alpha at z = exp(j w dt), summed here from scipy's binomials
    k = np.arange(memory)
    c = (-1.0) ** k * binom(alpha, k) / dt**alpha
    return np.exp(-1j * np.outer(w * dt, k)) @ c


def test_gl_fir_of_an_fopid_is_its_truncated_series_and_python_control_agrees():
    dt, m = 0.01, 60
    d = discretisation("1.2 + 0.8s^-0.9 + 0.3s^0.7", dt, "gl-fir", band=(1, 100), memory=m)
    w = np.logspace(0, math.log10(0.99 * math.pi / dt), 8)
    series = 1.2 + 0.8 * _truncated(-0.9, m, dt, w) + 0.3 * _truncated(0.7, m, dt, w)
    assert np.allclose(d.response(w), series, rtol=1e-12)
    sys = d.sys
    assert sys.dt == dt and sys.nstates == m - 1  # one FIR of m taps
    h = np.array([complex(sys(np.exp(1j * x * dt))) for x in w])
    assert np.allclose(h, series, rtol=1e-10)
    # the roots (for the sections) reproduce the same response in product form
    z = np.exp(1j * w * dt)
    prod = d.gain * np.prod(z[:, None] - d.zeros, axis=1) / np.prod(z[:, None] - d.poles, axis=1)
    assert np.allclose(prod, series, rtol=1e-8)
    assert d.stable and d.memory == m


def test_fir_follows_the_exact_operator_better_with_more_memory():
    # short-memory principle: the truncated tail carries the low frequencies
    errs = [discretisation("s^0.5", 0.01, "gl-fir", band=(0.5, 50), memory=m).error()["max_mag_db"] for m in (25, 100)]
    assert errs[1] < 0.5 * errs[0]


def test_lubich_fir_is_second_order_accurate_at_low_frequency():
    # BDF2 symbol: ((3/2)(1 - x)(1 - x/3))^a = (j w dt)^a (1 + O((w dt)^2)); GL is O(w dt)
    # (the weights alone: a long memory keeps the truncation out of the comparison)
    w, m = 50.0, 4000
    rel = {}
    for dt in (0.004, 0.002):
        x = np.exp(-1j * w * dt * np.arange(m))
        for rule in ("gl", "lubich2"):
            rel[rule, dt] = abs(x @ fir_weights(0.5, m, rule) / dt**0.5 / np.sqrt(1j * w) - 1)
    assert 1.6 < rel["gl", 0.004] / rel["gl", 0.002] < 2.4
    assert 3.2 < rel["lubich2", 0.004] / rel["lubich2", 0.002] < 4.8


def test_gl_fir_of_a_rational_system_is_the_ratio_of_series():
    dt, m = 0.01, 60
    d = discretisation("1/(s^0.5 + 1)", dt, "gl-fir", band=(1, 100), memory=m)
    w = np.logspace(0, 2, 10)
    assert np.allclose(d.response(w), 1.0 / (_truncated(0.5, m, dt, w) + 1.0), rtol=1e-12)
    assert d.stable


def test_zoh_is_the_step_invariant_sampling_of_the_continuous_sections():
    import control

    dt = 0.01
    d = discretisation("1/(s^0.5 + 1)", dt, "zoh", band=(0.1, 100), order=4)
    ap = d.continuous
    # poles: exp(p dt) of the continuous realisation
    assert np.allclose(np.sort_complex(d.poles), np.sort_complex(np.exp(ap.poles * dt)), rtol=1e-12)
    # step invariance: the discrete step response at the samples is the continuous one at t = k dt
    t = np.arange(300) * dt
    _, yc = control.step_response(ap.ss, t)
    _, yd = control.step_response(d.sys, t)
    assert np.max(np.abs(np.ravel(yd) - np.ravel(yc))) < 1e-8
    # its zpk form against python-control's own sampled system on the unit circle
    sampled = control.sample_system(ap.ss, dt, "zoh")
    w = np.logspace(-1, 2, 12)
    h = np.array([complex(sampled(np.exp(1j * x * dt))) for x in w])
    assert np.allclose(d.response(w), h, rtol=1e-6)


def test_memory_belongs_to_the_fir_methods_and_is_checked():
    with pytest.raises(ParameterError, match="memory is the FIR length"):
        discretisation("s^0.5", 0.01, "tustin-cfe", band=(1, 100), memory=50)
    with pytest.raises(ParameterError, match="memory must be"):
        discretisation("s^0.5", 0.01, "gl-fir", band=(1, 100), memory=0)
    with pytest.raises(ParameterError, match="rule must be"):
        fir_weights(0.5, 10, "bdf9")


def test_the_docstring_lists_every_method():
    import foanalysis.approx.discretise as mod

    for name in mod.DISCRETE_METHODS:
        assert f'"{name}"' in mod.__doc__, name


def test_error_up_to_nyquist_is_the_error_on_that_grid():
    d = discretisation("s^0.5", 0.01, "gl-fir", band=(1, 100), memory=40)
    e = d.error_to_nyquist(points=50)
    w = np.logspace(0, math.log10(0.99 * math.pi / 0.01), 50)
    exact = np.sqrt(1j * w)
    mag = 20 * np.log10(np.abs(_truncated(0.5, 40, 0.01, w) / exact))
    assert np.allclose(e["omega"], w) and e["max_mag_db"] == pytest.approx(np.max(np.abs(mag)), rel=1e-9)
    with pytest.raises(ParameterError, match="points"):
        d.error_to_nyquist(points=1)

"""fractional.py against independent oracles: mpmath, closed forms, limits."""
import math

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from foanalysis.errors import ParameterError
from foanalysis.systems.frequency import fractional_power
from foanalysis.time.gl import gl_derivative
from foanalysis.time.weights import gl_weights
from foanalysis.approx.oustaloup import (
    oustaloup,
    oustaloup_zpk,
    refined_oustaloup,
    refined_oustaloup_zpk,
    split_order,
    zpk_response,
)

mp.mp.dps = 40


@pytest.mark.parametrize("alpha", [0.3, 1.0, 1.3, 1.999, 2.0, -0.5])
@pytest.mark.parametrize("w", [1e-3, 0.7, 55.0, 1e4, -3.0])
def test_fractional_power_principal_branch(alpha, w):
    expected = complex(mp.power(mp.mpc(0, w), alpha))  # mpmath's principal branch
    got = fractional_power([w], alpha)[0]
    assert got == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize("alpha", [0.5, 1.3, -0.7, 2.0])
def test_gl_weights_are_signed_binomials(alpha):
    w = gl_weights(alpha, 30)
    for i in range(30):
        assert w[i] == pytest.approx(float((-1) ** i * mp.binomial(alpha, i)), rel=1e-12, abs=1e-300)


def test_gl_weights_integer_order_is_finite_difference():
    assert gl_weights(1, 4).tolist() == [1.0, -1.0, 0.0, 0.0]
    assert gl_weights(2, 4).tolist() == [1.0, -2.0, 1.0, 0.0]


@pytest.mark.parametrize("alpha,k", [(0.5, 1), (1.3, 2), (0.7, 3), (1.5, 2)])
def test_gl_derivative_of_power_first_order_convergence(alpha, k):
    # D^alpha t^k = Gamma(k+1)/Gamma(k+1-alpha) t^(k-alpha) (Riemann-Liouville = GL for t^k, t0 = 0).
    exact = math.gamma(k + 1) / math.gamma(k + 1 - alpha)  # at t = 1
    errors = []
    for n in (200, 400, 800, 1600):
        t = np.linspace(0.0, 1.0, n + 1)
        errors.append(abs(gl_derivative(t**k, alpha, t[1])[-1] - exact))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders - 1.0) < 0.1), orders  # GL is first-order accurate
    assert errors[-1] < 5e-3 * max(1.0, exact)


def test_gl_derivative_fft_path_equals_direct_sum():
    rng = np.random.default_rng(0)
    y = rng.standard_normal(3000)
    h = 1e-3
    d = gl_derivative(y, 0.6, h)
    w = gl_weights(0.6, y.size)
    for n in (0, 1, 17, 2999):
        assert d[n] == pytest.approx(np.dot(w[: n + 1], y[n::-1]) / h**0.6, rel=1e-9, abs=1e-9)


def test_gl_derivative_no_wraparound_of_late_samples():
    # Circular convolution would leak the late impulse into early samples.
    y = np.zeros(5000)
    y[-1] = 1.0
    d = gl_derivative(y, 0.5, 0.01)
    assert np.max(np.abs(d[:-1])) < 1e-9 and d[-1] == pytest.approx(0.01**-0.5)


def test_gl_short_memory_window():
    y = np.ones(100)
    full = gl_derivative(y, 0.5, 1.0)
    short = gl_derivative(y, 0.5, 1.0, memory=10)
    assert short[9] == pytest.approx(full[9])
    assert short[50] == pytest.approx(np.sum(gl_weights(0.5, 10)))


@pytest.mark.parametrize("bad,match", [(dict(dt=0), r"dt must be in \(0, inf\), got 0"),
                                       (dict(dt=-1), r"dt must be in \(0, inf\), got -1"),
                                       (dict(y=[1.0, np.nan]), "y must be finite"), (dict(y=[]), "y must be")])
def test_gl_derivative_bad_input(bad, match):
    kw = dict(y=[1.0, 2.0], alpha=0.5, dt=0.1)
    kw.update(bad)
    with pytest.raises(ParameterError, match=match):
        gl_derivative(**kw)


def test_gl_derivative_old_keyword_h_warns_and_agrees():
    y = np.linspace(0.0, 1.0, 11)
    with pytest.warns(DeprecationWarning, match="'h' is deprecated, use 'dt'"):
        old = gl_derivative(y, 0.5, h=0.1)
    np.testing.assert_array_equal(old, gl_derivative(y, 0.5, dt=0.1))
    with pytest.raises(TypeError, match="both 'h'"):
        gl_derivative(y, 0.5, h=0.1, dt=0.1)


def _oustaloup_mp(r, wb, wh, N, s):
    """Oustaloup's defining product, written from the published formula in mpmath."""
    r, wb, wh, s = mp.mpf(r), mp.mpf(wb), mp.mpf(wh), mp.mpc(s)
    g = wh**r
    for k in range(-N, N + 1):
        wz = wb * (wh / wb) ** ((k + N + (1 - r) / 2) / (2 * N + 1))
        wp = wb * (wh / wb) ** ((k + N + (1 + r) / 2) / (2 * N + 1))
        g *= (s + wz) / (s + wp)
    return g


@pytest.mark.parametrize("r,N", [(0.3, 3), (0.5, 5), (0.9, 8), (0.3, 20)])
def test_oustaloup_matches_mpmath_product(r, N):
    z, p, k = oustaloup_zpk(r, (1e-2, 1e3), N)
    assert len(z) == len(p) == 2 * N + 1
    w = np.logspace(-4, 5, 37)
    got = zpk_response(z, p, k, w)
    for wi, gi in zip(w, got):
        assert gi == pytest.approx(complex(_oustaloup_mp(r, 1e-2, 1e3, N, 1j * wi)), rel=1e-12)


@pytest.mark.parametrize("r", [1.3, 2.5, -0.3, -1.6])
def test_integer_part_split_exactly(r):
    n, f = split_order(r)
    z, p, k = oustaloup_zpk(r, (1e-2, 1e3), 4)
    zf, pf, kf = oustaloup_zpk(f, (1e-2, 1e3), 4)
    w = np.logspace(-1, 2, 7)
    np.testing.assert_allclose(zpk_response(z, p, k, w), (1j * w) ** n * zpk_response(zf, pf, kf, w), rtol=1e-12)


def test_integer_order_is_exact():
    z, p, k = oustaloup_zpk(2.0, (1e-2, 1e3), 4)
    assert z.tolist() == [0.0, 0.0] and p.size == 0 and k == 1.0


@pytest.mark.parametrize("builder", [oustaloup_zpk, refined_oustaloup_zpk])
@pytest.mark.parametrize("N", [1, 5, 12, 20])
def test_zpk_against_polynomial_form(builder, N):
    import control

    z, p, k = builder(0.3, (1e-3, 1e3), N)
    w = np.logspace(-4, 4, 41)
    tf = control.tf(np.real(k * np.poly(z)), np.real(np.poly(p)))
    np.testing.assert_allclose(tf(1j * w), zpk_response(z, p, k, w), rtol=1e-8)
    G = (oustaloup if builder is oustaloup_zpk else refined_oustaloup)(0.3, (1e-3, 1e3), N)
    assert isinstance(G, control.TransferFunction)
    np.testing.assert_allclose(G(1j * w), zpk_response(z, p, k, w), rtol=1e-8)


@settings(max_examples=60, deadline=None)
@given(r=st.floats(0.05, 0.95), N=st.integers(4, 10), lo=st.floats(-3, 0), decades=st.floats(3, 6))
def test_oustaloup_error_bounded_inside_band(r, N, lo, decades):
    # Property: inside the band, a decade in from each edge, the filter tracks s^r closely.
    wb, wh = 10.0**lo, 10.0 ** (lo + decades)
    z, p, k = oustaloup_zpk(r, (wb, wh), N)
    w = np.logspace(lo + 1, lo + decades - 1, 60)
    ratio = zpk_response(z, p, k, w) / fractional_power(w, r)
    assert np.max(np.abs(20 * np.log10(np.abs(ratio)))) < 0.5
    assert np.max(np.abs(np.degrees(np.angle(ratio)))) < 6.0
    # At the geometric centre the magnitude is exact and the phase error is an edge effect that
    # decays like sqrt(wb/wh).
    wc = [math.sqrt(wb * wh)]
    rc = zpk_response(z, p, k, wc)[0] / fractional_power(wc, r)[0]
    assert abs(20 * np.log10(abs(rc))) < 0.1 and abs(np.degrees(np.angle(rc))) < 150 * math.sqrt(wb / wh)


def test_refined_oustaloup_published_form_and_mid_band_bias():
    r, wb, wh, N, b, d = 0.3, 1e-2, 1e2, 5, 10.0, 9.0
    z, p, k = refined_oustaloup_zpk(r, (wb, wh), N, b=b, d=d)
    s = 1j * np.logspace(-1, 1, 5)
    zo, po, _ = oustaloup_zpk(r, (wb, wh), N)
    published = (d * wh / b) ** r * (d * s**2 + b * wh * s) / (d * (1 - r) * s**2 + b * wh * s + d * r) \
        * zpk_response(zo, po, 1.0, s.imag)
    np.testing.assert_allclose(zpk_response(z, p, k, s.imag), published, rtol=1e-12)
    # Mid-band gain bias 20 r log10(d/b) dB of the published gain; normalise=True removes it.
    bias = 20 * np.log10(abs(zpk_response(z, p, k, [1.0])[0]))
    assert bias == pytest.approx(20 * r * np.log10(d / b), abs=0.02)
    zn, pn, kn = refined_oustaloup_zpk(r, (wb, wh), N, b=b, d=d, normalise=True)
    assert abs(20 * np.log10(abs(zpk_response(zn, pn, kn, [1.0])[0]))) < 0.02


@pytest.mark.parametrize("kw,match", [
    (dict(band=(10, 1)), "wb < wh"),
    (dict(order=0), r"order must be an integer in \[1"),
    (dict(band=(-1, 1e2)), r"wb must be in \(0, inf\)"),
    (dict(band=5.0 + 0j), r"band must be a pair"),
    (dict(r=math.nan), "r must be finite"),
])
def test_oustaloup_bad_input(kw, match):
    args = dict(r=0.5, band=(1e-2, 1e2), order=3)
    args.update(kw)
    with pytest.raises(ParameterError, match=match):
        oustaloup_zpk(**args)


@pytest.mark.parametrize("func", ["oustaloup_zpk", "refined_oustaloup_zpk", "oustaloup", "refined_oustaloup"])
def test_oustaloup_old_spellings_warn_and_give_the_same_filter(func):
    import foanalysis.approx.oustaloup as F

    f = getattr(F, func)
    new = f(0.4, band=(1e-2, 1e2), order=3)
    for call in (lambda: f(0.4, 1e-2, 1e2, 3),                      # the old positional form
                 lambda: f(0.4, wb=1e-2, wh=1e2, N=3),               # the old keywords
                 lambda: f(0.4, (1e-2, 1e2), N=3)):
        with pytest.warns(DeprecationWarning, match="deprecated"):
            old = call()
        if isinstance(new, tuple):
            for a, b in zip(old, new):
                np.testing.assert_array_equal(a, b)
        else:
            assert old(2j) == new(2j)

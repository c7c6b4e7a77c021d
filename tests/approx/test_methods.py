"""CFE, Matsuda and Carlson approximations against closed forms, mpmath's Pade and the exact response."""
import mpmath as mp
import numpy as np
import pytest

from foanalysis.approx.methods import carlson_zpk, cfe_zpk, matsuda_zpk
from foanalysis.approx.oustaloup import zpk_response
from foanalysis.errors import ParameterError
from foanalysis.systems import fotf

mp.mp.dps = 30


def poly_of(zeros, gain=1.0):
    return gain * np.real(np.poly(zeros))


def test_carlson_two_iterations_give_the_published_half_integrator():
    # Carlson & Halijak: s^-0.5 ~ (s^4 + 36 s^3 + 126 s^2 + 84 s + 9) / (9 s^4 + 84 s^3 + 126 s^2 + 36 s + 1)
    z, p, k = carlson_zpk(-0.5, band=(0.1, 10.0), order=2)
    num, den = poly_of(z, k), poly_of(p)
    assert np.allclose(num / den[0] * 9, [1, 36, 126, 84, 9], rtol=1e-12)
    assert np.allclose(den / den[0] * 9, [9, 84, 126, 36, 1], rtol=1e-12)
    # s^0.5 is its reciprocal
    z2, p2, k2 = carlson_zpk(0.5, band=(0.1, 10.0), order=2)
    assert np.allclose(np.sort(z2), np.sort(p), rtol=1e-10) and np.allclose(np.sort(p2), np.sort(z), rtol=1e-10)


@pytest.mark.parametrize("m", [2, 3, 4])
def test_carlson_is_exact_at_the_centre(m):
    band = (0.5, 50.0)
    w0 = np.sqrt(band[0] * band[1])
    z, p, k = carlson_zpk(1.0 / m, band, order=2)
    # real s = w0: the Newton fixed point x = 1 is exact in every iteration
    assert np.prod(w0 - z) / np.prod(w0 - p) * k == pytest.approx(w0 ** (1.0 / m), rel=1e-12)


@pytest.mark.parametrize("f", [0.3, 0.7])
@pytest.mark.parametrize("N", [2, 4])
def test_matsuda_interpolates_the_gain_at_its_nodes(f, N):
    band = (1e-2, 1e2)
    z, p, k = matsuda_zpk(f, band, N)
    nodes = np.logspace(-2, 2, 2 * N + 1)
    h = k * np.prod(nodes[:, None] - z[None, :], axis=1) / np.prod(nodes[:, None] - p[None, :], axis=1)
    assert np.allclose(h.real, nodes**f, rtol=1e-9)


@pytest.mark.parametrize("f, N", [(0.5, 3), (0.3, 4)])
def test_cfe_is_the_pade_approximant_of_mpmath(f, N):
    band = (0.1, 10.0)  # centre w0 = 1: s = 1 + y
    z, p, k = cfe_zpk(f, band, N)
    a = mp.taylor(lambda y: (1 + y) ** mp.mpf(f), 0, 2 * N)
    pn, qn = mp.pade(a, N, N)
    # zeros and poles in s are 1 + the roots in y
    assert np.allclose(np.sort(z.real), np.sort([float(mp.re(r)) + 1 for r in mp.polyroots(pn[::-1])]), rtol=1e-9)
    assert np.allclose(np.sort(p.real), np.sort([float(mp.re(r)) + 1 for r in mp.polyroots(qn[::-1])]), rtol=1e-9)


@pytest.mark.parametrize("method, order, bound", [("cfe", 5, 0.1), ("matsuda", 5, 0.2), ("carlson", 2, 0.2),
                                                  ("oustaloup", 5, 0.15)])
def test_whole_system_error_in_the_band(method, order, bound):
    g = fotf("1/(s^1.5 + 1)")
    ap = g.approximation(method=method, band=(1e-2, 1e2), order=order)
    w = np.logspace(-1, 1, 40)
    exact = np.array([complex(1 / (mp.power(mp.mpc(0, x), 1.5) + 1)) for x in w])
    assert np.max(np.abs(20 * np.log10(np.abs(ap.response(w) / exact)))) < bound
    assert np.all(ap.poles.real < 0) and ap.ss.nstates == ap.poles.size


@pytest.mark.parametrize("fn, order", [(cfe_zpk, 5), (matsuda_zpk, 5), (carlson_zpk, 2)])
def test_filters_are_stable_minimum_phase_and_biproper(fn, order):
    z, p, k = fn(0.5, (1e-2, 1e2), order)
    assert z.size == p.size and np.all(z.real < 0) and np.all(p.real < 0) and k > 0
    w = np.logspace(-1, 1, 20)
    assert np.max(np.abs(np.degrees(np.angle(zpk_response(z, p, k, w))) - 45.0)) < 3.0


def test_fopid_by_matsuda_with_rolloff():
    ap = fotf("1.2 + 0.8s^-0.9 + 0.3s^0.7").approximation(method="matsuda", band=(1e-3, 1e3), order=8, rolloff=1e5)
    w = np.logspace(-1, 1, 15)
    exact = 1.2 + 0.8 * (1j * w) ** -0.9 + 0.3 * (1j * w) ** 0.7
    assert np.max(np.abs(20 * np.log10(np.abs(ap.response(w) / exact)))) < 0.2


@pytest.mark.parametrize("call, match", [
    (lambda: carlson_zpk(0.3), "1/m"),
    (lambda: carlson_zpk(0.5, order=4), "order"),
    (lambda: matsuda_zpk(0.5, order=13), "order"),
    (lambda: cfe_zpk(0.5, band=(1.0, 0.1)), "wb < wh"),
    (lambda: fotf("1/(s^0.5+1)").approximate(method="charef2"), "method must be one of .*charef"),
])
def test_bad_input(call, match):
    with pytest.raises(ParameterError, match=match):
        call()


@pytest.mark.parametrize("alpha, y", [(0.5, 1.0), (0.3, 0.5), (0.8, 2.0), (0.5, 0.2)])
def test_charef_fractional_pole_within_its_ripple(alpha, y):
    from foanalysis.approx.methods import charef_zpk

    pT, wh = 0.1, 1e3
    z, p, k = charef_zpk(alpha, pT, (1e-2, wh), y)
    a, b = 10 ** (y / (10 * (1 - alpha))), 10 ** (y / (10 * alpha))
    # Charef's geometric sequences, by hand
    assert p[0] == pytest.approx(-pT * np.sqrt(b)) and np.allclose(z, a * p[:-1])
    assert np.allclose(p[1:] / p[:-1], a * b) and p[-2] > -wh >= p[-1]
    w = np.logspace(-3, np.log10(wh / 10), 300)
    exact = (1 + 1j * w / pT) ** -alpha
    assert np.max(np.abs(20 * np.log10(np.abs(zpk_response(z, p, k, w) / exact)))) < y
    assert zpk_response(z, p, k, [1e-9])[0] == pytest.approx(1.0, rel=1e-6)


@pytest.mark.parametrize("f", [0.3, 0.5, 0.8])
def test_charef_filter_of_s_f_is_the_fractional_zero_within_its_ripple(f):
    # approximate(method="charef"): pT^f (1 + s/pT)^f, pT = wb/100, by Charef's poles with 2N+1 of them
    from foanalysis.approx.realise import approximate

    wb, wh, N = 0.01, 100.0, 5
    ap = approximate(f"s^{f}", method="charef", band=(wb, wh), order=N)
    assert abs(ap.poles.size - (2 * N + 1)) <= 1 and ap.zeros.size == ap.poles.size
    pt = wb / 100
    w = np.logspace(-2, 1, 60)  # up to wh/10, where Charef's ripple holds
    zero = pt**f * (1 + 1j * w / pt) ** f
    ripple = 10 * (1 - f) * f * np.log10(10 * wh / pt) / (2 * N)
    assert np.max(np.abs(20 * np.log10(np.abs(ap.response(w) / zero)))) <= ripple + 1e-9
    # and the exact s^f, a decade above pT's two decades: the fractional zero's own offset only
    exact = (1j * w) ** f
    assert np.max(np.abs(20 * np.log10(np.abs(ap.response(w) / exact)))) <= ripple + 0.01

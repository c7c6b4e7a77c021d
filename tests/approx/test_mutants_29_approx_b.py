"""Issue 29: Matsuda's integer orders, the balanced cascade of zpk_to_ss, discretisation's prewarp message.

Oracles: s^n exactly (its integer part is exact: n zeros or poles at the origin, gain 1, the
response (j w)^n); a balanced realisation is a fixed point of balancing (LAPACK gebal, as
scipy.linalg.matrix_balance without permutation) and its norm is of the order of its spectral radius.
"""
import numpy as np
import pytest
from scipy.linalg import matrix_balance

from foanalysis.approx.discretise import discretisation
from foanalysis.approx.methods import matsuda_zpk
from foanalysis.approx.oustaloup import oustaloup_zpk
from foanalysis.approx.realise import zpk_to_ss
from foanalysis.errors import ParameterError


@pytest.mark.parametrize("r", [0.0, 1.0, 2.0, 3.0, -1.0, -2.0])
@pytest.mark.parametrize("order", [1, 4])
def test_matsuda_of_an_integer_order_is_exact(r, order):
    z, p, k = matsuda_zpk(r, band=(1e-2, 1e2), order=order)
    n = int(r)
    assert k == 1.0
    np.testing.assert_array_equal(z, np.zeros(max(n, 0)))
    np.testing.assert_array_equal(p, np.zeros(max(-n, 0)))
    w = np.array([0.01, 1.0, 30.0])
    s = 1j * w
    resp = k * np.prod(s[:, None] - z, axis=1) / np.prod(s[:, None] - p, axis=1)
    np.testing.assert_allclose(resp, s**n, rtol=1e-14)


# the realisation's response, C (sI - A)^-1 B + D, loses accuracy at the bottom of a wide band (a biproper
# cascade: D - C A^-1 B cancels to |s|^0.5): 1e-2 relative at 1e-4 rad/s for N = 10 over 8 decades
@pytest.mark.parametrize("band, order, rtol", [((1e-3, 1e3), 5, 1e-6), ((1e-4, 1e4), 10, 2e-2), ((1e-2, 1e2), 3, 1e-9)])
def test_zpk_to_ss_is_balanced(band, order, rtol):
    z, p, k = oustaloup_zpk(0.5, band, order)
    sys = zpk_to_ss(z, p, k)
    A = np.asarray(sys.A)
    # balancing again leaves it as it is (scales are powers of 2: exactly 1)
    _, (scale, _) = matrix_balance(A, separate=True, permute=False)
    np.testing.assert_array_equal(scale, np.ones(A.shape[0]))
    # and the entries are of the size of the poles (a badly scaled cascade reaches 1e8 x this)
    rho = np.max(np.abs(p))
    assert np.linalg.norm(A, 1) <= 10 * rho
    # the same system: poles and the response
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(A).real), np.sort(p.real), rtol=1e-9)
    w = np.logspace(np.log10(band[0]), np.log10(band[1]), 7)
    s = 1j * w
    ref = k * np.prod(s[:, None] - z, axis=1) / np.prod(s[:, None] - p, axis=1)
    np.testing.assert_allclose(np.asarray(sys(s)).ravel(), ref, rtol=rtol)


@pytest.mark.parametrize("prewarp, msg", [(-1.0, r"prewarp must be in \(0, inf\), got -1"),
                                          (0.0, r"prewarp must be in \(0, inf\), got 0"),
                                          ("x", "prewarp must be a real number"),
                                          (1e9, "prewarp must lie below Nyquist pi/dt = 314.159 rad/s")])
def test_discretisation_names_a_bad_prewarp(prewarp, msg):
    with pytest.raises(ParameterError, match=msg):
        discretisation("1/(s^0.5+1)", 0.01, method="oustaloup-bilinear", prewarp=prewarp)


def test_discretisation_prewarp_at_nyquist_is_refused():
    dt = 0.01
    with pytest.raises(ParameterError, match="prewarp must lie below Nyquist"):
        discretisation("1/(s^0.5+1)", dt, method="oustaloup-bilinear", prewarp=np.pi / dt)


@pytest.mark.parametrize("wp", [5.0, 50.0, 150.0])
def test_prewarped_tustin_matches_the_continuous_approximation_at_the_prewarp_frequency(wp):
    # s = (wp / tan(wp dt / 2)) (z - 1)/(z + 1) maps z = exp(j wp dt) onto s = j wp exactly
    d = discretisation("1/(s^0.5+1)", 0.01, method="oustaloup-bilinear", prewarp=wp, order=5, band=(0.1, 100))
    assert d.prewarp == wp
    w = np.array([wp])
    np.testing.assert_allclose(d.response(w), d.continuous.response(w), rtol=1e-9)
    # plain Tustin (no prewarp) warps the frequency axis: it does not match there
    plain = discretisation("1/(s^0.5+1)", 0.01, method="oustaloup-bilinear", order=5, band=(0.1, 100))
    assert abs(plain.response(w)[0] - d.continuous.response(w)[0]) > 1e-6 * abs(d.continuous.response(w)[0])

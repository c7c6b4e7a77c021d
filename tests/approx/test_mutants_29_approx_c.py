"""Issue 29: oracle tests for surviving mutants in foanalysis.approx."""
from fractions import Fraction

import numpy as np
import pytest
from scipy.interpolate import pade

import foanalysis as fa
from foanalysis.approx.realise import pseudo_rational_roots
from foanalysis.approx.zmaps import generating_pade, generating_series


@pytest.mark.parametrize("terms", [
    ((Fraction(0), Fraction(0), 0.0),),                                    # no filter poles
    ((Fraction(1, 2), Fraction(0), 0.0),),                                 # filter poles, zero weight
    ((Fraction(1, 2), Fraction(0), 0.0), (Fraction(0), Fraction(0), 0.0)),
])
def test_zero_pseudo_polynomial_has_no_roots_as_complex_array(terms):
    # the zero pseudo-polynomial has no roots; roots are complex numbers, so the empty array is complex
    # like every other result (concatenating it with complex roots must not depend on a float64 empty)
    g = fa.fotf("1/(s^0.5+1)")
    ap = fa.approximate(g)
    q = type(g.den)(terms)
    r = pseudo_rational_roots(q, ap.filters)
    assert r.size == 0
    assert r.dtype == np.complex128
    nonempty = pseudo_rational_roots(g.den, ap.filters)
    assert np.concatenate((r, nonempty)).dtype == np.complex128


@pytest.mark.parametrize("alpha", [0.3, 0.7, -0.5, 1.4])
@pytest.mark.parametrize("n", [1, 3, 5])
@pytest.mark.parametrize("rule", ["tustin", "al-alaoui"])
def test_generating_pade_matches_scipy_pade(alpha, n, rule):
    p, q = generating_pade(alpha, n, rule)
    c = generating_series(alpha, 2 * n, rule)
    sp_p, sp_q = pade(list(c), n, n)       # poly1d, descending, normalised q(0) = 1
    np.testing.assert_allclose(p / q[0], sp_p.coeffs[::-1] / sp_q.coeffs[-1], rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(q / q[0], sp_q.coeffs[::-1] / sp_q.coeffs[-1], rtol=1e-8, atol=1e-12)
    # P - Q c = O(x^(2n+1)): the Taylor coefficients agree up to order 2n
    resid = np.convolve(q, c)[: 2 * n + 1] - np.concatenate((p, np.zeros(n)))
    assert np.max(np.abs(resid)) < 1e-10 * max(1.0, np.max(np.abs(p)))

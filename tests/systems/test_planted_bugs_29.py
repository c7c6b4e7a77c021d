"""Oracles for bugs an audit planted and the suite missed (issue 29, item 3): the system object.

Each test states the oracle it uses; none restates the implementation.
"""
import math

import numpy as np
import pytest

import foanalysis

# (s - 4 s^0.5 + 3) / (s - s^0.5 + 1) in w = s^0.5: (w - 1)(w - 3) / (w^2 - w + 1).
# Zeros w = 1, 3 -> s = 1, 9; poles w = exp(+-j pi/3) (|arg w| = pi/3 < pi/2: on the principal
# sheet) -> s = exp(+-2j pi/3) = -1/2 +- j sqrt(3)/2.  Factored by hand: the oracle.
SYSTEM = "(s - 4*s^0.5 + 3)/(s - s^0.5 + 1)"
ZEROS = np.array([1.0, 9.0])
POLES = np.array([complex(-0.5, math.sqrt(3) / 2), complex(-0.5, -math.sqrt(3) / 2)])


def _same(got, want):
    got = np.sort_complex(np.asarray(got, complex))
    np.testing.assert_allclose(got, np.sort_complex(want), atol=1e-12)


@pytest.mark.parametrize("first", ["zeros", "poles"])
def test_poles_and_zeros_agree_with_the_factored_form_in_either_call_order(first):
    # a planted bug gave poles() and zeros() one cache key: the second call returned the first's answer
    g = foanalysis.fotf(SYSTEM)
    if first == "zeros":
        _same(g.zeros(), ZEROS)
        _same(g.poles(), POLES)
    else:
        _same(g.poles(), POLES)
        _same(g.zeros(), ZEROS)
    # and again, from the caches
    _same(g.zeros(), ZEROS)
    _same(g.poles(), POLES)


@pytest.mark.parametrize("delta", [1e-5, -1e-5])
def test_lightly_damped_roots_near_matignons_boundary_are_not_marginal(delta):
    # s - 2 cos(th) s^0.5 + 1 = (w - e^{j th})(w - e^{-j th}), w = s^0.5: Matignon's boundary is
    # |arg w| = q pi / 2 = pi / 4, so th = pi/4 + delta is stable for delta > 0, unstable for delta < 0.
    # A root 1e-5 rad from the boundary is decided, not "marginal" (a tolerance loosened a million
    # times, 1e-3, would call it marginal and unstable).
    th = math.pi / 4 + delta
    g = foanalysis.fotf(f"1/(s - {2 * math.cos(th)!r}*s^0.5 + 1)")
    st = g.stability()
    m = st.details["matignon"]
    assert st.stable == (delta > 0) and g.is_stable() == (delta > 0)
    assert m["marginal"] is False
    assert m["min_margin_rad"] == pytest.approx(delta, rel=1e-6)
    # the poles in s: w^2 with w = e^{+-j th}, real part cos(2 th) = -sin(2 delta)
    np.testing.assert_allclose(sorted(p.real for p in g.poles()), [-math.sin(2 * delta)] * 2, rtol=1e-6)


def test_a_root_on_the_boundary_is_marginal_and_not_stable():
    # th = pi/4 exactly: w^2 - sqrt(2) w + 1 has roots on |arg w| = pi/4 (poles on the imaginary axis)
    g = foanalysis.fotf(f"1/(s - {math.sqrt(2)!r}*s^0.5 + 1)")
    m = g.stability().details["matignon"]
    assert m["marginal"] is True and m["stable"] is False

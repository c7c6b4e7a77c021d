"""Issue 29: oracle tests for mutants of the system object that the suite let through.

bandwidth's bracket on the sweep's later windows, FOTF.margins' omega_range, check_omega's closed
upper end, and the parser's message on an empty polynomial.
"""
import numpy as np
import pytest
from scipy.optimize import brentq

from foanalysis.errors import ParameterError
from foanalysis.systems.frequency import default_range
from foanalysis.systems.parse import ParseError, parse_monomials, parse_system

GAMMA = 0.551078  # relative degree 0.051078: the -3 dB point lies just past the first sweep window


def _mag(w):
    """|G(jw)| of (s^0.5 + 1)/(s^GAMMA + 1), principal branch, by numpy directly."""
    s = 1j * w
    return abs((s**0.5 + 1) / (s**GAMMA + 1))


def test_bandwidth_crossing_just_after_a_sweep_window_matches_direct_root():
    # the gain falls so slowly that it stays within 3 dB over the whole first window (corners +-3
    # decades); the crossing is the first sample interval of the next window, where the bracket
    # [w[i-1], w[i]] is the only one that holds the root (w[i-2] is the window's other end)
    G = parse_system(f"(s^0.5 + 1)/(s^{GAMMA} + 1)")
    lo, hi = default_range(G)
    assert (lo, hi) == pytest.approx((1e-3, 1e3))
    target = 10 ** (-3 / 20)  # |G(0)| = 1
    grid = np.logspace(-12, 3, 20001)
    assert np.all(_mag(grid) > target)  # no crossing up to the end of window 1 (so none skipped)
    want = 10 ** brentq(lambda lw: _mag(10**lw) - target, 3, 4, xtol=1e-15)
    assert hi < want < hi * 10 ** (3 / 399)  # inside the first sample step of window 2
    assert G.bandwidth() == pytest.approx(want, rel=1e-10)


def test_margins_passes_omega_range_on():
    G = parse_system("1/(s*(s + 1)*(s + 2))")
    assert G.margins().gain_margin == pytest.approx(6.0, rel=1e-9)  # phase crossover at sqrt(2)
    # the only phase crossover lies below the range searched: no gain margin found there
    assert G.margins(omega_range=(10.0, 100.0)).gain_margin == np.inf
    with pytest.raises(ParameterError, match="omega_range must have lo < hi"):
        G.margins(omega_range=(5.0, 1.0))


def test_phase_accepts_the_closed_ends_of_omega_range():
    G = parse_system("1/(s + 1)")
    w = np.array([1e-30, 1.0, 1e30])  # OMEGA_RANGE = [1e-30, 1e30] rad/s, both ends allowed
    got = G.phase(w, deg=False)
    np.testing.assert_allclose(got, -np.arctan(w), rtol=1e-12, atol=1e-40)
    with pytest.raises(ParameterError, match="omega"):
        G.phase(np.array([1e31]), deg=False)


@pytest.mark.parametrize("text, pos", [("", 1), ("  ", 3)])
def test_empty_polynomial_message_says_a_term_is_expected(text, pos):
    with pytest.raises(ParseError, match=rf"expected a term at position {pos}, found end of input"):
        parse_monomials(text)

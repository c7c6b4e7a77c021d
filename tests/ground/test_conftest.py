"""The shared fixtures of conftest.py: mpmath's global precision does not leak between tests."""
import mpmath

from conftest import _SESSION_PREC


def test_a_test_may_raise_the_global_precision():
    mpmath.mp.dps = 50
    assert mpmath.mp.dps == 50


def test_the_next_test_starts_at_the_session_precision():
    # runs after the test above (file order); without the fixture it would see 50 digits
    assert mpmath.mp.prec == _SESSION_PREC == 53

"""Fixtures shared by every test module."""
import mpmath
import pytest

# mpmath's working precision when the test session starts (before any test module is imported).
_SESSION_PREC = mpmath.mp.prec


@pytest.fixture(autouse=True)
def _restore_mpmath_precision():
    """Every test starts at the session's mpmath precision and cannot leak its own to the next.

    Tests that set ``mpmath.mp.dps`` directly would otherwise change the digits of every later
    test, so results would depend on the order the tests run in.
    """
    mpmath.mp.prec = _SESSION_PREC
    yield
    mpmath.mp.prec = _SESSION_PREC

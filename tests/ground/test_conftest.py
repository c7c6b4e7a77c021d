"""The shared fixtures of conftest.py: mpmath's global precision does not leak between tests."""
import os

import mpmath
import pytest


@pytest.fixture
def session_prec(request):
    """``_SESSION_PREC`` of tests/conftest.py, from the module pytest loaded (found by its path: the
    module name "conftest" is also tests/report/conftest.py's, so ``import conftest`` finds whichever
    folder the session collected last)."""
    path = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "conftest.py")
    found = [p for p in request.config.pluginmanager.get_plugins() if getattr(p, "__file__", None) == path]
    assert len(found) == 1, path
    return found[0]._SESSION_PREC


def test_a_test_may_raise_the_global_precision():
    mpmath.mp.dps = 50
    assert mpmath.mp.dps == 50


def test_the_next_test_starts_at_the_session_precision(session_prec):
    # runs after the test above (file order); without the fixture it would see 50 digits
    assert mpmath.mp.prec == session_prec == 53

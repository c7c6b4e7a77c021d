"""Fixtures shared by every test module."""
import os
import subprocess

import tempfile

import mpmath
import pytest

# the report's study cache (foanalysis/report/study_cache.py): the tests neither read the user's
# cached studies nor write into ~/.cache; every session starts from an empty one of its own
os.environ["FOANALYSIS_REPORT_CACHE"] = tempfile.mkdtemp(prefix="foanalysis-tests-report-cache-")

if os.environ.get("MUTANT_UNDER_TEST"):
    # under mutmut every call goes through a trampoline (about three frames a call): a parser
    # nesting the 200 levels its grammar allows would hit Python's default 1000 frames
    import sys

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 20000))

if os.environ.get("MUTANT_UNDER_TEST") == "stats":
    # tools/mutation.py: mutmut's stats phase records, in this process, which tests call which
    # function; a child process (a CLI test's `python -m foanalysis`) would try to record too and
    # fail, finding no mutmut configuration in its working folder.  Children run unrecorded.
    _popen_init = subprocess.Popen.__init__

    def _unrecorded_popen_init(self, *args, env=None, **kwargs):
        env = dict(os.environ if env is None else env)
        env.pop("MUTANT_UNDER_TEST", None)
        _popen_init(self, *args, env=env, **kwargs)

    subprocess.Popen.__init__ = _unrecorded_popen_init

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


def _run_cli(argv):
    """The console script's ``main(argv)`` in this process: ``(exit code, stdout, stderr)``."""
    import io
    from contextlib import redirect_stderr, redirect_stdout

    from foanalysis.cli import main

    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse's errors exit
            code = exc.code
    return code, out.getvalue(), err.getvalue()


@pytest.fixture
def run_cli():
    """``run_cli(argv) -> (exit code, stdout, stderr)``: a CLI call in this process."""
    return _run_cli


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """Under pytest-xdist (``-n``, ``--dist loadgroup``): one worker per test module, so a module's
    fixtures are built once; the modules of tests/report share the session's quick report
    (tests/report/conftest.py), so they go to one worker together."""
    if not config.pluginmanager.hasplugin("xdist"):
        return
    for item in items:
        parts = item.path.relative_to(config.rootpath).parts
        group = "tests/report" if parts[:2] == ("tests", "report") else "/".join(parts)
        item.add_marker(pytest.mark.xdist_group(group))

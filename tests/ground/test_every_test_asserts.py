"""Every test asserts something (issue 29, item 4).

A test passes when it asserts (``assert``, ``pytest.raises``/``warns``/``approx``, a numpy or
python-control comparison helper, a helper of ours whose name starts with ``assert``/``check``
and which itself asserts) or is marked ``@pytest.mark.smoke`` (it only shows that a path runs,
and says so).  The scan reads the test files' syntax trees; nothing is imported or run.
"""
import ast
from pathlib import Path


TESTS = Path(__file__).resolve().parents[1]

# calls that compare or expect: pytest's, numpy's, and helpers named for what they do
_ASSERTING_ATTRS = {"raises", "warns", "deprecated_call", "fail", "approx", "xfail", "skip"}


def _calls_assertion(node, helpers):
    for sub in ast.walk(node):
        if isinstance(sub, ast.Assert):
            return True
        if isinstance(sub, ast.Call):
            f = sub.func
            name = f.attr if isinstance(f, ast.Attribute) else f.id if isinstance(f, ast.Name) else ""
            if name in _ASSERTING_ATTRS or name.startswith(("assert", "check_")) or name in helpers:
                return True
    return False


def _is_smoke(fn):
    for d in fn.decorator_list:
        text = ast.unparse(d)
        if text.startswith(("pytest.mark.smoke", "mark.smoke")):
            return True
    return False


def _functions(tree):
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield node


def _asserting_helpers(tree):
    """Module-level helpers (not tests) that assert: a test calling one asserts too."""
    names, changed = set(), True
    funcs = [f for f in _functions(tree) if not f.name.startswith("test")]
    while changed:  # a helper calling an asserting helper asserts as well
        changed = False
        for f in funcs:
            if f.name not in names and _calls_assertion(f, names):
                names.add(f.name)
                changed = True
    return names


def assertion_free_tests(root=TESTS):
    """``path::name`` of every test function that asserts nothing and is not marked smoke."""
    found = []
    for path in sorted(root.rglob("test_*.py")):
        tree = ast.parse(path.read_text(), filename=str(path))
        helpers = _asserting_helpers(tree)
        for fn in _functions(tree):
            if fn.name.startswith("test") and not _is_smoke(fn) and not _calls_assertion(fn, helpers):
                found.append(f"{path.relative_to(root)}::{fn.name}")
    return found


def test_every_test_asserts_or_is_marked_smoke():
    bad = assertion_free_tests()
    assert not bad, "tests that assert nothing (assert, or mark @pytest.mark.smoke):\n" + "\n".join(bad)


def test_the_scan_finds_a_test_without_assertion(tmp_path):
    (tmp_path / "test_planted.py").write_text(
        "import pytest\n"
        "def helper(x):\n    assert x\n"
        "def test_silent():\n    y = 1 + 1\n"
        "def test_asserts():\n    assert 1 + 1 == 2\n"
        "def test_uses_helper():\n    helper(1)\n"
        "def test_raises():\n    with pytest.raises(ValueError):\n        int('x')\n"
        "@pytest.mark.smoke\ndef test_smoke():\n    y = 1\n")
    assert assertion_free_tests(tmp_path) == ["test_planted.py::test_silent"]


def test_smoke_marker_is_registered(pytestconfig):
    # an unregistered marker only warns, so a typo (smok) would silently exempt a test
    assert any(m.startswith("smoke:") for m in pytestconfig.getini("markers"))

"""The package's own structure, read from its source with ``ast`` (nothing is imported).

* no module imports another module's private (``_name``) names;
* no ``assert`` statement (``python -O`` strips them: runtime checks must raise);
* each layer imports only downward (DESIGN.md, "One direction of flow").
"""
import ast
import functools
import pathlib

import pytest

PACKAGE = pathlib.Path(__file__).resolve().parent.parent / "foanalysis"

# Layers, bottom to top, by the first component below ``foanalysis``; anything not listed is a
# numeric module (models, analyses, result objects: systems, stability, simulation, ...).
LAYERS = {"errors": 0, "jsonable": 0, "limits": 0, "deprecation": 0, "lazy": 0, "params": 1, "plotting": 3,
          "report": 4, "cli": 5, "__main__": 5}
NUMERIC = 2
# (importing module, imported module) pairs that break a rule today, each with its fix.
KNOWN_EXCEPTIONS = {
    # the deprecated alias render_quadruped_frames: the old API rendered inside plotting/
    ("foanalysis.plotting.quadruped", "foanalysis.quadruped.render"),
}


def _module_name(path):
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _sources():
    return sorted(PACKAGE.rglob("*.py"))


def _is_module(name):
    rel = pathlib.Path(*name.split("."))
    return (PACKAGE.parent / rel).with_suffix(".py").exists() or (PACKAGE.parent / rel / "__init__.py").exists()


def _with_parents(tree):
    for node in ast.walk(tree):
        for child in ast.iter_child_nodes(node):
            child.parent = node
    return tree


@functools.lru_cache(maxsize=None)
def _parsed(path):
    """The package file's syntax tree with parent links, parsed once for all the scans here."""
    return _with_parents(ast.parse(path.read_text(encoding="utf-8"), filename=str(path)))


def _enclosing_function(node):
    """Name of the innermost function around ``node``, or None at module level (class bodies included)."""
    while hasattr(node, "parent"):
        node = node.parent
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            return node.name
    return None


def package_imports(path, text=None):
    """Every import of a foanalysis module in ``path``: (target module, imported name or None, node).

    ``from .x import y`` gives target ``foanalysis...x`` and name ``y``, unless ``y`` is itself a
    module (then the target is that module and the name is None).  ``text`` replaces the file's
    source (to test the rules on planted imports).
    """
    source = _module_name(path)
    package = source if path.name == "__init__.py" else source.rpartition(".")[0]
    tree = _parsed(path) if text is None else _with_parents(ast.parse(text, filename=str(path)))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(a.name, None, node) for a in node.names if a.name.split(".")[0] == "foanalysis"]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.split(".")[0] != "foanalysis":
                continue
            for a in node.names:
                sub = f"{target}.{a.name}"
                out.append((sub, None, node) if _is_module(sub) else (target, a.name, node))
    return out


def _layer(module):
    parts = module.split(".")
    return 0 if len(parts) == 1 else LAYERS.get(parts[1], NUMERIC)  # the root package imports nothing eagerly


def _top(module):
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def _violations(path, text=None):
    """Rule breaches of one file (or of ``text`` placed at ``path``), as readable strings."""
    source = _module_name(path)
    out = []
    for target, name, node in package_imports(path, text):
        where = f"{path.relative_to(PACKAGE.parent)}:{node.lineno}: {source} imports {target}" + (
            f".{name}" if name else "")
        if (source, target) in KNOWN_EXCEPTIONS or _top(source) == _top(target):
            continue
        function = _enclosing_function(node)
        up = _layer(target) > _layer(source)
        if _top(target) == "cli" and _top(source) not in ("cli", "__main__"):
            out.append(f"{where}: only the CLI imports the CLI")
        elif up and function is None:
            out.append(f"{where}: a module-level import from a higher layer")
        elif up and not (_layer(source) == NUMERIC and _top(target) == "plotting" and function == "plot"):
            # the one lazy upward import allowed: a result's .plot() delegating to plotting/
            out.append(f"{where} (in {function}()): an import from a higher layer")
        elif _top(source) == "plotting" and _layer(target) == NUMERIC and not (name and name.isupper()):
            out.append(f"{where}: drawing takes what it draws; from numeric modules it imports only constants")
    return out


def test_the_scan_sees_the_imports_it_checks():
    # the scanner itself, on files whose imports are known
    found = {(t, n) for t, n, _ in package_imports(PACKAGE / "regions.py")}
    assert ("foanalysis.stability", "mass_damping") in found and ("foanalysis.errors", "check_pair") in found
    found = {(t, n) for t, n, _ in package_imports(PACKAGE / "cli" / "stability.py")}
    assert ("foanalysis.regions", "variant_key") in found


def test_no_module_imports_private_names_of_another():
    bad = []
    for path in _sources():
        source = _module_name(path)
        for target, name, node in package_imports(path):
            if target != source and name and name.startswith("_") and not name.endswith("__"):
                bad.append(f"{path.relative_to(PACKAGE.parent)}:{node.lineno}: from {target} import {name}")
    assert not bad, "private names imported across modules (make them public where shared):\n" + "\n".join(bad)


def test_the_package_has_no_assert_statements():
    bad = [f"{path.relative_to(PACKAGE.parent)}:{node.lineno}"
           for path in _sources() for node in ast.walk(_parsed(path))
           if isinstance(node, ast.Assert)]
    assert not bad, "assert is stripped by python -O; raise (foanalysis.errors.require) instead:\n" + "\n".join(bad)


def test_layers_import_only_downward():
    bad = [v for path in _sources() for v in _violations(path)]
    assert not bad, "imports against the flow of DESIGN.md:\n" + "\n".join(bad)


def test_known_exceptions_are_still_needed():
    # an exception that no longer matches any import is stale: remove it from the table
    pairs = {(_module_name(p), t) for p in _sources() for t, _, _ in package_imports(p)}
    assert KNOWN_EXCEPTIONS <= pairs, f"stale exceptions: {sorted(KNOWN_EXCEPTIONS - pairs)}"


@pytest.mark.parametrize("text, expected", [
    ("from ..cli.common import info\n", "only the CLI imports the CLI"),
    ("def f():\n    from ..cli import main\n", "only the CLI imports the CLI"),
    ("from ..plotting.bode import plot_bode\n", "a module-level import from a higher layer"),
    ("def f():\n    from ..plotting import bode\n", "(in f()): an import from a higher layer"),
    ("class R:\n    def plot(self):\n        from ..plotting.bode import plot_bode\n", None),
    ("from ..report.build import Section\n", "a module-level import from a higher layer"),
    ("from ..stability import critical_sigma\n", None),
])
def test_layer_rules_on_planted_imports(text, expected):
    # as if a numeric module foanalysis/systems/planted.py held this one import
    found = _violations(PACKAGE / "systems" / "planted.py", text)
    assert (found == []) if expected is None else (len(found) == 1 and expected in found[0]), found


@pytest.mark.parametrize("text, n_bad", [
    ("from ..regions import UNITS\n", 0),
    ("from ..regions import stability_region\n", 1),
    ("from ..report import build\n", 1),
])
def test_plotting_takes_constants_not_computations_from_numeric_modules(text, n_bad):
    assert len(_violations(PACKAGE / "plotting" / "planted.py", text)) == n_bad

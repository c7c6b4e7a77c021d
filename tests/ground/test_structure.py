"""The package's own structure, read from its source with ``ast`` (nothing is imported).

* no module imports another module's private (``_name``) names;
* no ``assert`` statement (``python -O`` strips them: runtime checks must raise);
* each layer imports only downward (DESIGN.md, "One direction of flow").
"""
import ast
import functools
import pathlib

import pytest

PACKAGE = pathlib.Path(__file__).resolve().parents[2] / "foanalysis"

# Layers, bottom to top, by the first component below ``foanalysis`` (README, "Layout"): the ground
# modules, the toolbox (systems, approximations, time responses, analyses, design, identification),
# the study engine, the paper as one application, and drawing, the report and the CLI on top.
GROUND = ("errors", "results", "jsonable", "lazy", "limits", "deprecation")
LAYERS = {**dict.fromkeys(GROUND, 0), "systems": 1, "approx": 2, "time": 3, "analysis": 4, "design": 5,
          "identify": 5, "studies": 6, "paper": 7, "plotting": 8, "report": 9, "cli": 10, "__main__": 10}
TOOLBOX = ("systems", "approx", "time", "analysis", "design", "identify")
# (importing module, imported module) pairs that break a rule today, each with its fix.
KNOWN_EXCEPTIONS = set()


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
    if len(parts) == 1:
        return 0  # the root package imports nothing eagerly
    if parts[1] not in LAYERS:
        raise AssertionError(f"{module}: a module outside the layers of the README's Layout (add it to LAYERS)")
    return LAYERS[parts[1]]


def _is_method(node):
    """Whether the innermost function around ``node`` is defined directly in a class body."""
    while hasattr(node, "parent"):
        node = node.parent
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            return isinstance(getattr(node, "parent", None), ast.ClassDef)
    return False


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
        numeric = 1 <= _layer(target) <= LAYERS["paper"]
        if _top(target) == "cli" and _top(source) not in ("cli", "__main__"):
            out.append(f"{where}: only the CLI imports the CLI")
        elif up and function is None:
            out.append(f"{where}: a module-level import from a higher layer")
        elif up and _top(target) == "plotting" and function == "plot" and _layer(source) <= LAYERS["paper"]:
            pass  # a result's .plot() delegating to plotting/
        elif up and _top(source) in TOOLBOX and _top(target) in TOOLBOX and _is_method(node):
            pass  # a convenience method of the object (G.step_response, G.margins) imports its implementation
        elif up:
            out.append(f"{where} (in {function}()): an import from a higher layer")
        elif _top(source) == "plotting" and numeric and not (name and name.isupper()):
            out.append(f"{where}: drawing takes what it draws; from numeric modules it imports only constants")
    return out


def test_the_scan_sees_the_imports_it_checks():
    # the scanner itself, on files whose imports are known
    found = {(t, n) for t, n, _ in package_imports(PACKAGE / "paper" / "regions.py")}
    assert ("foanalysis.paper.sampled_data", "mass_damping") in found and ("foanalysis.errors", "check_pair") in found
    found = {(t, n) for t, n, _ in package_imports(PACKAGE / "cli" / "stability.py")}
    assert ("foanalysis.paper.regions", "variant_key") in found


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


@pytest.mark.parametrize("where, text, expected", [
    ("systems", "from ..cli.common import info\n", "only the CLI imports the CLI"),
    ("systems", "def f():\n    from ..cli import main\n", "only the CLI imports the CLI"),
    ("systems", "from ..plotting.bode import plot_bode\n", "a module-level import from a higher layer"),
    ("systems", "def f():\n    from ..plotting import bode\n", "(in f()): an import from a higher layer"),
    ("systems", "class R:\n    def plot(self):\n        from ..plotting.bode import plot_bode\n", None),
    ("systems", "from ..report.build import Section\n", "a module-level import from a higher layer"),
    ("systems", "from ..errors import ParameterError\n", None),
    ("systems", "from ..time.gl import step_response\n", "a module-level import from a higher layer"),
    ("systems", "from ..paper.params import PAPER_DEFAULT\n", "a module-level import from a higher layer"),
    # a convenience method of the object may import its implementation lazily; a function may not
    ("systems", "class G:\n    def step(self):\n        from ..time.responses import system_response\n", None),
    ("systems", "def step(g):\n    from ..time.responses import system_response\n",
     "(in step()): an import from a higher layer"),
    ("systems", "class G:\n    def study(self):\n        from ..studies import run_study\n",
     "(in study()): an import from a higher layer"),
    ("time", "from ..analysis.margins import stability_margins\n", "a module-level import from a higher layer"),
    ("time", "from ..systems.fotf import FOTF\n", None),
    ("analysis", "from ..time.responses import system_response\n", None),
    ("studies", "def f():\n    from ..paper.params import PAPER_DEFAULT\n", "(in f()): an import from a higher layer"),
    ("paper", "from ..studies.analyses import register_analysis\n", None),
    ("approx", "from ..paper.params import DEFAULT_BAND\n", "a module-level import from a higher layer"),
])
def test_layer_rules_on_planted_imports(where, text, expected):
    # as if a module foanalysis/<where>/planted.py held this one import
    found = _violations(PACKAGE / where / "planted.py", text)
    assert (found == []) if expected is None else (len(found) == 1 and expected in found[0]), found


@pytest.mark.parametrize("text, n_bad", [
    ("from ..paper.regions import UNITS\n", 0),
    ("from ..paper.regions import stability_region\n", 1),
    ("from ..report import build\n", 1),
])
def test_plotting_takes_constants_not_computations_from_numeric_modules(text, n_bad):
    assert len(_violations(PACKAGE / "plotting" / "planted.py", text)) == n_bad


def _module_level_graph():
    """``{module: modules it imports at module level}`` (an ``if``/``try`` at module level counts)."""
    graph = {}
    for path in _sources():
        source = _module_name(path)
        edges = graph.setdefault(source, set())
        for target, _, node in package_imports(path):
            if _enclosing_function(node) is None and target != source:
                edges.add(target)
                # importing a.b.c runs the __init__ of a.b first
                # (a package that holds the importing module is already being imported: no edge)
                parts = target.split(".")
                edges.update(pkg for pkg in (".".join(parts[:k]) for k in range(2, len(parts)))
                             if not (source == pkg or source.startswith(pkg + ".")))
    return graph


def _cycles(graph):
    """Every cycle found by a depth-first search, each as a list of modules (empty: acyclic)."""
    state, stack, found = {}, [], []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for n in sorted(graph.get(m, ())):
            if state.get(n) == 1:
                found.append(stack[stack.index(n):] + [n])
            elif n not in state:
                visit(n)
        stack.pop()
        state[m] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m)
    return found


def test_no_import_cycle_at_module_level():
    cycles = _cycles(_module_level_graph())
    assert not cycles, "module-level import cycles:\n" + "\n".join(" -> ".join(c) for c in cycles)


def test_the_cycle_search_finds_a_planted_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == [["a", "b", "c", "a"]]
    assert _cycles({"a": {"b"}, "b": set(), "c": {"a", "b"}}) == []


def test_the_root_holds_only_the_ground_modules():
    modules = {p.stem for p in PACKAGE.glob("*.py")} - {"__init__", "__main__"}
    packages = {p.parent.name for p in PACKAGE.glob("*/__init__.py")}
    assert modules == set(GROUND), sorted(modules ^ set(GROUND))
    assert packages <= set(LAYERS), sorted(packages - set(LAYERS))


def test_every_package_is_in_a_layer():
    for path in _sources():
        assert _layer(_module_name(path)) is not None  # _layer raises for a module outside the layers


def test_the_test_layout_mirrors_the_package_layout():
    # tests/<layer>/ for each package a test exercises (tests/ground/ for the root modules); a test
    # file at the top of tests/ or in a folder no package has would say nothing of where it belongs
    tests = PACKAGE.parent / "tests"
    packages = {p.parent.name for p in PACKAGE.glob("*/__init__.py")} | {"ground"}
    stray = sorted(p.name for p in tests.glob("test_*.py"))
    folders = {p.parent.name for p in tests.glob("*/test_*.py")}
    assert not stray, f"test files outside a layer folder: {stray}"
    assert folders <= packages, f"test folders without a package: {sorted(folders - packages)}"
    names = [p.name for p in tests.rglob("test_*.py")]
    assert len(names) == len(set(names)), "test file names must be unique (pytest's default import mode)"

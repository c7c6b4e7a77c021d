"""Every public function, method and class documents each of its parameters in numpydoc style, and
documents none that does not exist (after python-control's ``control/tests/docstrings_test.py``).

Public means: every name of ``foanalysis.__all__``, and the public names of every public submodule
(its ``__all__``, or the names it defines without a leading underscore when it has none), with the
public methods of public classes.  A class documents its constructor in its own docstring
(``Parameters``, or ``Attributes`` for a dataclass whose fields are the constructor's parameters).
"""
import importlib
import inspect
import pkgutil
import re

import pytest

import foanalysis

EXCLUDED_MODULES = ()  # every public module is held to the rule

_SECTION = re.compile(r"^(\w[\w ]*)\n-{3,}\s*$", re.M)


def _excluded(modname):
    return any(modname == m or modname.startswith(m + ".") for m in EXCLUDED_MODULES)


def _public_modules():
    names = ["foanalysis"] + sorted(m.name for m in pkgutil.walk_packages(foanalysis.__path__, "foanalysis."))
    return [n for n in names if not any(p.startswith("_") for p in n.split(".")) and not _excluded(n)]


def _module_names(module):
    if hasattr(module, "__all__"):
        return [n for n in module.__all__ if not n.startswith("__")]
    return [n for n, v in vars(module).items() if not n.startswith("_")
            and (inspect.isfunction(v) or inspect.isclass(v)) and v.__module__ == module.__name__]


def _public_objects():
    """``{qualified name: object}`` of the public functions, classes and methods of the package."""
    found = {}
    for modname in _public_modules():
        module = importlib.import_module(modname)
        for name in _module_names(module):
            obj = getattr(module, name)
            if not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue  # constants, instances
            if not obj.__module__.startswith("foanalysis") or _excluded(obj.__module__):
                continue
            found.setdefault(f"{obj.__module__}.{obj.__qualname__}", obj)
            if inspect.isclass(obj):
                for attr, member in vars(obj).items():
                    if isinstance(member, (classmethod, staticmethod)):
                        member = member.__func__
                    if (attr.startswith("_") and attr != "__call__") or not inspect.isfunction(member):
                        continue
                    if member.__module__ != obj.__module__:
                        continue  # made elsewhere (results.delegate_plot), checked where it is defined
                    found.setdefault(f"{obj.__module__}.{member.__qualname__}", member)
    return found


def section(doc, title):
    """The entry names of a numpydoc section (``Parameters``, ``Attributes``) of a cleaned docstring."""
    heads = list(_SECTION.finditer(doc))
    for k, m in enumerate(heads):
        if m.group(1).strip() == title:
            body = doc[m.end():heads[k + 1].start() if k + 1 < len(heads) else len(doc)]
            names = []
            for line in body.splitlines():
                if line and not line[0].isspace():
                    head = line.split(" : ")[0] if " : " in line else line.rstrip(":")
                    names += [n.strip() for n in head.split(",") if n.strip()]
            return names
    return None


def _documented(obj):
    doc = inspect.getdoc(obj) or ""
    names = section(doc, "Parameters")
    if inspect.isclass(obj) and names is None:
        names = section(doc, "Attributes")
    return names


def _signature_names(obj):
    target = obj.__init__ if inspect.isclass(obj) else obj
    if inspect.isclass(obj) and not inspect.isfunction(target):
        return []  # a constructor inherited from a builtin (object, Exception): nothing of ours
    try:
        sig = inspect.signature(target)
    except (TypeError, ValueError):  # pragma: no cover - builtins
        return []
    out = []
    for i, p in enumerate(sig.parameters.values()):
        if i == 0 and p.name in ("self", "cls") and (inspect.isclass(obj) or "." in obj.__qualname__):
            continue
        out.append({p.VAR_POSITIONAL: f"*{p.name}", p.VAR_KEYWORD: f"**{p.name}"}.get(p.kind, p.name))
    return out


def _problems(qualname, obj):
    params = _signature_names(obj)
    documented = _documented(obj)
    if not params:
        return []
    if documented is None:
        return [f"{qualname}: no Parameters section for {', '.join(params)}"]
    # a constructor's docstring may be the class's; **kw may be written **kw or kw
    norm = {d.lstrip("*") for d in documented}
    missing = [p for p in params if p.lstrip("*") not in norm]
    extra = [d for d in documented if d.lstrip("*") not in {p.lstrip("*") for p in params}]
    out = [f"{qualname}: parameter {p!r} is not documented" for p in missing]
    out += [f"{qualname}: documents {d!r}, which is not a parameter" for d in extra]
    return out


PUBLIC = _public_objects()


def test_the_walk_finds_the_public_api():
    # the lazily re-exported API and methods of the systems-first objects are all in the walk
    for name in ("foanalysis.systems.stability.fo_stability", "foanalysis.systems.fotf.FOTF.step_response",
                 "foanalysis.paper.comparison.compare_bode", "foanalysis.paper.simulation.fuzzy.FuzzyScheduler.__call__"):
        assert name in PUBLIC
    assert len(PUBLIC) > 300
    assert any(n.startswith("foanalysis.paper.quadruped.") for n in PUBLIC)


@pytest.mark.parametrize("qualname", sorted(PUBLIC))
def test_every_parameter_is_documented(qualname):
    problems = _problems(qualname, PUBLIC[qualname])
    assert not problems, "\n".join(problems)


def _sample_a(x, y=1, *args, **kw):
    """Sample.

    Parameters
    ----------
    x, y : float
        Two.
    *args
        More.
    **kw
        Passed on.
    """


def _sample_b(x, y):
    """Sample.

    Parameters
    ----------
    x : float
    z : float
        Not a parameter.

    Returns
    -------
    float
    """


def test_the_checker_itself():
    assert section(inspect.getdoc(_sample_a), "Parameters") == ["x", "y", "*args", "**kw"]
    assert _problems("a", _sample_a) == []
    assert _problems("b", _sample_b) == ["b: parameter 'y' is not documented",
                                         "b: documents 'z', which is not a parameter"]
    assert _problems("c", lambda q: q) == ["c: no Parameters section for q"]

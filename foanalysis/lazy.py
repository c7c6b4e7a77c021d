"""Lazy re-exports: a package's public names imported from their modules on first use.

So ``import foanalysis`` (and ``import foanalysis.paper.simulation``) imports none of numpy, scipy, sympy,
control or matplotlib until a name that needs them is used.
"""
import importlib

__all__ = ["lazy_exports"]


def lazy_exports(namespace, table, submodules=()):
    """A module-level ``__getattr__`` and ``__dir__`` for a package that re-exports names lazily.

    Parameters
    ----------
    namespace : dict
        The package's ``globals()``; a name, once imported, is cached there.
    table : dict
        Public name -> module (relative to the package) that defines it.
    submodules : sequence of str
        Submodules that ``package.name`` returns (imported on first use).

    Returns
    -------
    (callable, callable)
        ``__getattr__`` (an AttributeError for any other name) and ``__dir__`` (the package's
        ``__all__`` and ``submodules``).

    Examples
    --------
    >>> ns = {"__name__": "foanalysis", "__all__": ["ParameterError"]}
    >>> getattr_, dir_ = lazy_exports(ns, {"ParameterError": "errors"})
    >>> getattr_("ParameterError").__name__, "ParameterError" in ns, dir_()
    ('ParameterError', True, ['ParameterError'])
    """
    package = namespace["__name__"]

    def __getattr__(name):
        if name in submodules:
            return importlib.import_module(f".{name}", package)
        module = table.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f".{module}", package), name)
        namespace[name] = value
        return value

    def __dir__():
        return sorted(set(namespace.get("__all__", ())) | set(submodules))

    return __getattr__, __dir__

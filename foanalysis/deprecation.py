"""Old spellings of renamed parameters, kept working with a :class:`DeprecationWarning`.

The toolkit uses one name per idea (README, "Names"): ``dt`` for a sample period, ``band`` and
``order`` for an Oustaloup filter, ``beta_mapped`` and ``eq10`` for the integer-order models of
eq. 9 and eq. 10.  Spellings a user could already depend on (keyword arguments, realisation
names, JSON keys) stay accepted through the helpers here, so every alias warns the same way.
"""
import functools
import warnings

__all__ = ["warn_renamed", "renamed_kwargs", "pop_renamed", "oustaloup_settings", "REALISATION_ALIASES", "MODEL_ALIASES",
           "realisation_name", "AliasDict", "with_old_keys",
           "MOVED_MODULES", "moved_module", "MOVED_NAMES", "moved_names_getattr", "MovedModuleFinder", "install_moved_modules"]

# old name -> current name: simulation realisations, frequency-comparison models
REALISATION_ALIASES = {"beta": "beta_mapped"}
MODEL_ALIASES = {"eq10_implied": "eq10"}


class AliasDict(dict):
    """A dict keyed by current names that still answers an old key (with a DeprecationWarning).

    Iteration, ``len`` and ``in`` see the current keys only; ``d[old]`` and ``d.get(old)`` warn
    and return ``d[new]``.

    Parameters
    ----------
    data : mapping or iterable of pairs
        The entries, under current names.
    aliases : dict of str -> str, optional
        Old key -> current key.
    """

    def __init__(self, data=(), aliases=None):
        super().__init__(data)
        self.aliases = dict(aliases or {})

    def __missing__(self, key):
        if key in self.aliases and self.aliases[key] in self:
            warn_renamed(key, self.aliases[key], "key", stacklevel=3)
            return self[self.aliases[key]]
        raise KeyError(key)

    def get(self, key, default=None):
        """``self[key]`` (an old key warns), or ``default`` when there is no such key.

        Parameters
        ----------
        key : str
            A current or deprecated key.
        default : object
            Returned when ``key`` is absent.
        """
        try:
            return self[key]
        except KeyError:
            return default


def with_old_keys(mapping, aliases):
    """A plain dict with each deprecated key beside its current one (same value), for JSON readers.

    Parameters
    ----------
    mapping : dict
        Entries under current names.
    aliases : dict of str -> str
        Old key -> current key; an old key is added only when its current key is present.
    """
    out = dict(mapping)
    out.update({old: mapping[new] for old, new in aliases.items() if new in mapping})
    return out


def warn_renamed(old, new, where, stacklevel=3):
    """Emit the one DeprecationWarning text of a renamed name: ``old`` is now ``new`` in ``where``.

    Parameters
    ----------
    old, new : str
        The deprecated and the current spelling.
    where : str
        The function, flag or key it belongs to (starts the message).
    stacklevel : int
        Passed to :func:`warnings.warn`, so the warning points at the user's call.
    """
    warnings.warn(f"{where}: {old!r} is deprecated, use {new!r}", DeprecationWarning, stacklevel=stacklevel)


def renamed_kwargs(**renames):
    """Decorator: accept the old keyword ``old=`` for the parameter now called ``renames[old]``.

    Positional calls are unaffected (the position did not change).  Passing both spellings is a
    :class:`TypeError`, as for any duplicated argument.

    Parameters
    ----------
    **renames : str
        ``old="new"`` per renamed keyword.
    """

    def wrap(func):
        @functools.wraps(func)
        def inner(*args, **kwargs):
            for old, new in renames.items():
                if old in kwargs:
                    if new in kwargs:
                        raise TypeError(f"{func.__qualname__}() got both {old!r} (deprecated) and {new!r}")
                    warn_renamed(old, new, f"{func.__qualname__}()")
                    kwargs[new] = kwargs.pop(old)
            return func(*args, **kwargs)

        return inner

    return wrap


def pop_renamed(kwargs, old, new, value, where):
    """``value``, or ``kwargs.pop(old)`` with a warning: for functions that take ``**options`` and whose
    own warnings must point at the caller (a decorator would add a frame to their ``stacklevel``).

    Parameters
    ----------
    kwargs : dict
        The caller's ``**options``; ``old`` is removed from it when present.
    old, new : str
        The deprecated and the current keyword.
    value : object
        The value passed under ``new`` (None when not passed).
    where : str
        The function's name, for the messages.
    """
    if old not in kwargs:
        return value
    if value is not None:
        raise TypeError(f"{where}() got both {old!r} (deprecated) and {new!r}")
    warn_renamed(old, new, f"{where}()", stacklevel=4)
    return kwargs.pop(old)


def oustaloup_settings(band, order, where, wb=None, wh=None, N=None, *, default_order):
    """Resolve an Oustaloup filter's ``band``/``order`` against the old ``wb``, ``wh``, ``N``.

    The old call ``f(r, wb, wh, N)`` passed the band edges positionally; a scalar ``band`` is read
    as that form (``band = wb``, ``order = wh``, ``N``) with a warning.

    Parameters
    ----------
    band : (float, float) or float
        ``(wb, wh)`` in rad/s, or (old positional form) ``wb``.
    order : int or float
        The filter order, or (old positional form) ``wh``.
    where : str
        The function's name, for the warning.
    wb, wh : float, optional
        Deprecated keywords of the band edges.
    N : int, optional
        Deprecated keyword of ``order``.
    default_order : int
        The function's default order (:data:`foanalysis.approx.oustaloup.DEFAULT_ORDER`), for the old
        positional form without ``N``.

    Returns
    -------
    (tuple, object)
        ``((wb, wh), order)``, not yet validated (the caller's validator names the bad value).
    """
    import numbers

    if isinstance(band, numbers.Real):  # the old positional form f(r, wb, wh, N)
        warn_renamed("positional wb, wh, N", "band=(wb, wh), order=N", f"{where}()", stacklevel=4)
        band, order, N = (band, order), (default_order if N is None else N), None
    if wb is not None or wh is not None:
        warn_renamed("wb, wh", "band=(wb, wh)", f"{where}()", stacklevel=4)
        band = (band[0] if wb is None else wb, band[1] if wh is None else wh)
    if N is not None:
        warn_renamed("N", "order", f"{where}()", stacklevel=4)
        order = N
    try:
        lo, hi = band
    except (TypeError, ValueError):
        from .errors import ParameterError

        raise ParameterError(f"band must be a pair (wb, wh) of frequencies in rad/s, got {band!r}") from None
    return (lo, hi), order


def realisation_name(name, where="realisation"):
    """The current name of a simulation realisation (``"beta"`` -> ``"beta_mapped"``, with a warning).

    Parameters
    ----------
    name : str
        A current or deprecated realisation name.
    where : str
        What the name was given to, for the warning.
    """
    if name in REALISATION_ALIASES:
        warn_renamed(name, REALISATION_ALIASES[name], where, stacklevel=4)
        return REALISATION_ALIASES[name]
    return name


# --- moved modules -----------------------------------------------------------------------------
# Old module path -> its place in the layered package (README, "Layout").  One table, one import
# hook: ``import foanalysis.fotime`` (or ``from foanalysis.simulation.loop import X``) still works,
# warns once, and returns the very module object of the new place, so every name is the same object.
# A prefix maps its submodules too (``foanalysis.quadruped.run`` -> ``foanalysis.paper.quadruped.run``).
# A module whose names went to several places maps to a tuple: the old path is then a module that
# looks each name up in those places in turn (the same objects; ``__all__`` is their union).
MOVED_MODULES = {
    "foanalysis.fopoly": "foanalysis.systems.fopoly",
    "foanalysis.fostability": "foanalysis.systems.stability",
    "foanalysis.fostability_results": "foanalysis.systems.stability_results",
    "foanalysis.fractional": ("foanalysis.approx.oustaloup", "foanalysis.time.weights", "foanalysis.time.gl",
                              "foanalysis.systems.frequency"),
    "foanalysis.systems.approx": "foanalysis.approx.realise",
    "foanalysis.systems.exact": "foanalysis.time.exact",
    "foanalysis.systems.timeresp": "foanalysis.time.responses",
    "foanalysis.fotime": ("foanalysis.time.gl", "foanalysis.time.convolution"),
    "foanalysis.lubich": "foanalysis.time.lubich",
    "foanalysis.online": "foanalysis.time.online",
    "foanalysis.mittag_leffler": "foanalysis.time.mittag_leffler",
    "foanalysis.symbolic": "foanalysis.analysis.routh",
    "foanalysis.params": "foanalysis.paper.params",
    "foanalysis.impedance": "foanalysis.paper.impedance",
    "foanalysis.frequency": "foanalysis.paper.comparison",
    "foanalysis.bounds": "foanalysis.paper.bounds",
    "foanalysis.stability": "foanalysis.paper.sampled_data",
    "foanalysis.regions": "foanalysis.paper.regions",
    "foanalysis.derivation": "foanalysis.paper.derivation",
    "foanalysis.simulation": "foanalysis.paper.simulation",
    "foanalysis.quadruped": "foanalysis.paper.quadruped",
}


# (old module, name) -> new module, for single names that left a module that stays: the old module's
# ``__getattr__ = moved_names_getattr(__name__)`` answers them (a lower layer then names no upper one).
MOVED_NAMES = {
    ("foanalysis.plotting.quadruped", "render_quadruped_frames"): "foanalysis.paper.quadruped.render",
}


def moved_names_getattr(module):
    """A module ``__getattr__`` that returns the names :data:`MOVED_NAMES` moved out of ``module``.

    The name itself is the deprecated alias (it warns when used), so this lookup does not warn.

    Parameters
    ----------
    module : str
        The old module's ``__name__``.
    """

    def __getattr__(name):
        new = MOVED_NAMES.get((module, name))
        if new is None:
            raise AttributeError(f"module {module!r} has no attribute {name!r}")
        import importlib

        return getattr(importlib.import_module(new), name)

    return __getattr__


def moved_module(name):
    """The current path of a moved module (``"foanalysis.lubich"`` -> ``"foanalysis.time.lubich"``), or None.

    Parameters
    ----------
    name : str
        An absolute module path; a submodule of a moved package maps with it.

    Returns
    -------
    str, tuple of str, or None
        The new path; a tuple of paths for a module whose names were split between several.

    Examples
    --------
    >>> moved_module("foanalysis.quadruped.run"), moved_module("foanalysis.systems.fotf")
    ('foanalysis.paper.quadruped.run', None)
    >>> moved_module("foanalysis.fotime")
    ('foanalysis.time.gl', 'foanalysis.time.convolution')
    """
    head, tail = name, ""
    while head:
        if head in MOVED_MODULES:
            new = MOVED_MODULES[head]
            return new + tail if isinstance(new, str) else (new if not tail else new[0] + tail)
        head, dot, last = head.rpartition(".")
        tail = f".{last}{tail}" if dot else tail
    return None


class _SplitModule:
    """Stand-in for an old module whose names now live in several modules (looked up in order).

    Its names are the objects of their new modules; setting one (``mock.patch``) sets it where it
    lives, so the code that uses it sees the change.
    """

    def __init__(self, old, places):
        import importlib
        import types

        modules = [importlib.import_module(p) for p in places]
        names = sorted({n for m in modules for n in getattr(m, "__all__", ())})

        def owner(name):
            for m in modules:
                if name in getattr(m, "__all__", ()) or (not name.startswith("_") and hasattr(m, name)):
                    return m
            return None

        class Split(types.ModuleType):
            def __getattr__(self, name):
                m = owner(name)
                if m is None:
                    raise AttributeError(f"module {old!r} has no attribute {name!r} (its names are now in "
                                         f"{', '.join(places)})")
                return getattr(m, name)

            def __setattr__(self, name, value):
                m = owner(name)
                if m is None or name.startswith("__"):
                    super().__setattr__(name, value)
                else:
                    setattr(m, name, value)

            def __delattr__(self, name):
                m = owner(name)
                if m is None:
                    super().__delattr__(name)
                else:
                    delattr(m, name)

            def __dir__(self):
                return names

        self.module = Split(old, f"Deprecated: the names of {old} are now in {', '.join(places)}.")
        object.__setattr__(self.module, "__all__", names)


def _warning_stacklevel():
    """The stack level of the code that imports: past the import system, importlib and foanalysis's own
    lazy lookups (a warning attributed to ``importlib/__init__.py`` is hidden by the default filters)."""
    import os
    import sys

    here = os.path.dirname(os.path.abspath(__file__))
    skip = (os.path.join(here, "deprecation.py"), os.path.join(here, "lazy.py"), os.path.join(here, "__init__.py"))
    level, frame = 1, sys._getframe(1)
    while frame is not None:
        name = frame.f_code.co_filename
        if "importlib" in name and "_bootstrap" in name:
            frame = frame.f_back  # warnings.warn skips these frames itself when it counts the level
            continue
        if not (os.path.basename(os.path.dirname(name)) == "importlib" or name in skip):
            return level
        level += 1
        frame = frame.f_back
    return 2


def _loading_submodule_of(package):
    """True while the import system loads a submodule of ``package`` (it imports the package first).

    Read from the import system's own frames (the ``name`` being found and loaded); where they do
    not show it, the answer is False and the package warns as well (two warnings, none lost).
    """
    import sys

    frame = sys._getframe(1)
    while frame is not None:
        if frame.f_code.co_name == "_find_and_load":
            name = frame.f_locals.get("name")
            if isinstance(name, str) and name.startswith(package + "."):
                return True
        frame = frame.f_back
    return False


class _AliasLoader:
    """Loads an old module path as the module of its new place (which keeps its own ``__spec__``)."""

    def __init__(self, old, new):
        self.old, self.new = old, new
        self.spec = None

    def create_module(self, spec):
        import importlib

        place = self.new if isinstance(self.new, str) else ", ".join(self.new)
        if not _loading_submodule_of(self.old):
            # one warning per import statement: ``import foanalysis.simulation.loop`` names the
            # submodule's new place, not also the package's it passes through
            warnings.warn(f"module {self.old} is deprecated: it is now {place}", DeprecationWarning,
                          stacklevel=_warning_stacklevel())
        if not isinstance(self.new, str):
            return _SplitModule(self.old, self.new).module
        module = importlib.import_module(self.new)
        self.spec = module.__spec__
        return module

    def exec_module(self, module):
        # the import system set __spec__ to the alias's spec: give a moved module its own back
        if self.spec is not None:
            module.__spec__ = self.spec

    def get_code(self, fullname):
        """The new module's code (``python -m`` on an old path runs the new module), or None for a split one.

        Parameters
        ----------
        fullname : str
            The old path.
        """
        if not isinstance(self.new, str):
            return None
        warnings.warn(f"module {self.old} is deprecated: it is now {self.new}", DeprecationWarning, stacklevel=2)
        # run the new module under its own name, so that its relative imports resolve
        return compile(f"import runpy\nrunpy.run_module({self.new!r}, run_name='__main__', alter_sys=True)\n",
                       f"<{self.old} -> {self.new}>", "exec")

    def get_data(self, path):
        """The bytes of a data file of the new place (``pkgutil.get_data`` on an old package path).

        Parameters
        ----------
        path : str
            The file, as ``pkgutil`` forms it from the module's ``__file__``.
        """
        with open(path, "rb") as fh:
            return fh.read()


class MovedModuleFinder:
    """A ``sys.meta_path`` finder for the old paths of :data:`MOVED_MODULES` (first in the path, so a
    submodule of an old package path is never loaded a second time under its old name)."""

    @staticmethod
    def find_spec(fullname, path=None, target=None):
        """The alias spec of ``fullname`` if it is an old path, else None (the usual finders go on).

        Parameters
        ----------
        fullname : str
            The module path being imported.
        path, target : object
            Unused (the ``MetaPathFinder`` protocol).
        """
        new = moved_module(fullname)
        if new is None:
            return None
        import importlib.util

        return importlib.util.spec_from_loader(fullname, _AliasLoader(fullname, new))


def install_moved_modules():
    """Put :class:`MovedModuleFinder` first on ``sys.meta_path`` (once)."""
    import sys

    if not any(f is MovedModuleFinder for f in sys.meta_path):
        sys.meta_path.insert(0, MovedModuleFinder)

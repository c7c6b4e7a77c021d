"""Old spellings of renamed parameters, kept working with a :class:`DeprecationWarning`.

The toolkit uses one name per idea (README, "Names"): ``dt`` for a sample period, ``band`` and
``order`` for an Oustaloup filter, ``beta_mapped`` and ``eq10`` for the integer-order models of
eq. 9 and eq. 10.  Spellings a user could already depend on (keyword arguments, realisation
names, JSON keys) stay accepted through the helpers here, so every alias warns the same way.
"""
import functools
import warnings

__all__ = ["warn_renamed", "renamed_kwargs", "pop_renamed", "oustaloup_settings", "REALISATION_ALIASES", "MODEL_ALIASES",
           "realisation_name", "AliasDict", "with_old_keys"]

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
        The function's default order (:data:`foanalysis.fractional.DEFAULT_ORDER`), for the old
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

"""What result objects share: a ``.plot()`` that delegates to :mod:`foanalysis.plotting`, and the
deprecated dict indexing of results that used to be dicts.

:func:`delegate_plot` makes the ``plot`` method python-control's response objects have: it imports
the plotting function when called (numeric modules never import matplotlib or
:mod:`foanalysis.plotting` at import time) and draws the result with it.

:func:`~foanalysis.paper.comparison.error_atlas`, :func:`~foanalysis.systems.stability.matignon_test`,
:func:`~foanalysis.systems.stability.argument_principle_test` and
:func:`~foanalysis.paper.regions.s_domain_bounds` returned dicts; they return frozen dataclasses now.
Code written against the dicts (``atlas["models"]``, ``r.matignon["n_unstable"]``,
``bounds.get("tustin")``) keeps working through :class:`DictAccess`, which warns once per call
site that the keys are deprecated in favour of the attributes.
"""
import importlib
import warnings

__all__ = ["DictAccess", "brief_repr", "delegate_plot"]


def brief_repr(result):
    """``Name(field=value, ...)`` of a dataclass result, each array shown by its size and range.

    A time response of 500 samples printed its 1000 numbers; a notebook wants what the result is
    (issue 28).  The numbers stay in the fields.  Use as ``__repr__ = brief_repr`` in the class body
    (``@dataclass`` keeps a ``__repr__`` the class defines).

    Parameters
    ----------
    result : dataclass instance
        The result to describe.

    Returns
    -------
    str
    """
    import dataclasses

    return f"{type(result).__name__}(" + ", ".join(
        f"{f.name}={_brief(getattr(result, f.name))}" for f in dataclasses.fields(result)) + ")"


def _brief(value):
    if getattr(value, "ndim", 0) and hasattr(value, "dtype"):  # a numpy array (not a scalar)
        import numpy as np

        finite = value[np.isfinite(value)] if value.dtype.kind in "fciu" else value[:0]
        if value.dtype.kind == "c" or not finite.size:
            return f"<{value.size} values>"
        return f"<{value.size} values in [{float(finite.min()):.6g}, {float(finite.max()):.6g}]>"
    return repr(value)


def delegate_plot(function):
    """A ``plot(**kw)`` method that draws its result with ``foanalysis.plotting.<function>``.

    Parameters
    ----------
    function : str
        ``"module.name"`` inside :mod:`foanalysis.plotting`, e.g. ``"stability.plot_region"``.

    Returns
    -------
    function
        ``plot(self, **kw)``: imports the plotting function, calls it with the result and the
        keywords, and returns what it returns (a ``matplotlib.figure.Figure``).
    """
    module, name = function.rsplit(".", 1)

    def plot(self, **kw):
        draw = getattr(importlib.import_module(f"foanalysis.plotting.{module}"), name)
        return draw(self, **kw)

    plot.__doc__ = (f"Draw this result with :func:`foanalysis.plotting.{function}`.\n\n"
                    f"Parameters\n----------\n**kw\n    Passed on to ``{name}`` (``ax=`` or ``fig=`` and its options).\n\n"
                    "Returns\n-------\nmatplotlib.figure.Figure\n")
    return plot


class DictAccess:
    """Deprecated dict-style access to a result object's ``as_dict()`` keys.

    A class mixing this in defines ``as_dict()``; ``obj[key]``, ``obj.get(key, default)``,
    ``key in obj``, ``obj.keys()`` and ``obj.items()`` answer from it and emit a
    ``DeprecationWarning`` that names the attribute to use instead.

    Examples
    --------
    >>> import warnings
    >>> from foanalysis.paper.regions import s_domain_bounds
    >>> b = s_domain_bounds(0.3, 0.004, 1.0, 44.0)
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore", DeprecationWarning)
    ...     b["tustin"] == b.tustin
    True
    """

    __slots__ = ()

    def _warn(self, what, instead):
        warnings.warn(f"{type(self).__name__} is a result object, not a dict: {what} is deprecated; use "
                      f"{instead}", DeprecationWarning, stacklevel=3)

    def __getitem__(self, key):
        self._warn(f"result[{key!r}]", f"result.{key}")
        return self.as_dict()[key]

    def get(self, key, default=None):
        """``as_dict().get(key, default)`` (deprecated: use the attribute).

        Parameters
        ----------
        key : str
            A key of ``as_dict()``.
        default : object
            Returned when the key is missing.
        """
        self._warn(f"result.get({key!r})", f"result.{key}")
        return self.as_dict().get(key, default)

    def __contains__(self, key):
        self._warn(f"{key!r} in result", "result.as_dict()")
        return key in self.as_dict()

    def keys(self):
        """``as_dict().keys()`` (deprecated)."""
        self._warn("result.keys()", "result.as_dict().keys()")
        return self.as_dict().keys()

    def items(self):
        """``as_dict().items()`` (deprecated)."""
        self._warn("result.items()", "result.as_dict().items()")
        return self.as_dict().items()

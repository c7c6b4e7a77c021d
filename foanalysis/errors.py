"""Exception and warning types of foanalysis, and the validators that raise them.

Every bad value raises an error that names the parameter, the value and the allowed
range, so that the CLI can print it as one line (exit code 2).  Legal but unstable
settings emit :class:`StabilityWarning` and still run.  A failed internal check raises
:class:`ConsistencyError` (a bug: the CLI shows its traceback).

The validators of foanalysis live here: scalars (``check_real``, ``check_positive``,
``check_range``, ``check_int``, ``check_fraction``), arrays (``check_array``), pairs and ordered
ranges (``check_pair``) and parameter batches (``check_batch``, ``broadcast_shape``,
``broadcast_batches``), so a scalar and an array with the same bad element get the same message.
Other modules compose them into checks of their own domain (``systems.frequency.check_omega``,
``approx.oustaloup.check_band``, ``limits``' budgets) and test membership of a set of names
(controllers, realisations, options) where they are defined.
"""
import math
import numbers

__all__ = [
    "FOAnalysisError",
    "ParameterError",
    "ParseError",
    "ConsistencyError",
    "StabilityWarning",
    "AccuracyWarning",
    "require",
    "check_real",
    "check_positive",
    "check_range",
    "check_int",
    "check_fraction",
    "check_real_array",
    "check_array",
    "check_pair",
    "interval_text",
    "check_batch",
    "broadcast_shape",
    "broadcast_batches",
]


class FOAnalysisError(Exception):
    """Base class of every error foanalysis raises on purpose."""


class ParameterError(FOAnalysisError, ValueError):
    """A parameter is outside its allowed range, or is NaN or infinite."""


class ParseError(FOAnalysisError, ValueError):
    """A text input (an FO polynomial, a list of numbers) cannot be parsed."""


class ConsistencyError(RuntimeError):
    """An internal check failed: a derived identity or a stored value does not hold.

    A bug (or a broken dependency), never the user's input, so it is not a
    :class:`FOAnalysisError`: the CLI shows its traceback and exits with code 1.
    """


class StabilityWarning(UserWarning):
    """A legal setting that the analysis predicts to be unstable."""


class AccuracyWarning(UserWarning):
    """A result whose own error estimate exceeds the tolerance it was asked for (it is still returned, flagged)."""


def require(condition, what):
    """Raise :class:`ConsistencyError` saying ``what`` failed unless ``condition`` holds.

    The runtime checks of the derivation use this instead of ``assert``, which ``python -O``
    strips.

    Parameters
    ----------
    condition : bool
        The check.
    what : str
        What was checked (the identity or value), for the message.

    Raises
    ------
    ConsistencyError
        If ``condition`` is false.

    Examples
    --------
    >>> require(1 + 1 == 2, "arithmetic")
    >>> require(False, "eq. 0: 1 = 2")
    Traceback (most recent call last):
    ...
    foanalysis.errors.ConsistencyError: internal check failed: eq. 0: 1 = 2
    """
    if not condition:
        raise ConsistencyError(f"internal check failed: {what}")


def check_real(name, value):
    """Return ``value`` as a finite float, or raise :class:`ParameterError`.

    Parameters
    ----------
    name : str
        Parameter name used in the message.
    value : object
        Value to check.

    Raises
    ------
    ParameterError
        If ``value`` is not a real number or is NaN/inf.
    """
    if isinstance(value, (bool, str, bytes, complex)) or (
            not isinstance(value, numbers.Real) and isinstance(value, numbers.Complex)):
        # a string is not silently read as a number, a complex not silently cut to its real part
        raise ParameterError(f"{name} must be a real number, got {value!r} ({type(value).__name__})")
    if not isinstance(value, numbers.Real):
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise ParameterError(f"{name} must be a real number, got {value!r}") from None
    value = float(value)
    if not math.isfinite(value):
        raise ParameterError(f"{name} must be finite, got {value}")
    return value


def check_positive(name, value, allow_zero=False):
    """Return ``value`` as a float if it is > 0 (or >= 0 with ``allow_zero``).

    Parameters
    ----------
    name : str
        The parameter's name, used in the error message.
    value : object
        The value to check.
    allow_zero : bool
        Accept 0 as well.
    """
    return check_range(name, value, 0, None, lo_open=not allow_zero)


def interval_text(lo, hi, lo_open=True, hi_open=True):
    """``(lo, hi]``-style text of an interval, as the messages write it; ``None`` is an open infinite end.

    Parameters
    ----------
    lo, hi : float or None
        The ends.
    lo_open, hi_open : bool
        Whether each end is excluded.

    Returns
    -------
    str

    Examples
    --------
    >>> interval_text(0, None, lo_open=False), interval_text(1, 2, hi_open=False)
    ('[0, inf)', '(1, 2]')
    """
    left = "(-inf" if lo is None else f"{'(' if lo_open else '['}{lo:g}"
    right = "inf)" if hi is None else f"{hi:g}{')' if hi_open else ']'}"
    return f"{left}, {right}"


def _inside(value, lo, hi, lo_open, hi_open):
    """Elementwise: is ``value`` (float or ndarray) inside the interval?"""
    ok = True
    if lo is not None:
        ok = (value > lo) if lo_open else (value >= lo)
    if hi is not None:
        ok = ok & ((value < hi) if hi_open else (value <= hi))
    return ok


def check_range(name, value, lo, hi, lo_open=True, hi_open=True, why=""):
    """Return ``value`` as a float if it lies in the interval (lo, hi).

    ``lo_open``/``hi_open`` choose open or closed ends (``None`` is an open infinite end);
    ``why`` is appended to the message (for example ``"for the FO impedance"``).

    Parameters
    ----------
    name : str
        The parameter's name, used in the error message.
    value : object
        The value to check.
    lo, hi : float or None
        The interval's ends (``None``: an open infinite end).
    lo_open, hi_open : bool
        Open (default) or closed ends.
    why : str
        Appended to the message, e.g. ``"for the FO impedance"``.
    """
    value = check_real(name, value)
    if not _inside(value, lo, hi, lo_open, hi_open):
        suffix = f" {why}" if why else ""
        raise ParameterError(f"{name} must be in {interval_text(lo, hi, lo_open, hi_open)}{suffix}, got {value:g}")
    return value


def check_int(name, value, lo=None, hi=None):
    """Return ``value`` as an int in [lo, hi], or raise :class:`ParameterError`.

    Parameters
    ----------
    name : str
        The parameter's name, used in the error message.
    value : object
        The value to check.
    lo, hi : int, optional
        Inclusive bounds (None: unbounded).
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        if isinstance(value, numbers.Real) and float(value).is_integer():
            value = int(value)
        else:
            raise ParameterError(f"{name} must be an integer, got {value!r}")
    value = int(value)
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        lo_s = "-inf" if lo is None else str(lo)
        hi_s = "inf" if hi is None else str(hi)
        raise ParameterError(f"{name} must be an integer in [{lo_s}, {hi_s}], got {value}")
    return value


def check_fraction(name, value, lo=None, hi=None):
    """Return a finite real number as an exact :class:`~fractions.Fraction`, optionally in ``[lo, hi]``.

    Strings, ``Fraction`` and ``int`` are taken exactly; a float by its shortest decimal text
    (``repr``), i.e. as the user typed it (``1.798 -> 899/500``), not by its binary expansion.
    For the exact orders and delays of FO systems.

    Parameters
    ----------
    name : str
        Parameter name used in the message.
    value : float, int, str or Fraction
        The number.
    lo, hi : Fraction or float, optional
        Closed bounds.

    Returns
    -------
    fractions.Fraction

    Raises
    ------
    ParameterError
        If ``value`` is not a finite real number, or lies outside ``[lo, hi]``.

    Examples
    --------
    >>> check_fraction("order", 1.798), check_fraction("delay", "0.3")
    (Fraction(899, 500), Fraction(3, 10))
    """
    from fractions import Fraction

    if isinstance(value, bool):
        raise ParameterError(f"{name} must be a real number, got {value!r}")
    if isinstance(value, numbers.Real) and not isinstance(value, (Fraction, numbers.Integral)):
        value = repr(check_real(name, value))  # "finite" said here, the shortest text kept
    try:
        frac = Fraction(value.strip() if isinstance(value, str) else value)
    except (TypeError, ValueError, ZeroDivisionError):
        raise ParameterError(f"{name} must be a finite real number, got {value!r}") from None
    if (lo is not None and frac < lo) or (hi is not None and frac > hi):
        bounds = (None if b is None else float(b) for b in (lo, hi))
        raise ParameterError(f"{name} must be in {interval_text(*bounds, False, False)}, got {float(frac):g}")
    return frac


def check_pair(name, value, ordered=False, message=None):
    """Return the two items of a pair such as a band ``(wb, wh)`` or a range ``(lo, hi)``.

    Without ``ordered`` only the shape is checked (each caller checks the two numbers' ranges with
    its own message).  With ``ordered`` both must be finite real numbers with ``lo < hi``: the one
    check of an ordered pair, worded by ``message`` (a template with ``{name}``, ``{lo}``, ``{hi}``;
    default ``"{name} must have lo < hi, got ({lo:g}, {hi:g})"``).

    Parameters
    ----------
    name : str
        Parameter name used in the message.
    value : sequence
        The pair.
    ordered : bool
        Also require two finite real numbers ``lo < hi`` (returned as floats).
    message : str, optional
        The wording of the ``lo < hi`` failure (a :meth:`str.format` template).

    Returns
    -------
    tuple
        ``(value[0], value[1])``: unconverted, or as floats with ``ordered``.

    Raises
    ------
    ParameterError
        If ``value`` is not a sequence of exactly two items (a string is not), or, with
        ``ordered``, an item is not a finite real number or ``lo >= hi``.

    Examples
    --------
    >>> check_pair("band", [1e-3, 1e3])
    (0.001, 1000.0)
    >>> check_pair("x range", (0.3, 0.1), ordered=True)
    Traceback (most recent call last):
    ...
    foanalysis.errors.ParameterError: x range must have lo < hi, got (0.3, 0.1)
    """
    if isinstance(value, (str, bytes, dict)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ParameterError(f"{name} must be two numbers (lo, hi), got {value!r}")
    if not ordered:
        return value[0], value[1]
    lo, hi = check_real(name, value[0]), check_real(name, value[1])
    if not lo < hi:
        raise ParameterError((message or "{name} must have lo < hi, got ({lo:g}, {hi:g})").format(name=name, lo=lo,
                                                                                                  hi=hi))
    return lo, hi


def check_real_array(name, value, ndim=None):
    """Return ``value`` as a finite real float ndarray, or raise :class:`ParameterError`.

    Complex values with a non-zero imaginary part (it would be silently dropped), strings,
    booleans, objects and NaN/inf are refused, naming ``name``.  Same as :func:`check_array`
    without a range.

    Parameters
    ----------
    name : str
        The parameter's name, used in the error message.
    value : array_like
        The values to check.
    ndim : int, optional
        Required number of dimensions.
    """
    return check_array(name, value, ndim=ndim)


def check_array(name, value, lo=None, hi=None, lo_open=True, hi_open=True, why="", ndim=None):
    """Return a scalar or array ``value`` as a finite real float ndarray inside an interval.

    The array counterpart of :func:`check_real` and :func:`check_range`: every element must
    be finite and inside ``lo``/``hi`` (``None`` for no bound; ``lo_open``/``hi_open`` and
    ``why`` as in :func:`check_range`).  The message names the first bad element, so a
    scalar and an array with that element in it read the same.

    Parameters
    ----------
    name : str
        Parameter name used in the message.
    value : float or array_like
        Value to check (a scalar gives a 0-d array).
    lo, hi : float or None
        Interval ends; ``None`` is an open infinite end.
    lo_open, hi_open : bool
        Whether each end is excluded.
    why : str
        Appended to the range in the message.
    ndim : int, optional
        Required number of dimensions.

    Returns
    -------
    numpy.ndarray
        The values as floats; a float array given is returned itself, not copied (grids
        can be large), so callers do not write into it.

    Raises
    ------
    ParameterError
        If ``value`` is not made of real numbers (strings, booleans, objects, complex
        numbers with a non-zero imaginary part), has the wrong ``ndim``, or an element is
        NaN/inf or outside the interval.

    Examples
    --------
    >>> check_array("T", [0.004, 0.01], lo=0).tolist()
    [0.004, 0.01]
    >>> check_array("beta", [0.3, 1.2], 0, 1)
    Traceback (most recent call last):
    ...
    foanalysis.errors.ParameterError: beta must be in (0, 1), got 1.2
    """
    import numpy as np

    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):  # ragged nesting
        raise ParameterError(f"{name} must be an array of real numbers, got {value!r}") from None
    what = "a real number" if arr.ndim == 0 else "an array of real numbers"
    if arr.dtype.kind == "c":
        if np.any(arr.imag != 0):
            raise ParameterError(f"{name} must be real numbers, got complex values "
                                 f"(e.g. {complex(arr[arr.imag != 0].ravel()[0])})")
        arr = arr.real
    if arr.dtype.kind not in "iuf":
        shown = arr.ravel()[0] if arr.size else value
        shown = shown.item() if isinstance(shown, np.generic) else shown  # repr as typed: 'a', not np.str_('a')
        raise ParameterError(f"{name} must be {what}, got {shown!r} ({arr.dtype})")
    arr = arr.astype(float, copy=False)
    if ndim is not None and arr.ndim != ndim:
        raise ParameterError(f"{name} must be a {ndim}-D array, got shape {arr.shape}")
    bad = ~np.isfinite(arr)
    if lo is not None or hi is not None:
        bad |= ~_inside(arr, lo, hi, lo_open, hi_open)
    if np.any(bad):
        # the scalar validators word the message, so it is the same for a scalar and an array
        check_range(name, float(arr[bad].flat[0]), lo, hi, lo_open, hi_open, why)
    return arr


def check_batch(name, value, lo=None, hi=None, lo_open=True, hi_open=True, why=""):
    """A parameter batch: a number or a non-empty list of numbers as a 1-D float array.

    Checked as by :func:`check_array`; a scalar becomes a batch of one.  Combine several
    batches with :func:`broadcast_batches`.

    Parameters
    ----------
    name : str
        Parameter name used in the message.
    value : float or array_like
        The batch.
    lo, hi, lo_open, hi_open, why
        The interval, as in :func:`check_array`.

    Returns
    -------
    numpy.ndarray
        1-D float array.

    Raises
    ------
    ParameterError
        If the batch is empty or an element is bad (see :func:`check_array`).

    Examples
    --------
    >>> check_batch("sigma", 0.05, lo=0, lo_open=False).tolist()
    [0.05]
    """
    import numpy as np

    arr = np.atleast_1d(check_array(name, value, lo, hi, lo_open, hi_open, why)).ravel()
    if arr.size == 0:
        raise ParameterError(f"{name} must be a number or a non-empty list of numbers, got {value!r}")
    return arr


def broadcast_shape(**arrays):
    """The shape that named arrays broadcast to; the error names them and their shapes.

    Parameters
    ----------
    **arrays : array_like
        The arrays (already checked), by parameter name.

    Returns
    -------
    tuple of int

    Raises
    ------
    ParameterError
        If the shapes cannot be broadcast together.

    Examples
    --------
    >>> broadcast_shape(sigma=[0.01, 0.05], beta=0.3)
    (2,)
    >>> broadcast_shape(sigma=[0.01, 0.05], beta=[0.2, 0.3, 0.4])
    Traceback (most recent call last):
    ...
    foanalysis.errors.ParameterError: sigma, beta must have shapes that broadcast together, got sigma (2,), beta (3,)
    """
    import numpy as np

    shapes = {n: np.shape(a) for n, a in arrays.items()}
    try:
        return np.broadcast_shapes(*shapes.values())
    except ValueError:
        arrays_only = {n: sh for n, sh in shapes.items() if any(d != 1 for d in sh)}  # size 1 fits any shape
        listed = ", ".join(f"{n} {sh}" for n, sh in arrays_only.items())
        raise ParameterError(f"{', '.join(arrays_only)} must have shapes that broadcast together, "
                             f"got {listed}") from None


def broadcast_batches(**arrays):
    """Broadcast named, already checked arrays to one shape (see :func:`broadcast_shape`).

    Parameters
    ----------
    **arrays : array_like
        The arrays, by parameter name.

    Returns
    -------
    list of numpy.ndarray
        The broadcast arrays (writable float copies), in the order given; a
        :class:`ParameterError` if their shapes do not broadcast.

    Examples
    --------
    >>> [a.tolist() for a in broadcast_batches(sigma=[0.01, 0.05], alpha=[1.3])]
    [[0.01, 0.05], [1.3, 1.3]]
    """
    import numpy as np

    shape = broadcast_shape(**arrays)
    return [np.broadcast_to(np.asarray(a, dtype=float), shape).copy() for a in arrays.values()]

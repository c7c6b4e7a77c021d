"""Exception and warning types of foanalysis, and the validators that raise them.

Every bad value raises an error that names the parameter, the value and the allowed
range, so that the CLI can print it as one line (exit code 2).  Legal but unstable
settings emit :class:`StabilityWarning` and still run.
"""
import math
import numbers

__all__ = [
    "FOAnalysisError",
    "ParameterError",
    "ParseError",
    "StabilityWarning",
    "check_real",
    "check_positive",
    "check_range",
    "check_int",
    "check_real_array",
]


class FOAnalysisError(Exception):
    """Base class of every error foanalysis raises on purpose."""


class ParameterError(FOAnalysisError, ValueError):
    """A parameter is outside its allowed range, or is NaN or infinite."""


class ParseError(FOAnalysisError, ValueError):
    """A text input (an FO polynomial, a list of numbers) cannot be parsed."""


class StabilityWarning(UserWarning):
    """A legal setting that the analysis predicts to be unstable."""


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
    value = check_real(name, value)
    if value < 0 or (value == 0 and not allow_zero):
        rng = "[0, inf)" if allow_zero else "(0, inf)"
        raise ParameterError(f"{name} must be in {rng}, got {value:g}")
    return value


def check_range(name, value, lo, hi, lo_open=True, hi_open=True, why=""):
    """Return ``value`` as a float if it lies in the interval (lo, hi).

    ``lo_open``/``hi_open`` choose open or closed ends; ``why`` is appended to the
    message (for example ``"for the FO impedance"``).

    Parameters
    ----------
    name : str
        The parameter's name, used in the error message.
    value : object
        The value to check.
    lo, hi : float
        The interval's ends.
    lo_open, hi_open : bool
        Open (default) or closed ends.
    why : str
        Appended to the message, e.g. ``"for the FO impedance"``.
    """
    value = check_real(name, value)
    bad_lo = value <= lo if lo_open else value < lo
    bad_hi = value >= hi if hi_open else value > hi
    if bad_lo or bad_hi:
        rng = f"{'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"
        suffix = f" {why}" if why else ""
        raise ParameterError(f"{name} must be in {rng}{suffix}, got {value:g}")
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


def check_real_array(name, value, ndim=None):
    """Return ``value`` as a finite real float ndarray, or raise :class:`ParameterError`.

    Complex values with a non-zero imaginary part (it would be silently dropped), strings,
    booleans, objects and NaN/inf are refused, naming ``name``.

    Parameters
    ----------
    name : str
        The parameter's name, used in the error message.
    value : array_like
        The values to check.
    ndim : int, optional
        Required number of dimensions.
    """
    import numpy as np

    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be an array of real numbers, got {type(value).__name__}") from None
    if arr.dtype.kind == "c":
        if np.any(arr.imag != 0):
            raise ParameterError(f"{name} must be real numbers, got complex values "
                                 f"(e.g. {complex(arr[arr.imag != 0].ravel()[0])})")
        arr = arr.real
    if arr.dtype.kind not in "biuf" or arr.dtype.kind == "b":
        shown = arr.ravel()[0] if arr.size else value
        raise ParameterError(f"{name} must be an array of real numbers, got {shown!r} ({arr.dtype})")
    arr = arr.astype(float)
    if ndim is not None and arr.ndim != ndim:
        raise ParameterError(f"{name} must be a {ndim}-D array, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"{name} must be finite, got {arr[~np.isfinite(arr)][:3].tolist()}")
    return arr

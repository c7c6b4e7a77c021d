"""Time responses of FO transfer functions by the Grunwald-Letnikov scheme.

The FO ODE ``sum_k a_k D^{alpha_k} y = sum_k b_k D^{beta_k} u`` (transfer function
``num(s)/den(s)``, both FO pseudo-polynomials in the syntax of :mod:`foanalysis.systems.fopoly`) with
zero initial conditions (all memory starts at ``t = 0``) is discretised with the
Grunwald-Letnikov operator of eq. 1-2 at every sample ``t_n = n dt``::

    sum_k a_k dt^-alpha_k sum_{i<=n} C_i^{alpha_k} y_{n-i} = sum_k b_k dt^-beta_k sum_{i<=n} C_i^{beta_k} u_{n-i}

i.e. ``A * y = B * u`` (causal convolutions), a lower-triangular Toeplitz system.

Solvers
-------
``method="fast"`` (default)
    ``r = B * u`` by one FFT convolution, then ``A * y = r`` by divide and conquer (halves
    coupled by FFT convolutions, 128-sample blocks solved densely): O(N log^2 N).  Newton
    power-series inversion (O(N log N)) was rejected: numerically unstable for lightly
    damped systems (see :func:`series_inverse`).
``method="recursive"``
    The full-memory recursion ``y_n = (r_n - sum_{i=1}^n A_i y_{n-i}) / A_0``: O(N^2), the
    reference.  The two agree to ~1e-12 (tested to 1e-10).

Accuracy
--------
First order in ``h`` at any fixed ``t > 0`` (measured: observed orders 0.99-1.00 for
alpha = 0.5, 0.8, 1.3, 1.8 against Mittag-Leffler values, ``1/(s^alpha + 1)`` stepping to
``1 - E_alpha(-t^alpha)``).  For a strictly proper system every response reports the exact
``y(0) = 0`` at ``t = 0`` (the scheme's own first value ``B_0/A_0 = O(h^(order gap))`` belongs to the
equation at the jump of the step and is kept inside the recursion, which needs it); for
``alpha < 1`` the first samples after it carry an ``O(h^alpha)`` error, so the max-norm error
over the whole grid is ``O(h^min(alpha, 1))``.

Round-off: both solvers are forward substitutions; their difference is bounded by
``~eps ||A^{-1}||_1``, ~1e-12 for well-damped systems and ~1e-9 for lightly damped ones such
as ``0.8 s^2.2 + 0.5 s^0.9 + 1`` at 5000 samples (the discrete system's conditioning, not the
method).

The step input is the Heaviside step with ``u(0) = 1``.
"""
import math
import warnings
from dataclasses import dataclass

from ..deprecation import renamed_kwargs
from ..errors import (ParameterError, ParseError, StabilityWarning, check_array, check_int, check_positive, check_real,
                      check_real_array)
from ..systems.fopoly import FOPoly, parse_fo_poly
from ..results import brief_repr, delegate_plot

__all__ = ["MAX_SAMPLES", "check_time", "check_time_grid", "FOTimeResponse", "step_response",
           "forced_response", "gl_system_sequence", "gl_derivative", "gl_solve"]

MAX_SAMPLES = 20_000_000
_MAX_SAMPLES = MAX_SAMPLES  # the name other modules used before it was public
_METHODS = ("fast", "recursive")


@dataclass
class FOTimeResponse:
    """Result of :func:`step_response` / :func:`forced_response`; unpacks as ``t, y``.

    Attributes
    ----------
    t, y, u : ndarray
        Time (s), output and input samples, ``t_n = n dt``.
    num, den : FOPoly
    dt : float
    method : str
    overflow_at : float or None
        Time (s) from which ``y`` left double precision (NaN there), or None.
    error_estimate : ndarray or None
        Step-doubling estimate ``|y_dt - y_2dt|`` (None after an overflow or on fewer than 5 samples).
    tol : float or None
        Relative tolerance it was judged against.
    within_tol : bool or None
        ``max(error_estimate) <= tol * max|y|`` (False warns).
    """

    t: object
    y: object
    u: object
    num: FOPoly
    den: FOPoly
    dt: float
    method: str
    overflow_at: float = None  # time (s) from which y left double precision (NaN there), or None
    error_estimate: object = None
    tol: object = None
    within_tol: object = None

    __repr__ = brief_repr  # sizes and ranges, not every sample (issue 28)

    def __iter__(self):
        # python-control's TimeResponseData habit: ``t, y = step_response(...)``.
        yield self.t
        yield self.y

    def as_dict(self):
        import numpy as np

        return {"t": self.t, "y": self.y, "num": str(self.num), "den": str(self.den),
                "dt": self.dt, "method": self.method,
                "scheme": "Grunwald-Letnikov, full memory, first order in dt",
                "overflow_at": self.overflow_at,
                "error_estimate": None if self.error_estimate is None else float(np.max(self.error_estimate)),
                "tol": self.tol, "within_tol": self.within_tol}

    plot = delegate_plot("systems.plot_time_response")


@renamed_kwargs(h="dt")
def gl_system_sequence(poly, n, dt):
    """The GL convolution sequence ``sum_k a_k dt^-alpha_k C^{alpha_k}_i``, i < n, of a pseudo-polynomial.

    Paper: eq. 1, eq. 2

    Parameters
    ----------
    poly : str or FOPoly
    n : int
        Length.
    dt : float
        Step, > 0 (``h``: deprecated keyword).

    Returns
    -------
    ndarray, shape (n,)
    """
    import numpy as np

    from .weights import system_sequence

    p = parse_fo_poly(poly)
    with np.errstate(over="ignore", invalid="ignore"):
        seq = system_sequence([(c, float(o)) for o, c in p.terms], n, dt, "gl")[0]
    if not np.all(np.isfinite(seq)):
        o, c = p.terms[0] if dt < 1 else p.terms[-1]  # dt^-order overflows at the highest (lowest) order
        raise ParameterError(f"dt = {dt:g} with the term {c:g} s^{float(o):g} of {p} makes {c:g} dt^-{float(o):g} "
                             "overflow double precision; choose another dt or lower orders")
    return seq


def check_time(t_end, dt):
    """Validate a time grid ``0, dt, ..., t_end`` and return ``(t_end, dt, n)`` with ``n`` steps.

    Parameters
    ----------
    t_end : float
        Final time in s, > 0.
    dt : float
        Step in s, in (0, t_end]; ``t_end / dt`` must be an integer (to 1e-9).
    """
    t_end = check_positive("t_end", t_end)
    dt = check_positive("dt", dt)
    if dt > t_end:
        raise ParameterError(f"dt must be in (0, t_end] = (0, {t_end:g}], got {dt:g}")
    steps = t_end / dt
    n = round(steps)
    if abs(steps - n) > 1e-9 * max(1.0, steps):
        raise ParameterError(f"t_end/dt must be an integer number of steps, got t_end/dt = {steps:.12g}")
    if n + 1 > _MAX_SAMPLES:
        raise ParameterError(f"t_end/dt + 1 must be at most {_MAX_SAMPLES} samples, got {n + 1}")
    from ..limits import check_cost

    # measured: ~100 bytes and ~2 us per sample for the fast solver (sequences, FFT buffers, result)
    check_cost(f"t_end = {t_end:g} s at dt = {dt:g} s ({n + 1:.3g} samples)", nbytes=100.0 * (n + 1),
               seconds=2e-6 * (n + 1), hint="shorten t_end or lengthen dt")
    return t_end, dt, n


def _check_system(num, den):
    for name, value in (("num", num), ("den", den)):
        if not isinstance(value, (str, FOPoly, list, tuple)):
            raise ParseError(f"{name} must be an FO polynomial: a string such as \"1\" or \"s^1.3 + 1\", an FOPoly, "
                             f"or (order, coefficient) pairs, got {type(value).__name__} {value!r}")
    try:
        nump = parse_fo_poly(num)
    except (ParameterError, ParseError) as exc:  # say which of the two it is
        raise type(exc)(f"num: {exc}") from None
    try:
        denp = parse_fo_poly(den)
    except (ParameterError, ParseError) as exc:
        raise type(exc)(f"den: {exc}") from None
    if nump.degree > denp.degree:
        raise ParameterError(
            f"num/den must be proper: highest order of num ({float(nump.degree):g}) must be <= "
            f"that of den ({float(denp.degree):g})")
    return nump, denp


def _warn_if_unstable(denp):
    from ..systems.stability import argument_principle_test

    ap = argument_principle_test(denp)
    if not ap.stable:
        if ap.n_unstable is None:
            where = "a zero on the imaginary axis"
        else:
            where = f"{ap.n_unstable} zero(s) with Re s >= 0"
            if ap.zero_at_origin:
                where += " (one at the branch point s = 0)"
        warnings.warn(f"den = {denp} has {where} (argument principle): the response does not "
                      "settle", StabilityWarning, stacklevel=3)


def check_method_cost(method, n):
    """Refuse the O(N^2) 'recursive' method on more samples than the time budget allows."""
    if method == "recursive":
        from ..limits import check_cost

        # O(N^2): one dot product of length k per sample (measured ~1 ns per term)
        check_cost(f"method 'recursive' on {n} samples", seconds=1e-9 * n * n / 2.0,
                   hint="use method 'fast' (O(N log^2 N), same result to ~1e-12)")


def gl_solve(nump, denp, u, dt, method="fast"):
    """Samples ``y_0 .. y_N`` of ``nump/denp`` driven by ``u_0 .. u_N`` by the GL scheme (zero ICs).

    The kernel behind every Grunwald-Letnikov response (:func:`foanalysis.time.responses.system_response`
    and the old :func:`step_response`/:func:`forced_response`).

    Paper: eq. 1, eq. 2

    Parameters
    ----------
    nump, denp : FOPoly
        Numerator and denominator, ``denp`` of the higher order.
    u : ndarray, shape (N + 1,)
        Input samples.
    dt : float
        Step, > 0.
    method : {"fast", "recursive"}
        O(N log^2 N) Toeplitz solve or the O(N^2) recursion.
    """
    from .sections import realise, solve_realisation

    if method not in _METHODS:
        raise ParameterError(f"method must be one of {', '.join(_METHODS)}, got {method!r}")
    n = u.size
    check_method_cost(method, n)
    # the cascade of low-order sections in s^q, not the expanded denominator (foanalysis.time.sections)
    y = solve_realisation(realise(nump, denp, dt=dt, scheme="gl"), u, dt, "gl", method)
    if nump.degree < denp.degree:
        # Strictly proper: the exact response starts at y(0) = 0 (zero initial conditions, a
        # bounded input, no direct feed-through).  The scheme's own first value B_0 u_0/A_0 =
        # O(h^(order gap)) is its equation at t_0, where the input jumps from 0 to u_0; it stays the
        # start of the recursion (dropping it there costs O(1) accuracy later: measured 0.02 at
        # dt = 1e-3 for s^0.5/(s^1.5 + 1)), and the reported sample at t = 0 is the exact 0.
        y = y.copy()
        y[0] = 0.0
    return y


def check_time_grid(t, u):
    """Times and input samples of a time-stepped response, as float arrays.

    Parameters
    ----------
    t : array_like
        Times in s: 1-D, uniformly spaced from 0, 2 to :data:`MAX_SAMPLES` samples.
    u : array_like
        Input samples, finite, with the shape of ``t``.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        ``t`` and ``u``.

    Raises
    ------
    ParameterError
        Naming ``t`` or ``u`` and what is wrong.
    """
    import numpy as np

    t, u = check_array("t", t), check_array("u", u)
    if t.ndim != 1 or t.size < 2:
        raise ParameterError(f"t must be a 1-D array of at least 2 times, got shape {t.shape}")
    if t.size > MAX_SAMPLES:
        raise ParameterError(f"t must have at most {MAX_SAMPLES} samples, got {t.size}")
    if u.shape != t.shape:
        raise ParameterError(f"u must have the shape of t {t.shape}, got {u.shape}")
    dt = float(t[1] - t[0])
    if t[0] != 0.0 or dt <= 0 or np.max(np.abs(np.diff(t) - dt)) > 1e-9 * max(dt, abs(t[-1])):
        raise ParameterError("t must be uniformly spaced, increasing and start at 0")
    return t, u


def forced_response(num, den, t, u, method="fast", tol=None):
    """Response of ``num(s)/den(s)`` to samples ``u`` on a uniform grid ``t`` (zero ICs).

    Parameters
    ----------
    num, den : str or FOPoly
        FO pseudo-polynomials, e.g. ``"1"`` and ``"s^1.3 + 1"``; ``den`` at least as high in
        order as ``num``.
    t : array_like, shape (N,)
        Uniform times starting at 0.
    u : array_like, shape (N,)
        Input samples ``u(t_n)`` (finite).
    method : {"fast", "recursive"}
        O(N log^2 N) Toeplitz solve (default) or the O(N^2) full-memory recursion.
    tol : float, optional
        Relative tolerance the step-doubling error estimate is judged against (default 1e-8; a
        miss warns, :class:`~foanalysis.errors.AccuracyWarning`).

    Returns
    -------
    FOTimeResponse
        Unpacks as ``t, y``.

    Raises
    ------
    ParameterError
        Non-uniform or non-zero-based ``t``, mismatched lengths, non-finite input, an
        improper system, an unknown method.

    Warns
    -----
    StabilityWarning
        If ``den`` has zeros in ``Re s >= 0`` (the run still happens).
    """
    import numpy as np

    from ..systems.fotf import FOTF
    from .responses import stepped_response

    nump, denp = _check_system(num, den)
    t, u = check_time_grid(t, u)
    dt = float(t[1] - t[0])
    if method not in _METHODS:
        raise ParameterError(f"method must be one of {', '.join(_METHODS)}, got {method!r}")
    # a thin call into the system object's path; this function keeps its own warnings and its
    # NaN-from-the-overflow result, which callers of the (num, den) form have relied on
    g = FOTF.from_quasipolys(nump.quasi, denp.quasi)
    y = stepped_response(g, t, "forced", u, method, checked=False).y  # first: its errors come before any warning
    _warn_if_unstable(denp)
    overflow_at = None
    bad = ~np.isfinite(y) | (np.abs(y) > 1e300)
    if bad.any():
        # an unstable response grows past double precision: say where, and keep NaN from there
        # (never a mixture of inf, nan and huge numbers)
        first = int(np.argmax(bad))
        y = y.copy()
        y[first:] = np.nan
        overflow_at = float(t[first])
        warnings.warn(f"the response of ({nump}) / ({denp}) overflows double precision at t = {overflow_at:g} s "
                      "(unstable); its samples from there are NaN (null in JSON)", StabilityWarning, stacklevel=2)
    res = FOTimeResponse(t=t, y=y, u=u, num=nump, den=denp, dt=dt, method=method, overflow_at=overflow_at)
    from .responses import DEFAULT_TOL, judge_accuracy, step_doubling_estimate

    if overflow_at is None:
        res.error_estimate = step_doubling_estimate(g, t, y, u, "forced", method, checked=False)

    judge_accuracy(res, DEFAULT_TOL if tol is None else check_positive("tol", tol), stacklevel=3)
    return res


def step_response(num, den, t_end, dt, method="fast", tol=None):
    """Unit-step response of ``num(s)/den(s)`` by the GL scheme (zero ICs, ``u(t) = 1, t >= 0``).

    Parameters
    ----------
    num, den : str or FOPoly
        FO pseudo-polynomials (``"1"``, ``"s^1.3 + 1"``).
    t_end : float
        Final time, > 0; the grid is ``0, dt, ..., t_end`` (``t_end/dt + 1`` samples).
    dt : float
        Step, ``0 < dt <= t_end``, with ``t_end/dt`` an integer.
    method : {"fast", "recursive"}
    tol : float, optional
        As in :func:`forced_response`.

    Returns
    -------
    FOTimeResponse
        Unpacks as ``t, y``.

    Examples
    --------
    >>> t, y = step_response("1", "s + 1", 1.0, 1e-3)   # ~ 1 - exp(-t), O(dt)
    >>> bool(abs(y[-1] - (1 - math.exp(-1))) < 1e-3)
    True
    """
    import numpy as np

    t_end, dt, n = _check_time(t_end, dt)
    method = str(method)
    # linspace puts t_end exactly at the end; its spacing t_end/n equals dt to 1e-9
    t = np.linspace(0.0, t_end, n + 1)
    return forced_response(num, den, t, np.ones(n + 1), method=method, tol=tol)


_check_time = check_time


@renamed_kwargs(h="dt")
def gl_derivative(y, alpha, dt, memory=None):
    """Grunwald-Letnikov derivative of order ``alpha`` at every sample (eq. 1), lower terminal t_0.

    ``D^alpha y(t_n) ~ dt^-alpha sum_{i=0}^{n} C_i^alpha y(t_{n-i})``, first-order accurate in
    ``dt`` for smooth ``y`` with ``y(t_0) = 0`` (O(dt) in general).  Computed as a linear
    (zero-padded) FFT convolution: O(N log N), no wrap-around.

    Paper: eq. 1, eq. 2

    Parameters
    ----------
    y : array_like, shape (N,)
        Uniformly sampled signal, ``y[0]`` at the lower terminal.
    alpha : float
        Order.
    dt : float
        Sample step, > 0 (``h`` is its deprecated keyword spelling).
    memory : int, optional
        Short-memory window length L (samples): only the last L samples are kept in the sum
        (Podlubny's short-memory principle).  None (default) keeps the full memory.

    Returns
    -------
    ndarray, shape (N,)

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 1, 1001)
    >>> d = gl_derivative(t, 0.5, t[1])   # ~ 2 sqrt(t/pi)
    >>> bool(abs(d[-1] - 2 / np.sqrt(np.pi)) < 1e-3)
    True
    """
    import numpy as np
    from scipy.signal import fftconvolve

    from .weights import gl_weights

    y = check_real_array("y", y)
    if y.ndim != 1 or y.size == 0:
        raise ParameterError(f"y must be a non-empty 1-D array, got shape {y.shape}")
    alpha = check_real("alpha", alpha)
    dt = check_positive("dt", dt)
    n = y.size
    length = n if memory is None else min(n, check_int("memory", memory, lo=1))
    with np.errstate(over="ignore", under="ignore"):
        scale = float(np.float64(dt) ** -alpha)
    if not (np.isfinite(scale) and scale > 0):
        raise ParameterError(f"dt = {dt:g} with alpha = {alpha:g} makes dt^-alpha {'overflow' if scale else 'underflow'} "
                             "double precision; choose a step dt with |alpha log10(dt)| < 300")
    w = gl_weights(alpha, length)
    if n * length < 4096:
        conv = np.convolve(y, w)[:n]
    else:
        conv = fftconvolve(y, w)[:n]
    with np.errstate(over="ignore", invalid="ignore"):
        out = conv * scale
    if not np.all(np.isfinite(out)):
        raise ParameterError(f"dt = {dt:g} with alpha = {alpha:g} makes the GL derivative overflow double precision "
                             f"(|y| up to {np.abs(y).max():g} times dt^-alpha = {scale:g}); choose a larger step dt")
    return out

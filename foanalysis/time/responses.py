"""Time responses of FO systems through the object: step, impulse and forced responses.

The methods: the exact inverse Laplace transform (:mod:`foanalysis.time.exact`), the Grunwald-Letnikov
scheme of :mod:`foanalysis.time.gl` (first order, the paper's) and Lubich's convolution quadrature of
orders 1-3 (:mod:`foanalysis.time.lubich`), the schemes on the sectioned realisation of
:mod:`foanalysis.time.sections` (zero initial conditions).  ``method="auto"`` takes the exact method
where its error estimate meets the tolerance and the third-order scheme otherwise; every result
carries an error estimate (step doubling for the schemes) judged against the tolerance.  A numerator with delays
``sum_L N_L(s) exp(-L s)`` is the superposition of the delay-free responses of ``N_L / D``
shifted by ``L``: exact on the grid when every ``L`` is a whole number of steps, interpolated to the
scheme's order otherwise (stated in ``scheme``; the step-doubling estimate sees it).  A denominator with
delays (a loop closed around a dead time) is stepped by :mod:`foanalysis.time.delayed`, and its
reference is de Hoog's inverse Laplace transform (``method="dehoog"``, also what ``"exact"`` runs there).
"""
import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, check_array
from ..results import brief_repr

__all__ = ["SystemTimeResponse", "system_response", "stepped_response", "step_doubling_estimate",
           "judge_accuracy", "split_feedthrough"]

KINDS = ("step", "impulse", "forced")


@dataclass
class SystemTimeResponse:
    """Time response of an :class:`~foanalysis.systems.FOTF`; unpacks as ``t, y``.

    Attributes
    ----------
    t, y, u : ndarray
        Times (s), output, input samples.
    system : FOTF
    kind : {"step", "impulse", "forced"}
    method : str
    scheme : str
    error_estimate : ndarray or None
        Pointwise error estimate: the contour difference of the "exact" method, the step-doubling
        difference ``|y_dt - y_2dt|`` of the stepping methods (``(2^p - 1)`` times the error of
        ``y_dt`` in its asymptotic range; doubled for the first-order schemes); None where none
        could be formed.
    tol : float or None
        The relative tolerance the response was judged against.
    within_tol : bool or None
        ``max(error_estimate) <= tol * max|y|``; False also warns (:class:`~foanalysis.errors.AccuracyWarning`).
    method_choice : str or None
        Why this method (``method="auto"``), or None when the method was asked for.
    """

    t: np.ndarray
    y: np.ndarray
    u: np.ndarray
    system: object
    kind: str
    method: str
    scheme: str = "Grunwald-Letnikov, full memory, first order in dt"
    error_estimate: object = None
    tol: object = None
    within_tol: object = None
    method_choice: object = None

    __repr__ = brief_repr  # sizes and ranges, not every sample (issue 28)

    def __iter__(self):
        yield self.t
        yield self.y

    @property
    def dt(self):
        return float(self.t[1] - self.t[0]) if self.t.size > 1 else None

    def as_dict(self):
        return {"t": self.t, "y": self.y, "system": str(self.system), "kind": self.kind,
                "dt": self.dt, "method": self.method, "scheme": self.scheme,
                "error_estimate": None if self.error_estimate is None else float(np.max(self.error_estimate)),
                "tol": self.tol, "within_tol": self.within_tol, "method_choice": self.method_choice}

    def plot(self, ax=None):
        """Draw ``y(t)`` (see :func:`foanalysis.plotting.systems.plot_time_response`).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Drawn into; a new Figure is made when omitted.
        """
        from ..plotting.systems import plot_time_response

        return plot_time_response(self, ax=ax)


METHODS = ("auto", "fast", "gl", "recursive", "lubich1", "lubich2", "lubich3", "exact", "dehoog")
# the order p of each stepping scheme (the step-doubling estimate and the refinement use it)
ORDER = {"fast": 1, "gl": 1, "recursive": 1, "lubich1": 1, "lubich2": 2, "lubich3": 3}
DEFAULT_TOL = 1e-8  # relative to max |y|: the default bar of the accuracy warning
_MAX_REFINED_SAMPLES = 4_000_000  # internal grid of a tol-driven refinement
SCHEMES = {
    "fast": "Grunwald-Letnikov, full memory, first order in dt",
    "gl": "Grunwald-Letnikov, full memory, first order in dt",
    "recursive": "Grunwald-Letnikov, full memory, first order in dt (O(N^2) reference recursion)",
    "lubich1": "Lubich convolution quadrature, BDF1 (order 1)",
    "lubich2": "Lubich convolution quadrature, BDF2 with the Jin-Lazarov-Zhou starting correction (order 2)",
    "lubich3": "Lubich convolution quadrature, BDF3 with the Jin-Lazarov-Zhou starting correction (order 3)",
}


def system_response(g, t, kind, u=None, method="auto", ic=None, ic_form="caputo", tol=None):
    """Step, impulse or forced response of ``g`` on the grid ``t`` (see module docstring).

    Parameters
    ----------
    g : FOTF
    t : array_like
        Times from 0, uniform for the time-stepping methods; any times >= 0 for ``"exact"``.
    kind : {"step", "impulse", "forced"}
    u : array_like, optional
        Input samples (``forced``).
    method : {"auto", "fast", "gl", "recursive", "lubich1", "lubich2", "lubich3", "exact"}
        ``auto`` (default): the most accurate method that applies and meets ``tol`` -- ``exact`` for
        step and impulse responses whose error estimate meets it, else ``lubich3`` (then ``gl``),
        the choice stated in ``method_choice``; ``fast``/``gl``: Grunwald-Letnikov (first order,
        the paper's scheme); ``lubich<p>``: convolution quadrature of order p
        (:mod:`foanalysis.time.lubich`); ``exact``: inverse Laplace transform to ~1e-14 with an
        error estimate (:mod:`foanalysis.time.exact`).  Every stepping method runs the
        well-conditioned sectioned realisation of :mod:`foanalysis.time.sections` and carries a
        step-doubling error estimate.
    ic : sequence of float, optional
        Caputo initial conditions ``y(0), y'(0), ...`` of the FO differential equation
        ``D(d/dt) y = N(d/dt) u`` of the stored numerator and denominator (one value per integer
        part of the highest order; zeros when omitted).  Their effect is the impulse response of
        ``P_ic(s) / D(s)``, ``P_ic = sum_k a_k sum_{j < ceil(a_k)} y^{(j)}(0) s^{a_k - 1 - j}``.
    ic_form : {"caputo", "rl"}
        ``"rl"``: ``ic`` holds the Riemann-Liouville initial values ``[D^{a-1-j} y](0+)``,
        ``j = 0 .. ceil(a) - 1``, of the highest-order term ``a_top s^a`` (the lower-order terms'
        fractional integrals then vanish at 0, ``y ~ t^(a-1)``), so
        ``P_ic = a_top sum_j [D^{a-1-j} y](0+) s^j``.  Such responses are singular at ``t = 0`` when
        ``a < ceil(a)``: use ``method="exact"``.
    tol : float, optional
        Relative tolerance, ``max(error_estimate) <= tol * max|y|``.  Given, it also chooses the
        step of a stepping method for step and impulse responses: the step is halved (an internal
        grid, sampled back at ``t``) until the estimate meets it or the grid reaches 4e6 samples.
        Omitted, responses are judged against 1e-8 and the step is the grid's.

    Returns
    -------
    SystemTimeResponse
        With ``error_estimate``, ``tol``, ``within_tol`` (False warns) and ``method_choice``.

    Raises
    ------
    ParameterError
        Delays in the denominator, a delay that is not a whole number of steps, an impulse
        response of a system that is not strictly proper, a bad grid/input/method/tol.

    Warns
    -----
    AccuracyWarning
        When the error estimate exceeds the tolerance (the result is returned, flagged).
    """
    if kind not in KINDS:
        raise ParameterError(f"kind must be one of {', '.join(KINDS)}, got {kind!r}")
    if method not in METHODS:
        raise ParameterError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if g.den.has_delay:
        from .delayed import check_retarded

        check_retarded(g)  # a neutral loop is refused with the reason, before any method runs
    if g.relative_degree < 0:
        raise ParameterError(f"{g} is improper (relative degree {float(g.relative_degree):g} < 0): its {kind} "
                             "response holds derivatives of a Dirac impulse")
    from ..errors import check_positive

    target = DEFAULT_TOL if tol is None else check_positive("tol", tol)
    if method == "auto":
        res = _auto(g, t, kind, u, target, refine=tol is not None)
    elif method in ("exact", "dehoog"):
        res = _exact(g, t, kind, u, dehoog=method == "dehoog")
    else:
        res = _estimated(g, t, kind, u, method, target, refine=tol is not None)
    method = res.method  # what the initial conditions' part is computed with
    _warn_delay_beyond(g, res.t)
    if ic_form not in ("caputo", "rl"):
        raise ParameterError(f"ic_form must be 'caputo' or 'rl', got {ic_form!r}")
    if ic is not None:
        h = _ic_system(g, ic, ic_form)
        if h is not None:
            import warnings

            from ..errors import StabilityWarning

            with warnings.catch_warnings():
                # the initial-condition system P_ic/D may carry a pole at 0 from s^(a-1-j) that the
                # response does not have; the system's own stability was judged above
                warnings.simplefilter("ignore", StabilityWarning)
                extra = system_response(h, res.t, "impulse", method=method)
            res.y = res.y + extra.y
            if res.error_estimate is not None and extra.error_estimate is not None:
                res.error_estimate = res.error_estimate + extra.error_estimate
    judge_accuracy(res, target)
    return res


def judge_accuracy(res, tol, stacklevel=4):
    """Set ``res.tol`` and ``res.within_tol``; warn when the estimate exceeds ``tol * max|y|``.

    Parameters
    ----------
    res : SystemTimeResponse or FOTimeResponse
        A response with ``error_estimate`` (None: not judged), ``y``, ``kind``/``method``.
    tol : float
        Relative tolerance.
    stacklevel : int
        Of the :class:`~foanalysis.errors.AccuracyWarning`.
    """
    import warnings

    from ..errors import AccuracyWarning

    res.tol = float(tol)
    if res.error_estimate is None or res.y.size == 0:
        res.within_tol = None
        return
    est = float(np.max(res.error_estimate))
    finite = np.isfinite(res.y)
    scale = float(np.max(np.abs(res.y[finite]))) if finite.any() else math.inf
    res.within_tol = bool(est <= tol * scale) if math.isfinite(scale) else False
    if not res.within_tol:
        hint = ("the inverse Laplace transform cannot resolve the poles of this system well (a cluster of "
                "many poles): use method='lubich3'" if res.method == "exact" else
                "use a smaller dt, a higher-order method or tol= to choose the step")
        what = getattr(res, "system", None) or f"({res.num}) / ({res.den})"
        warnings.warn(f"the {getattr(res, 'kind', 'step')} response of {what} by {res.method} has an error estimate "
                      f"of {est:.2g}, above tol x max|y| = {tol:g} x {scale:.3g}; {hint}", AccuracyWarning,
                      stacklevel=stacklevel)


def _estimated(g, t, kind, u, method, tol, refine=False):
    """A stepping method's response with its step-doubling estimate; with ``refine``, the step halved
    until the estimate meets ``tol`` (step and impulse responses)."""
    res = _with_estimate(g, t, kind, u, method)
    if not refine or kind == "forced":
        return res
    t = res.t
    m = 1
    while (res.error_estimate is not None and not _meets(res, tol)
           and (t.size - 1) * m * 2 + 1 <= _MAX_REFINED_SAMPLES):
        m *= 2
        fine = _with_estimate(g, np.linspace(0.0, float(t[-1]), (t.size - 1) * m + 1), kind, None, method)
        res = SystemTimeResponse(t, fine.y[::m], np.ones(t.size) if kind == "step" else np.zeros(t.size), g, kind,
                                 method, f"{fine.scheme} (internal step dt/{m}, chosen by tol)",
                                 None if fine.error_estimate is None else fine.error_estimate[::m])
    return res


def _meets(res, tol):
    """The estimate meets ``tol * max|y|`` (a response without an estimate does not)."""
    if res.error_estimate is None:
        return False
    return float(np.max(res.error_estimate)) <= tol * float(np.max(np.abs(res.y)))


def _estimate(res):
    """The largest error estimate of a response (inf without one), for choosing between methods."""
    return math.inf if res.error_estimate is None else float(np.max(res.error_estimate))


def _with_estimate(g, t, kind, u, method):
    """:func:`stepped_response` and its :func:`step_doubling_estimate`."""
    res = stepped_response(g, t, kind, u, method)
    res.error_estimate = step_doubling_estimate(g, res.t, res.y, res.u, kind, method)
    return res


def step_doubling_estimate(g, t, y, u, kind, method, checked=True):
    """Error estimate of the stepped samples ``y`` of ``g`` on ``t``: ``|y_dt - y_2dt|``, or the half step.

    ``|y_dt - y_2dt| = (2^p - 1) e_dt`` in the asymptotic range, interpolated between the even
    samples; for ``p = 1`` that is the error itself, with no margin, so twice it (singular responses
    leave that range near t = 0: 3.5x measured).  Where 2 dt cannot hold the system (a delay of an
    odd number of steps, a vanishing coefficient), the half step (Richardson,
    ``e_dt ~ |y_dt - y_dt/2| 2^p/(2^p - 1)``; step and impulse responses only).

    Parameters
    ----------
    g : FOTF
    t, y, u : ndarray
        The grid, the samples and the input of the response.
    kind : {"step", "impulse", "forced"}
    method : str
        The stepping method (:data:`ORDER`).
    checked : bool
        As in :func:`stepped_response` for the extra run.

    Returns
    -------
    ndarray or None
        None on fewer than 5 samples, or where neither grid can hold the system.
    """
    import warnings

    if t.size < 5:
        return None
    p = ORDER[method]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the stability of g was judged on the run itself
            coarse = stepped_response(g, t[::2], kind, u[::2] if kind == "forced" else None, method, checked)
        margin = 2.0 if p == 1 else 1.0
        return margin * np.interp(t, t[::2], np.abs(y[::2] - coarse.y))
    except ParameterError:
        pass
    if kind == "forced":
        return None  # the input between its samples is unknown
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            fine = stepped_response(g, np.linspace(0.0, float(t[-1]), 2 * t.size - 1), kind, None, method, checked)
    except ParameterError:
        return None
    return np.abs(y - fine.y[::2]) * 2.0**p / (2.0**p - 1.0)


def _auto(g, t, kind, u, tol, refine):
    """``method="auto"``: exact where it applies and meets ``tol``, else lubich3, else gl (module docstring)."""
    import warnings

    from ..errors import StabilityWarning

    reasons = []
    exact_res = None
    if kind != "forced":
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", StabilityWarning)  # said once, below
                exact_res = _exact(g, t, kind, u)
            if _meets(exact_res, tol):
                exact_res.method_choice = "auto: exact (the inverse Laplace transform meets tol)"
                _warn_unstable(g, kind)
                return exact_res
            reasons.append(f"exact: error estimate {float(np.max(exact_res.error_estimate)):.2g} above tol")
        except ParameterError as exc:
            reasons.append(f"exact: {exc}")
    else:
        reasons.append("exact: not for an arbitrary input")
    for method in ("lubich3", "fast"):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", StabilityWarning)  # said once, below
                res = _estimated(g, t, kind, u, method, tol, refine)
        except ParameterError as exc:
            reasons.append(f"{method}: {exc}")
            continue
        if exact_res is not None and _estimate(exact_res) <= _estimate(res):
            # neither meets tol: the smaller estimate wins (the exact method's is often pessimistic)
            exact_res.method_choice = (f"auto: exact, whose error estimate {_estimate(exact_res):.2g} is below "
                                       f"{method}'s {_estimate(res):.2g} (neither meets tol)")
            _warn_unstable(g, kind)
            return exact_res
        res.method_choice = f"auto: {method} ({'; '.join(reasons)})"
        _warn_unstable(g, kind)
        return res
    if exact_res is not None:
        exact_res.method_choice = f"auto: exact, the only method that applies ({'; '.join(reasons[1:])})"
        _warn_unstable(g, kind)
        return exact_res
    raise ParameterError(f"no method gives the {kind} response of {g}: " + "; ".join(reasons))


def _warn_delay_beyond(g, t):
    import warnings

    if t.size and float(g.delay) > float(np.max(t)):
        warnings.warn(f"the delay {float(g.delay):g} s of {g} exceeds the last time {float(np.max(t)):g} s: the "
                      "response is zero on the whole grid", UserWarning, stacklevel=4)


def _warn_unstable(g, kind):
    import warnings

    from ..errors import StabilityWarning

    if not g.is_zero and not g.stability().stable:
        warnings.warn(f"{g} is not stable: its {kind} response does not settle", StabilityWarning, stacklevel=5)


def _ic_system(g, ic, form="caputo"):
    """``P_ic(s) / D(s)`` of Caputo or Riemann-Liouville initial conditions (None when all zero)."""
    from ..systems.fotf import FOTF
    from ..systems.quasipoly import QuasiPoly

    try:
        values = [float(v) for v in np.atleast_1d(np.asarray(ic, dtype=float))]
    except (TypeError, ValueError):
        raise ParameterError(f"ic must be a sequence of numbers y(0), y'(0), ..., got {ic!r}") from None
    need = math.ceil(g.den.degree) if g.den.degree > 0 else 0
    if len(values) > max(need, 1) or not all(math.isfinite(v) for v in values):
        raise ParameterError(f"ic must hold at most {max(need, 1)} finite value(s) (y(0), ..., derivatives "
                             f"below the highest order {float(g.den.degree):g}), got {values}")
    terms = []
    if form == "rl":
        top = g.den.terms[0]
        terms = [(j, 0, top[2] * v) for j, v in enumerate(values) if v != 0.0]
    else:
        for a, _, c in g.den.terms:
            for j in range(math.ceil(a)):
                if j < len(values) and values[j] != 0.0:
                    terms.append((a - 1 - j, 0, c * values[j]))
    p = QuasiPoly.from_terms(terms)
    if p.is_zero:
        return None
    return FOTF.from_quasipolys(p, g.den)


def stepped_response(g, t, kind, u=None, method="fast", checked=True):
    """Grunwald-Letnikov or Lubich time stepping of ``g`` on a uniform grid (delays as exact shifts).

    The one time-stepping path: :func:`system_response` (and so ``G.step_response``) and the
    older :func:`foanalysis.time.gl.step_response` / ``forced_response`` of ``(num, den)`` come here.

    Parameters
    ----------
    g : FOTF
        Delay-free denominator, relative degree >= 0 (:func:`system_response` checks both).
    t : array_like
        Uniform times from 0.
    kind : {"step", "impulse", "forced"}
    u : array_like, optional
        Input samples (``forced``).
    method : {"fast", "gl", "recursive", "lubich1", "lubich2", "lubich3"}
    checked : bool
        True: warn if ``g`` is unstable and raise if the response leaves the float range.
        False: neither; the samples are returned as computed (inf/NaN included), for a caller
        that reports both its own way.

    Returns
    -------
    SystemTimeResponse
    """
    from .gl import check_time_grid, gl_solve

    t = check_array("t", t)
    if t.ndim != 1 or t.size < 2:
        raise ParameterError(f"t must be a 1-D array of at least 2 times, got shape {t.shape}")
    dt = float(t[1] - t[0])
    lubich = method.startswith("lubich")
    gl = "fast" if method == "gl" else method
    if kind == "impulse":
        if g.relative_degree <= 0:
            raise ParameterError(f"the impulse response of {g} holds a Dirac impulse (it is not strictly "
                                 "proper): take its step response")
        if lubich:
            if g.relative_degree < 1:
                raise ParameterError(f"the impulse response of {g} is singular at t = 0 (relative degree "
                                     f"{float(g.relative_degree):g} < 1): use method='exact'")
            res = stepped_response(_times_s(g), t, "step", None, method, checked)  # impulse of G = step of s G
            res.system, res.kind, res.u = g, "impulse", np.zeros(t.size)
            return res
        u = np.zeros(t.size)
        u[0] = 1.0 / dt if dt > 0 else 0.0  # discrete unit impulse: GL then converges at first order
    elif kind == "step":
        u = np.ones(t.size)
    elif u is None:
        raise ParameterError("forced_response needs the input samples u")
    y = np.zeros(t.size)
    t, u = check_time_grid(t, u)  # uniform, from 0, finite, bounded: for every method
    if g.is_zero:
        return SystemTimeResponse(t, y, u, g, kind, method, SCHEMES[method])
    scheme = SCHEMES[method]
    if g.den.has_delay:
        from .delayed import delayed_solve, shifted_sequence

        with np.errstate(all="ignore"):
            y = delayed_solve(g, u, dt, "gl" if not lubich else method)
        interpolated = shifted_sequence(g.den.terms + g.num.terms, 2, dt, "gl")[1] if dt > 0 else False
        scheme += ", delays " + ("interpolated (Lagrange, degree p)" if interpolated else "as exact shifts")
        return _finish(g, t, y, u, kind, method, scheme, checked)
    from .delayed import check_delay_resolved, shift_samples, whole_steps

    den = g.den.to_fopoly()
    for L, part in g.num.by_delay().items():
        steps = float(L) / dt if dt > 0 else 0.0
        check_delay_resolved([L], dt)
        if (round(steps) if whole_steps(steps) else math.floor(steps)) >= t.size:
            continue
        if lubich:
            from .lubich import lubich_solve

            # G = G(inf) + G_sp: the feedthrough exactly, convolution quadrature on the strictly
            # proper rest (its starting correction assumes a kernel that decays at infinity)
            direct, rest = split_feedthrough(part, g.den)
            yp = direct * u
            if not rest.is_zero:
                yp[1:] += lubich_solve(rest.to_fopoly(), den, u, dt, int(method[-1]))
        else:
            with np.errstate(all="ignore"):  # an unstable response may overflow: judged below
                yp = gl_solve(part.to_fopoly(), den, u, dt, gl)
        if not whole_steps(steps):
            scheme = SCHEMES[method] + ", delays interpolated (Lagrange, degree p)"
        y += shift_samples(yp, steps, ORDER[method])  # exact, or Lagrange of degree p on y_n .. y_(n-p)
    return _finish(g, t, y, u, kind, method, scheme, checked)


def _finish(g, t, y, u, kind, method, scheme, checked):
    """The stepped result, judged (``checked``): a stability warning, and overflow raised."""
    if not checked:
        return SystemTimeResponse(t, y, u, g, kind, method, scheme)
    _warn_unstable(g, kind)  # after the solve: its errors (dt, cost) come before any warning
    if not np.all(np.isfinite(y)):
        bad = int(np.argmax(~np.isfinite(y)))
        raise ParameterError(f"the {kind} response of {g} overflows on this grid at t = {float(t[bad]):g} s (the "
                             "system is unstable and grows beyond the float range): shorten t")
    return SystemTimeResponse(t, y, u, g, kind, method, scheme)


def _fotf(num, den):
    from ..systems.fotf import FOTF

    return FOTF.from_quasipolys(num, den)


def _times_s(g):
    """``s G(s)``: its step response is the impulse response of ``G``."""
    return _fotf(g.num.shift(order=1), g.den)


def split_feedthrough(num, den):
    """``num/den = c + rest/den`` with ``c = G(inf)`` (0 unless biproper) and ``rest`` of lower order.

    Parameters
    ----------
    num, den : QuasiPoly
        Numerator (delays allowed) and delay-free denominator.

    Returns
    -------
    (float, QuasiPoly)
        ``c`` and ``rest``.
    """
    from ..systems.quasipoly import QuasiPoly

    if num.degree < den.degree:
        return 0.0, num
    top = den.degree
    c = sum(k for a, _, k in num.terms if a == top) / sum(k for a, _, k in den.terms if a == top)
    rest = QuasiPoly.from_terms([(a, L, k) for a, L, k in (num - den * c).terms if a != top])
    return c, rest


EXACT_SCHEME = ("exact: inverse Laplace transform, poles on the principal sheet by Cauchy circles, "
                "the branch cut on Weideman-Trefethen hyperbolas (N = 32 per octave of t)")


DEHOOG_SCHEME = ("dehoog: de Hoog-Knight-Stokes inverse Laplace transform on the Bromwich line (continued "
                 "fraction of degree 32, one period per octave of t)")


def _exact(g, t, kind, u=None, dehoog=False):
    """The reference: the contour method of :mod:`foanalysis.time.exact`, or de Hoog's (delays in den)."""
    from .exact import check_times, exact_response

    if kind == "forced":
        # the free response (u = 0, initial conditions only) is exact; other inputs are convolutions
        zero = u is not None and np.shape(u) == np.shape(t) and not np.any(check_array("u", u))
        if not zero:
            raise ParameterError("method='exact' gives step and impulse responses and the free response (u = 0 "
                                 "with ic=); for an arbitrary input use method='fast' or 'lubich2'/'lubich3'")
        t = check_times(t)
        return SystemTimeResponse(t, np.zeros(t.size), np.zeros(t.size), g, kind, "exact", EXACT_SCHEME,
                                  np.zeros(t.size))
    if dehoog or g.den.has_delay:
        from .delayed import dehoog_response

        y, err = dehoog_response(g, t, kind)
        name, scheme = ("dehoog", DEHOOG_SCHEME)
    else:
        y, err = exact_response(g, t, kind)
        name, scheme = ("exact", EXACT_SCHEME)
    t = np.asarray(t, dtype=float)
    _warn_unstable(g, kind)
    u = np.ones(t.size) if kind == "step" else np.zeros(t.size)
    return SystemTimeResponse(t, y, u, g, kind, name, scheme, err)

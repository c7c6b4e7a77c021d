"""Exact FO admittance against its approximations on one frequency grid, with error figures.

All responses are of the admittance ``Y = 1/Z`` (eq. 6), frequencies in rad/s.  The phase error
is ``arg(Y_approx / Y_exact)`` in degrees (wrap-free), the magnitude error
``20 log10 |Y_approx / Y_exact|`` in dB.

Model names are those of :mod:`foanalysis.paper.impedance` (``beta_mapped_admittance``,
``eq10_admittance``) and of the simulator's realisations: ``beta_mapped`` (eq. 9) and ``eq10``.
The old key ``eq10_implied`` still answers (DeprecationWarning) and ``as_dict`` (the JSON of
``foanalysis bode``) carries it beside ``eq10``, as a deprecated key.
"""
from dataclasses import dataclass, field

import numpy as np

from ..deprecation import MODEL_ALIASES, AliasDict, with_old_keys
from ..errors import ParameterError, check_int, check_pair, check_positive, check_range
from ..approx.oustaloup import DEFAULT_BAND, DEFAULT_ORDER
from ..limits import MAX_GRID_POINTS
from .params import ImpedanceParams
from ..systems.frequency import OMEGA_RANGE, check_omega
from ..results import DictAccess, delegate_plot

__all__ = ["MODELS", "ModelResponse", "BodeComparison", "ErrorAtlas", "frequency_grid", "compare_bode", "error_atlas"]

MODELS = ("exact", "oustaloup", "refined_oustaloup", "beta_mapped", "eq10")


@dataclass
class ModelResponse:
    """One model on the grid: complex response, magnitude (dB), phase (deg), errors against exact.

    Attributes
    ----------
    name : str
        One of :data:`MODELS`.
    response : ndarray of complex
        The admittance on the grid.
    mag_db, phase_deg : ndarray
        ``20 log10 |Y|`` and the phase in degrees.
    mag_err_db, phase_err_deg : ndarray
        ``20 log10 |Y / Y_exact|`` and ``arg(Y / Y_exact)`` in degrees.
    """

    name: str
    response: np.ndarray
    mag_db: np.ndarray
    phase_deg: np.ndarray
    mag_err_db: np.ndarray
    phase_err_deg: np.ndarray


@dataclass
class BodeComparison:
    """Result of :func:`compare_bode`.

    Attributes
    ----------
    params : ImpedanceParams
    omega : ndarray
        The grid, in the user's order.
    band : (float, float)
        Oustaloup band ``(wb, wh)``.
    order : int
        Oustaloup order N.
    error_band : (float, float)
        Frequencies over which max/RMS errors are taken (default: the whole grid).
    models : dict of ModelResponse
        Keyed by :data:`MODELS` (``models["eq10_implied"]``: deprecated, warns).
    notes : list of str
        Models left out and why.
    tol_db, tol_deg : float
        Magnitude and phase tolerances of :meth:`within_tolerance`.
    """

    params: ImpedanceParams
    omega: np.ndarray
    band: tuple
    order: int
    error_band: tuple
    tol_db: float
    tol_deg: float
    models: dict = field(default_factory=lambda: AliasDict(aliases=MODEL_ALIASES))
    notes: list = field(default_factory=list)

    def _mask(self):
        lo, hi = self.error_band
        return (self.omega >= lo) & (self.omega <= hi)

    def max_error(self):
        """``{model: {"mag_db": max |err|, "phase_deg": max |err|}}`` over the error band."""
        m = self._mask()
        return AliasDict({
            k: {"mag_db": float(np.max(np.abs(v.mag_err_db[m]))), "phase_deg": float(np.max(np.abs(v.phase_err_deg[m])))}
            for k, v in self.models.items()
            if k != "exact" and m.any()
        }, MODEL_ALIASES)

    def rms_error(self):
        """``{model: {"mag_db": rms, "phase_deg": rms}}`` over the error band."""
        m = self._mask()
        return AliasDict({
            k: {
                "mag_db": float(np.sqrt(np.mean(v.mag_err_db[m] ** 2))),
                "phase_deg": float(np.sqrt(np.mean(v.phase_err_deg[m] ** 2))),
            }
            for k, v in self.models.items()
            if k != "exact" and m.any()
        }, MODEL_ALIASES)

    def within_tolerance(self):
        """Widest contiguous grid range (sorted in frequency) where both errors stay within tolerance.

        Returns ``{model: [w_lo, w_hi]}`` or ``None`` for a model that never is.
        """
        order = np.argsort(self.omega)
        w = self.omega[order]
        out = AliasDict(aliases=MODEL_ALIASES)
        for k, v in self.models.items():
            if k == "exact":
                continue
            ok = (np.abs(v.mag_err_db[order]) <= self.tol_db) & (np.abs(v.phase_err_deg[order]) <= self.tol_deg)
            # Runs of True: starts where the padded mask rises, ends where it falls.
            edges = np.diff(np.concatenate(([0], ok.astype(np.int8), [0])))
            starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
            best = None
            if starts.size:
                i = int(np.argmax(ends - starts))
                best = [float(w[starts[i]]), float(w[ends[i] - 1])]
            out[k] = best
        return out

    def as_dict(self):
        """The document ``foanalysis bode --json`` prints for one alpha (``eq10_implied``: a deprecated
        key beside ``eq10`` in ``models``, ``max_error``, ``rms_error``, ``within_tolerance``)."""
        return {
            "alpha": self.params.alpha,
            "params": self.params.as_dict(),
            "band": list(self.band),
            "order": self.order,
            "error_band": list(self.error_band),
            "tolerance": {"mag_db": self.tol_db, "phase_deg": self.tol_deg},
            "omega": self.omega.tolist(),
            "models": with_old_keys({k: {"mag_db": v.mag_db.tolist(), "phase_deg": v.phase_deg.tolist()}
                                     for k, v in self.models.items()}, MODEL_ALIASES),
            "max_error": with_old_keys(self.max_error(), MODEL_ALIASES),
            "rms_error": with_old_keys(self.rms_error(), MODEL_ALIASES),
            "within_tolerance": with_old_keys(self.within_tolerance(), MODEL_ALIASES),
            "notes": list(self.notes),
        }

    plot = delegate_plot("bode.plot_bode_comparison")


@dataclass(frozen=True)
class ErrorAtlas(DictAccess):
    """Result of :func:`error_atlas`: max error of each approximation against alpha and N.

    Indexing it like the dict :func:`error_atlas` returned before (``atlas["models"]``) still
    works and emits a ``DeprecationWarning``.

    Attributes
    ----------
    alpha : list of float
        The orders, one column each.
    order : list of int
        The Oustaloup orders N, one row each.
    band : list of float
        Filter band ``[wb, wh]`` in rad/s.
    error_band : list of float
        Frequencies ``[lo, hi]`` over which the max error is taken.
    models : dict
        ``{name: {"mag_db": rows, "phase_deg": rows}}``, nested lists of shape
        ``(len(order), len(alpha))``; the beta-mapped model does not depend on N.
    """

    alpha: list
    order: list
    band: list
    error_band: list
    models: dict

    def as_dict(self):
        """The plain data (the ``error_atlas`` entry of the report's numbers.json)."""
        return {"alpha": list(self.alpha), "order": list(self.order), "band": list(self.band),
                "error_band": list(self.error_band), "models": self.models}

    plot = delegate_plot("bode.plot_error_atlas")


def frequency_grid(omega_min=1e-2, omega_max=1e4, points=400):
    """Logarithmic grid of ``points`` frequencies in [omega_min, omega_max] rad/s, validated.

    Parameters
    ----------
    omega_min, omega_max : float
        Ends of the grid in rad/s, ``0 < omega_min < omega_max``.
    points : int
        Number of points, 2 to :data:`~foanalysis.limits.MAX_GRID_POINTS`.
    """
    omega_min, omega_max = check_pair("omega_min", (check_positive("omega_min", omega_min),
                                                    check_positive("omega_max", omega_max)), ordered=True,
                                      message="{name} must be < omega_max, got omega_min={lo:g} >= omega_max={hi:g}")
    points = check_int("points", points, lo=2, hi=MAX_GRID_POINTS)  # ~450 MiB of responses at the limit
    return np.logspace(np.log10(omega_min), np.log10(omega_max), points)


def _model(name, resp, exact, phase_exact):
    ratio = resp / exact
    err_deg = np.degrees(np.angle(ratio))
    return ModelResponse(
        name=name,
        response=resp,
        mag_db=20 * np.log10(np.abs(resp)),
        phase_deg=phase_exact + err_deg,
        mag_err_db=20 * np.log10(np.abs(ratio)),
        phase_err_deg=err_deg,
    )


def compare_bode(params=None, omega=None, band=DEFAULT_BAND, order=DEFAULT_ORDER, error_band=None, tol_db=1.0, tol_deg=5.0,
                 b=10.0, d=9.0):
    """Compare the exact FO admittance with every approximation on one grid.

    Paper: eq. 6, eq. 9, eq. 10, Fig. 2

    Parameters
    ----------
    params : ImpedanceParams, optional
        Paper defaults (``m_d = 1, b_d = 44, alpha = 1.3, rho = 0``) when omitted.  ``alpha`` in (0, 2).
    omega : array_like, optional
        Frequencies in rad/s (> 0, finite), kept in the given order; default
        :func:`frequency_grid`.
    band : (float, float)
        Oustaloup band ``(wb, wh)``, ``0 < wb < wh``.
    order : int
        Oustaloup order N >= 1 (``2N+1`` zero/pole pairs).
    error_band : (float, float), optional
        Frequencies over which max/RMS errors are taken; default the whole grid.
    tol_db, tol_deg : float
        Tolerances for :meth:`BodeComparison.within_tolerance`.
    b, d : float
        Refined-Oustaloup weights.

    Returns
    -------
    BodeComparison
        Models ``exact``, ``oustaloup``, ``refined_oustaloup`` and, for ``1 < alpha < 2``,
        ``beta_mapped`` (eq. 9) and ``eq10`` (eq. 10; ``eq10_implied`` is its deprecated key).

    Raises
    ------
    ParameterError
        On ``alpha`` outside (0, 2), a bad band, order, or grid.
    """
    from ..approx.oustaloup import check_band, zpk_response
    from .impedance import approximate_admittance, beta_mapped_admittance, eq10_admittance, fo_admittance_system

    p = ImpedanceParams() if params is None else params
    check_range("alpha", p.alpha, 0, 2, why="for bode")
    if omega is None:
        omega = frequency_grid()
    omega = check_omega(omega)
    wb, wh = check_band(*check_pair("band", band))
    if wb < OMEGA_RANGE[0] or wh > OMEGA_RANGE[1]:
        # beyond, the filter's 2N+1 zero/pole products leave double precision
        raise ParameterError(f"band (wb, wh) must lie within [{OMEGA_RANGE[0]:g}, {OMEGA_RANGE[1]:g}] rad/s, "
                             f"got ({wb:g}, {wh:g})")
    order = check_int("order", order, lo=1, hi=200)
    if error_band is None:
        error_band = (float(omega.min()), float(omega.max()))
    else:
        lo, hi = check_pair("error_band (lo, hi)", [check_positive("error_band", v) for v in check_pair(
            "error_band", error_band)], ordered=True, message="{name} must have lo < hi, got lo={lo:g} >= hi={hi:g}")
        if not np.any((omega >= lo) & (omega <= hi)):
            raise ParameterError(f"error_band must contain at least one grid frequency, got {lo:g}-{hi:g} rad/s "
                                 f"for a grid of {omega.min():g}-{omega.max():g} rad/s")
        error_band = (lo, hi)
    tol_db = check_positive("tol_db", tol_db)
    tol_deg = check_positive("tol_deg", tol_deg)

    result = BodeComparison(p, omega, (wb, wh), order, tuple(error_band), tol_db, tol_deg)
    try:
        with np.errstate(all="ignore"):
            admittance = fo_admittance_system(p)
            exact = admittance.freqresp(omega)
            phase = admittance.phase(omega)  # continuous, anchored at the low-frequency asymptote
            result.models["exact"] = _model("exact", exact, exact, phase)
            for method in ("oustaloup", "refined_oustaloup"):
                approx = approximate_admittance(p, method, (wb, wh), order, b=b, d=d)
                result.models[method] = _model(method, approx.response(omega), exact, phase)
            if 1.0 < p.alpha < 2.0:
                for name, sys in (("beta_mapped", beta_mapped_admittance(p)), ("eq10", eq10_admittance(p))):
                    z, pl, k = sys.zeros(), sys.poles(), _tf_gain(sys)
                    result.models[name] = _model(name, zpk_response(z, pl, k, omega), exact, phase)
    except (np.linalg.LinAlgError, ValueError, ZeroDivisionError, OverflowError) as exc:
        if not _is_overflow(exc):
            raise  # a bug, or our own ParameterError: not dressed up as overflow
        raise _overflow_error(p, wb, wh, order) from None
    for name, m in result.models.items():
        if not (np.all(np.isfinite(m.response)) and np.all(np.isfinite(m.mag_db))):
            raise _overflow_error(p, wb, wh, order, model=name)
    if not 1.0 < p.alpha < 2.0:
        result.notes.append(
            f"beta_mapped (eq. 9) and eq10 (eq. 10) exist only for 1 < alpha < 2; left out at alpha = {p.alpha:g}"
        )
    return result


# How numpy, scipy and python-control fail once a coefficient has become inf/NaN or 0 in double
# precision: the arithmetic errors (math.exp's OverflowError, ZeroDivisionError) and ValueErrors
# (LinAlgError among them) told apart by their messages; any other ValueError is a bug and surfaces.
_OVERFLOW_MESSAGES = ("must not contain infs or nans",  # numpy eigvals, numpy.asarray_chkfinite (scipy.linalg)
                      "has a zero denominator")  # control.TransferFunction of an underflowed denominator


def _is_overflow(exc):
    """True if ``exc`` is how a response leaving double precision fails (not a bug, not our own error)."""
    if isinstance(exc, (OverflowError, ZeroDivisionError)):
        return True
    return not isinstance(exc, ParameterError) and any(m in str(exc).lower() for m in _OVERFLOW_MESSAGES)


def _overflow_error(p, wb, wh, order, model=None):
    """One message for parameters whose responses leave double precision (inf/NaN, overflow)."""
    where = f"the {model} response" if model else "the approximate models"
    return ParameterError(
        f"m_d = {p.m_d:g}, b_d = {p.b_d:g}, rho = {p.rho:g}, alpha = {p.alpha:g}, band = ({wb:g}, {wh:g}) rad/s, "
        f"order N = {order} make {where} overflow double precision (inf or NaN); keep rho, m_d, b_d within "
        f"about 1e-100..1e100 and the band within {OMEGA_RANGE[0]:g}..{OMEGA_RANGE[1]:g} rad/s")


def _tf_gain(sys):
    """Leading-coefficient gain of a SISO TransferFunction (ratio of leading coefficients)."""
    num = np.trim_zeros(np.atleast_1d(sys.num[0][0]), "f")
    den = np.trim_zeros(np.atleast_1d(sys.den[0][0]), "f")
    if num.size == 0 or den.size == 0:  # every coefficient underflowed to 0
        raise OverflowError("every coefficient of the transfer function underflowed to 0")
    return float(num[0] / den[0])


def error_atlas(alphas, orders, band=DEFAULT_BAND, error_band=(1e-1, 1e2), points=200, params=None):
    """Max magnitude/phase error of each approximation against alpha and Oustaloup order N.

    Parameters
    ----------
    alphas : sequence of float
        Orders in (1, 2) (the beta-mapped model needs them).
    orders : sequence of int
        Oustaloup orders N.
    band : (float, float)
        Filter band ``(wb, wh)`` in rad/s.
    error_band : (float, float)
        Frequencies over which the max error is taken.
    points : int
        Log-spaced grid points in ``error_band``.
    params : ImpedanceParams, optional
        ``m_d, b_d, rho`` (alpha is overridden).

    Returns
    -------
    ErrorAtlas
        ``alpha``, ``order``, ``band``, ``error_band`` and ``models`` (``{name: {"mag_db",
        "phase_deg"}}``, nested lists of shape ``(len(orders), len(alphas))``); the beta-mapped model
        does not depend on N.  ``.plot()`` draws it.
    """
    from .impedance import approximate_admittance, beta_mapped_admittance, fo_admittance

    base = ImpedanceParams() if params is None else params
    omega = frequency_grid(error_band[0], error_band[1], points)
    names = ("oustaloup", "refined_oustaloup", "beta_mapped")
    out = {n: {"mag_db": np.zeros((len(orders), len(alphas))), "phase_deg": np.zeros((len(orders), len(alphas)))}
           for n in names}

    def put(name, i, ratio):
        out[name]["mag_db"][i, j] = np.max(np.abs(20 * np.log10(np.abs(ratio))))
        out[name]["phase_deg"][i, j] = np.max(np.abs(np.degrees(np.angle(ratio))))

    for j, a in enumerate(alphas):
        p = base.replace(alpha=float(a))
        check_range("alpha", p.alpha, 1, 2, why="for the error atlas")
        exact = fo_admittance(omega, p)
        put("beta_mapped", slice(None), beta_mapped_admittance(p)(1j * omega) / exact)
        for i, N in enumerate(orders):
            for name in ("oustaloup", "refined_oustaloup"):
                put(name, i, approximate_admittance(p, name, band, int(N)).response(omega) / exact)
    return ErrorAtlas(
        alpha=[float(a) for a in alphas],
        order=[int(n) for n in orders],
        band=[float(band[0]), float(band[1])],
        error_band=[float(error_band[0]), float(error_band[1])],
        models={n: {k: v.tolist() for k, v in d.items()} for n, d in out.items()},
    )

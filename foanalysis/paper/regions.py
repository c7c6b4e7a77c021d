"""Bounds on the update rate sigma side by side, and stability regions over two parameters.

Three answers to "how large may sigma be?" (sign conventions: :mod:`foanalysis.paper.sampled_data`):

* ``printed_eq20``: eq. 20 as printed, ``b_d T beta (1-beta) / ((1-beta) m_d + b_d T)``;
* ``derived``: the Routh bound of the corrected eq. 17, ``b_d T / ((1-beta) m_d + b_d T)``
  (the paper's approximation ``S ~ (1 - Ts)/(Ts)`` kept, the algebra redone);
* ``sampled_exact``: the exact critical sigma of the sampled loop (ZOH, eq. 11 as printed).

:func:`sigma_bounds` gathers them with every discretisation variant; :func:`stability_region`
evaluates them and the exact spectral radius on a grid over any two of
``sigma, beta, dt, m_d, b_d, k_e`` (batched eigenvalues, no loop over grid points).  ``dt`` is the
sample period, the paper's ``T`` (kept in the formulas); ``T`` is accepted as a deprecated name of
the variable and keyword, and JSON documents carry ``"T"`` beside ``"dt"`` (deprecated).
"""
from dataclasses import dataclass, field

import numpy as np

from .bounds import sigma_bound_derived, sigma_bound_printed
from ..deprecation import renamed_kwargs, warn_renamed
from ..errors import ParameterError, check_int, check_pair, check_real
from .params import PAPER_DEFAULT, PAPER_SCENARIO
from .sampled_data import METHODS, UPDATES, as_output, critical_sigma, mass_damping, spectral_radius
from ..results import DictAccess, delegate_plot
from .sampled_data import validate_model_args

__all__ = [
    "VARIABLES",
    "DEFAULTS",
    "DEFAULT_RANGES",
    "UNITS",
    "SigmaBounds",
    "SDomainBounds",
    "StabilityRegion",
    "s_domain_bounds",
    "sigma_bounds",
    "stability_region",
    "variant_key",
]

VARIABLES = ("sigma", "beta", "dt", "m_d", "b_d", "k_e")
# Paper Sec. 4.1, from the parameter sets (sigma: the top of the paper's range 0 <= sigma <= 0.05).
DEFAULTS = {"sigma": PAPER_SCENARIO.sigma_max, "beta": PAPER_DEFAULT.beta, "dt": PAPER_SCENARIO.dt,
            "m_d": PAPER_DEFAULT.m_d, "b_d": PAPER_DEFAULT.b_d, "k_e": PAPER_SCENARIO.k_e}
# Default axis ranges of a region; they bracket the paper's values and the exact bound there.
DEFAULT_RANGES = {
    "sigma": (0.0, 0.5),
    "beta": (0.02, 0.98),
    "dt": (0.0005, 0.02),
    "m_d": (0.1, 5.0),
    "b_d": (5.0, 200.0),
    "k_e": (500.0, 50000.0),
}
UNITS = {
    "sigma": "update rate sigma (-)",
    "beta": "beta = alpha - 1 (-)",
    "dt": "sample period dt (s)",
    "m_d": "m_d (N s^2/m)",
    "b_d": "b_d (N s/m)",
    "k_e": "k_e (N/m)",
}
BOUND_NAMES = ("printed_eq20", "derived", "sampled_exact")


def variant_key(method, update):
    """The key of one discretisation in the bound and radius tables: ``"tustin"``, ``"zoh_current"``, ...

    Parameters
    ----------
    method : str
        One of :data:`foanalysis.paper.sampled_data.METHODS`.
    update : str
        One of :data:`foanalysis.paper.sampled_data.UPDATES`; ``"previous"`` (eq. 11 as printed) adds no suffix.

    Returns
    -------
    str
    """
    return method if update == "previous" else f"{method}_current"


@renamed_kwargs(T="dt")
def s_domain_bounds(beta, dt, m_d, b_d):
    """Routh bounds of the continuous approximations ``S(s) ~ 1/(Ts) + kappa`` of eq. 16.

    With ``M s^2 + B s + k_e (1 + sigma S) = 0`` (``M = m_d/beta``, ``B = b_d/(beta(1-beta))``)
    and ``S = 1/(Ts) + kappa`` the cubic ``M T s^3 + B T s^2 + k_e T (1 + kappa sigma) s + sigma k_e``
    is Hurwitz iff ``0 < sigma < B T / (M - kappa B T)`` (independent of k_e):

    * ``kappa = -1`` (paper, backward-Euler map ``z^-1 = 1 - Ts``): ``B T / (M + B T)``,
      i.e. :func:`~foanalysis.paper.bounds.sigma_bound_derived`;
    * ``kappa = -1/2`` (Tustin map; the Laurent series ``1/(Ts) - 1/2 + ...`` to O(1)):
      ``B T / (M + B T / 2)``;
    * ``kappa = 0`` (forward-Euler map, the continuous integral law ``rho' = sigma c / (B T)``,
      the ``T -> 0`` limit of every sampled model): ``B T / M = b_d T / ((1 - beta) m_d)``.

    Paper: eq. 16, eq. 17, eq. 20

    Parameters
    ----------
    beta : float or array_like
        ``alpha - 1``, in (0, 1).
    dt : float or array_like
        Sample period in s, > 0.
    m_d, b_d : float or array_like
        Desired mass and damping, > 0.

    Returns
    -------
    SDomainBounds
        ``backward_euler_paper``, ``tustin``, ``forward_euler_continuous`` (floats, or arrays of
        the broadcast shape of the inputs).
    """
    beta, T, m_d, b_d = validate_model_args(beta, dt, m_d, b_d, 1.0)[:4]
    M, B = mass_damping(beta, m_d, b_d)
    return SDomainBounds(
        backward_euler_paper=as_output(sigma_bound_derived(beta, T, m_d, b_d)),
        tustin=as_output(B * T / (M + 0.5 * B * T)),
        forward_euler_continuous=as_output(B * T / M),
    )


@dataclass(frozen=True)
class SDomainBounds(DictAccess):
    """Routh bounds on sigma of the three continuous approximations of ``S`` (:func:`s_domain_bounds`).

    Indexing it like the dict :func:`s_domain_bounds` returned before (``b["tustin"]``) still
    works and emits a ``DeprecationWarning``.

    Attributes
    ----------
    backward_euler_paper : float or ndarray
        ``kappa = -1``, the paper's ``S ~ (1 - Ts)/(Ts)``: ``B T / (M + B T)``.
    tustin : float or ndarray
        ``kappa = -1/2``: ``B T / (M + B T / 2)``.
    forward_euler_continuous : float or ndarray
        ``kappa = 0``, the continuous integral law: ``B T / M``.
    """

    backward_euler_paper: object
    tustin: object
    forward_euler_continuous: object

    def as_dict(self):
        """``{"backward_euler_paper", "tustin", "forward_euler_continuous"}`` (the JSON keys)."""
        return {"backward_euler_paper": self.backward_euler_paper, "tustin": self.tustin,
                "forward_euler_continuous": self.forward_euler_continuous}


@dataclass(frozen=True)
class SigmaBounds:
    """Upper bounds on sigma for one parameter set (see :func:`sigma_bounds`).

    Attributes
    ----------
    params : dict
        ``beta, T, m_d, b_d, k_e``.
    printed_eq20, derived, sampled_exact : float
        Eq. 20 as printed, the corrected Routh bound, the exact critical sigma of the sampled loop.
    by_discretisation : dict
        ``{method or method_current: critical sigma}`` (see :func:`sigma_bounds`).
    s_domain : dict
        The :func:`s_domain_bounds` as floats.
    """

    params: dict
    printed_eq20: float
    derived: float
    sampled_exact: float
    by_discretisation: dict
    s_domain: dict

    def exceeded_by(self, sigma):
        """Names of the bounds (printed_eq20, derived, sampled_exact) that ``sigma`` reaches.

        Parameters
        ----------
        sigma : float
            An update rate.
        """
        return [n for n in BOUND_NAMES if sigma >= getattr(self, n)]

    def as_dict(self):
        return {
            "params": {**self.params, "T": self.params["dt"]},  # "T": deprecated spelling of "dt"
            "printed_eq20": self.printed_eq20,
            "derived": self.derived,
            "sampled_exact": self.sampled_exact,
            "by_discretisation": dict(self.by_discretisation),
            "s_domain": dict(self.s_domain),
        }


@renamed_kwargs(T="dt")
def sigma_bounds(beta=DEFAULTS["beta"], dt=DEFAULTS["dt"], m_d=DEFAULTS["m_d"], b_d=DEFAULTS["b_d"],
                 k_e=DEFAULTS["k_e"]):
    """All bounds on sigma for one parameter set (eq. 20, corrected eq. 20, exact sampled-data).

    Paper: eq. 20

    Parameters
    ----------
    beta, dt, m_d, b_d, k_e : float
        Paper Sec. 4.1 values by default (:data:`DEFAULTS`); ``dt`` is the sample period (``T``:
        deprecated keyword).

    Returns
    -------
    SigmaBounds
        ``printed_eq20``, ``derived``, ``sampled_exact`` (ZOH, eq. 11 from the previous sample),
        ``by_discretisation`` (keys ``zoh``, ``tustin``, ``backward_euler``, ``forward_euler`` with
        the previous-sample update of eq. 11, and the same with suffix ``_current``) and
        ``s_domain`` (:func:`s_domain_bounds`).

    Raises
    ------
    ParameterError
        beta outside (0, 1), dt, m_d, b_d or k_e not > 0, or a value not finite.

    Examples
    --------
    >>> b = sigma_bounds()
    >>> round(b.printed_eq20, 4), round(b.derived, 4), round(b.sampled_exact, 4)
    (0.0422, 0.2009, 0.1901)
    """
    vals = [check_real(n, v) for n, v in zip(("beta", "dt", "m_d", "b_d", "k_e"), (beta, dt, m_d, b_d, k_e))]
    validate_model_args(*vals)
    beta, T, m_d, b_d, k_e = vals
    by = {
        variant_key(m, u): float(critical_sigma(beta, T, m_d, b_d, k_e, method=m, update=u))
        for u in UPDATES
        for m in METHODS
    }
    return SigmaBounds(
        params={"beta": beta, "dt": T, "m_d": m_d, "b_d": b_d, "k_e": k_e},
        printed_eq20=float(sigma_bound_printed(beta, T, m_d, b_d)),
        derived=float(sigma_bound_derived(beta, T, m_d, b_d)),
        sampled_exact=by["zoh"],
        by_discretisation=by,
        s_domain={k: float(v) for k, v in s_domain_bounds(beta, T, m_d, b_d).as_dict().items()},
    )


@dataclass(frozen=True)
class StabilityRegion:
    """A grid over two parameters: exact spectral radius and the three sigma bounds.

    Attributes
    ----------
    x_name, y_name : str
        Axis parameters (from :data:`VARIABLES`).
    x, y : ndarray
        Axis values, shapes ``(nx,)`` and ``(ny,)``.
    fixed : dict
        Values of the other parameters.
    method, update : str
        Model behind ``spectral_radius`` and the ``sampled_exact`` bound.
    spectral_radius : ndarray
        Shape ``(ny, nx)``; < 1 is stable.
    bounds : dict
        ``printed_eq20``, ``derived``, ``sampled_exact``: sigma bound at each grid point, ``(ny, nx)``.
    margins : dict
        ``bound - sigma`` per bound, ``(ny, nx)``: the predicted boundary is the zero contour
        (positive = predicted stable).
    """

    x_name: str
    y_name: str
    x: np.ndarray
    y: np.ndarray
    fixed: dict
    method: str
    update: str
    spectral_radius: np.ndarray
    bounds: dict = field(default_factory=dict)
    margins: dict = field(default_factory=dict)

    @property
    def stable(self):
        """Boolean grid ``spectral_radius < 1``, shape ``(ny, nx)``."""
        return self.spectral_radius < 1.0

    def as_dict(self):
        return {
            "x": {"name": self.x_name, "label": UNITS[self.x_name], "values": self.x},
            "y": {"name": self.y_name, "label": UNITS[self.y_name], "values": self.y},
            "fixed": dict(self.fixed),
            "method": self.method,
            "update": self.update,
            "stable_fraction": float(np.mean(self.stable)),
            "spectral_radius": self.spectral_radius,
            "bounds": dict(self.bounds),
        }

    plot = delegate_plot("stability.plot_region")


def _axis(name, rng, n):
    if rng is None:
        rng = DEFAULT_RANGES[name]
    lo, hi = check_pair(f"{name} range", rng, ordered=True)
    return np.linspace(lo, hi, n)


def _variable(name, where):
    """A region variable's current name (``T`` -> ``dt``, with a DeprecationWarning)."""
    if name == "T":
        warn_renamed("T", "dt", where, stacklevel=4)
        return "dt"
    return name


def stability_region(x="sigma", y="beta", x_range=None, y_range=None, points=200,
                     method="zoh", update="previous", **fixed):
    """Exact spectral radius and the sigma bounds on a grid over two parameters.

    Paper: eq. 20

    Parameters
    ----------
    x, y : str
        Two different names from ``sigma, beta, dt, m_d, b_d, k_e`` (``T``: deprecated name of ``dt``).
    x_range, y_range : (float, float), optional
        Axis limits; defaults in :data:`DEFAULT_RANGES` (sigma 0-0.5, beta 0.02-0.98,
        dt 0.5-20 ms, m_d 0.1-5, b_d 5-200 N s/m, k_e 500-50000 N/m).
    points : int or (int, int)
        Grid points per axis (``(nx, ny)``), 2 to 2000.
    method, update : str
        Model of the exact spectral radius (see :func:`~foanalysis.paper.sampled_data.spectral_radius`).
    **fixed : float
        Values of the parameters that are not axes; paper defaults (:data:`DEFAULTS`,
        sigma = 0.05) otherwise.

    Returns
    -------
    StabilityRegion

    Raises
    ------
    ParameterError
        Unknown or equal axis names, a bad range or point count, unknown fixed parameters, or
        grid values outside a parameter's domain (e.g. a beta range leaving (0, 1)).
    """
    x, y = (_variable(x, "stability_region(x)"), _variable(y, "stability_region(y)"))
    if "T" in fixed:
        warn_renamed("T", "dt", "stability_region()")
        if "dt" in fixed:
            raise TypeError("stability_region() got both 'T' (deprecated) and 'dt'")
        fixed["dt"] = fixed.pop("T")
    for role, name in (("x", x), ("y", y)):
        if name not in VARIABLES:
            raise ParameterError(f"{role} must be one of {', '.join(VARIABLES)}, got {name!r}")
    if x == y:
        raise ParameterError(f"x and y must be different parameters, got {x!r} twice")
    unknown = sorted(set(fixed) - set(VARIABLES))
    if unknown:
        raise ParameterError(f"unknown fixed parameter {unknown[0]!r}; allowed: {', '.join(VARIABLES)}")
    pts = (points, points) if np.ndim(points) == 0 else tuple(points)
    if len(pts) != 2:
        raise ParameterError(f"points must be an int or a pair (nx, ny), got {points!r}")
    nx, ny = (check_int("points", p, 2, 2000) for p in pts)
    xs, ys = _axis(x, x_range, nx), _axis(y, y_range, ny)
    values = {k: check_real(k, fixed.get(k, DEFAULTS[k])) for k in VARIABLES if k not in (x, y)}
    grid = dict(values)
    grid[x], grid[y] = np.meshgrid(xs, ys)  # shapes (ny, nx)
    args = [grid[k] for k in ("beta", "dt", "m_d", "b_d", "k_e")]
    shape = (ny, nx)
    rad = spectral_radius(grid["sigma"], *args, method=method, update=update)
    bounds = {
        "printed_eq20": np.broadcast_to(sigma_bound_printed(*args[:4]), shape).copy(),
        "derived": np.broadcast_to(sigma_bound_derived(*args[:4]), shape).copy(),
        "sampled_exact": np.broadcast_to(critical_sigma(*args, method=method, update=update), shape).copy(),
    }
    sig = np.broadcast_to(grid["sigma"], shape)
    margins = {k: v - sig for k, v in bounds.items()}
    return StabilityRegion(x, y, xs, ys, values, method, update, np.asarray(rad), bounds, margins)

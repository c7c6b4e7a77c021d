"""Batched stability sweeps: where simulated runs lose stability, beside the predicted bounds.

One batch per tracking mode: ``"ideal"`` (robot position = command, the assumption of eq. 10-20,
and a bilateral spring by default, so the eq. 10 loop is exactly the linear ZOH model of
:mod:`foanalysis.paper.sampled_data` and its measured growth rate can be set against ``log(rho)/T``) and ``"full"``
(plant with friction, inner servo, unilateral contact).  A run counts as unstable when it diverges,
loses contact (full mode only), or its force deviation grows over the last two windows (``growth_rate > 0.05 /s``
with a deviation above ``1e-3 N``).  The predicted bounds are the printed eq. 20, the corrected
derivation (:mod:`foanalysis.paper.bounds`) and the exact sampled-data ``critical_sigma`` with the
spectral radius of :mod:`foanalysis.paper.sampled_data` (constant ``k_e``).
"""
from dataclasses import dataclass, field

import numpy as np

from ..bounds import sigma_bound_derived, sigma_bound_printed
from ...errors import ParameterError, check_batch, check_positive, check_real
from ...limits import check_simulation, gl_window
from ..params import SWEEP_RANGES, ContactScenario, ImpedanceParams
from ...results import delegate_plot
from .api import run_group
from .loop import simulate_batch

__all__ = ["SweepResult", "sweep_stability", "SWEEP_PARAMS", "SWEEP_RANGES"]

SWEEP_PARAMS = tuple(SWEEP_RANGES)  # ("sigma", "beta")
_DEFAULT_POINTS = {"sigma": 41, "beta": 19}  # steps of 0.01 and 0.05 on the default ranges
_GROWTH_TOL, _AMP_TOL = 0.05, 1e-3


@dataclass
class SweepResult:
    """Outcome of :func:`sweep_stability`.

    Attributes
    ----------
    param : str
        ``"sigma"`` or ``"beta"``.
    values : ndarray (P,)
    fixed : dict
        The other parameters (sigma or beta, controller, realisation, environment, k_e, ...).
    modes : dict
        ``mode -> {"stable": bool (P,), "growth_rate": (P,), "diverged", "contact_lost", "oscillating"
        (a sustained oscillation in the last window), "first_unstable": float or None, "last_stable": float
        or None}``.  In ``"ideal"`` mode the spring is bilateral by default, so a run whose force crosses
        zero (``contact_lost``) still counts as stable there.
    predicted : dict
        ``"spectral_radius"`` (P,) and the bounds ``"printed"``, ``"derived"``, ``"exact"`` (scalars for a
        sigma sweep, arrays (P,) for a beta sweep).
    """

    param: str
    values: np.ndarray
    fixed: dict
    modes: dict
    predicted: dict = field(default_factory=dict)

    def as_dict(self):
        return {"param": self.param, "values": self.values, "fixed": self.fixed, "modes": self.modes,
                "predicted": self.predicted}

    plot = delegate_plot("simulation.plot_sweep")


def run_is_unstable(metrics, result, count_contact_loss=True):
    f = result.force
    ss = result.t >= result.t[-1] - min(2.0, 0.5 * result.t[-1])
    amp = np.max(np.abs(f[:, ss] - f[:, ss].mean(axis=1, keepdims=True)), axis=1)
    grow = (metrics["growth_rate"] > _GROWTH_TOL) & (amp > _AMP_TOL)
    lost = metrics["contact_lost"] if count_contact_loss else np.zeros_like(grow)
    return metrics["diverged"] | lost | grow


def _bracket(values, unstable):
    order = np.argsort(values)
    v, u = values[order], unstable[order]
    if not u.any():
        return None, float(v[-1])
    i = int(np.argmax(u))
    return float(v[i]), (float(v[i - 1]) if i > 0 else None)


def sweep_stability(param="sigma", values=None, controller="fo-aic", realisation="eq10", sigma=None,
                    beta=None, environment="constant", t_end=10.0, modes=("ideal", "full"), params=None,
                    scenario=None, **options):
    """Sweep ``sigma`` (or ``beta``) in one batch per mode and set the simulated loss of stability
    beside the printed (eq. 20), derived and exact sampled-data bounds.

    Parameters
    ----------
    param : {"sigma", "beta"}
    values : array_like
        Swept values (sigma >= 0, or beta in (0, 1)); default on :data:`SWEEP_RANGES`: 41 points
        on [0, 0.4] for sigma, 19 on [0.05, 0.95] for beta.
    controller : str
        An adaptive controller (default ``fo-aic``).
    realisation : str
        FO realisation (default ``eq10``, the filter of the bounds).
    sigma, beta : float
        The fixed parameter of the other kind (sigma default ``scenario.sigma_max`` = 0.05, beta
        default ``params.alpha - 1`` = 0.3).
    environment : str
        Default ``constant`` (``k_e = scenario.k_e``), as the bounds assume.
    t_end : float
        Duration of each run (> 0).
    modes : tuple of {"ideal", "full"}
    params : ImpedanceParams, optional
        ``m_d``, ``b_d``, ``alpha`` (paper defaults when omitted).
    scenario : ContactScenario, optional
        Robot, environment and sampling (defaults when omitted).
    **options
        Passed to :func:`foanalysis.paper.simulation.loop.simulate_batch`.

    Returns
    -------
    SweepResult
    """
    from ..sampled_data import critical_sigma, spectral_radius

    params = ImpedanceParams() if params is None else params
    sc = ContactScenario() if scenario is None else scenario
    from .controllers import ADAPTIVE_NAMES, get_controller

    if not get_controller(controller).adaptive:
        raise ParameterError(f"controller must be an adaptive one ({', '.join(ADAPTIVE_NAMES)}) for a "
                             f"stability sweep (sigma has no effect otherwise), got {controller!r}")
    if param not in SWEEP_PARAMS:
        raise ParameterError(f"param must be one of {', '.join(SWEEP_PARAMS)}, got {param!r}")
    beta = params.alpha - 1.0 if beta is None else check_real("beta", beta)
    sigma = check_positive("sigma", sc.sigma_max if sigma is None else sigma, allow_zero=True)
    check_positive("t_end", t_end)
    if values is None:
        values = np.linspace(*SWEEP_RANGES[param], _DEFAULT_POINTS[param])
    if (isinstance(values, (list, tuple)) and not values) or getattr(values, "size", 1) == 0:
        raise ParameterError(f"values must be a non-empty list of finite numbers, got {values!r}")
    if param == "sigma":
        values = check_batch("sigma", values, lo=0.0, lo_open=False)
        s_arr, b_arr = values, np.full(values.size, beta)
    else:
        values = check_batch("beta", values, 0.0, 1.0)
        s_arr, b_arr = np.full(values.size, sigma), values
    for m in modes:
        if m not in ("ideal", "full"):
            raise ParameterError(f"modes must be ideal and/or full, got {m!r}")
    n_steps = int(round(t_end / sc.dt))
    check_simulation(n_steps, values.size * len(modes), sc.dt, t_end,
                     gl_runs=values.size * len(modes) if realisation in ("gl", "lubich2", "lubich3") else 0,
                     memory=gl_window(n_steps, options.get("memory")),
                     label=f"points = {values.size} {param} values x {len(modes)} modes ({', '.join(modes)}) of "
                     f"t_end = {t_end:g} s at dt = {sc.dt:g} s ({n_steps + 1} samples each)")
    group = run_group(controller, s_arr, 1.0 + b_arr, 0.0, realisation)
    out = {}
    for m in modes:
        ideal = m == "ideal"
        opts = dict(options)
        if ideal:
            opts.setdefault("unilateral", False)
        res = simulate_batch([group], params=params, scenario=sc, environment=environment, t_end=t_end,
                             ideal_tracking=ideal, **opts)
        unst = run_is_unstable(res.metrics, res, count_contact_loss=opts.get("unilateral", True))
        first, last = _bracket(values, unst)
        out[m] = {"stable": ~unst, "growth_rate": res.metrics["growth_rate"], "diverged": res.metrics["diverged"],
                  "contact_lost": res.metrics["contact_lost"], "oscillating": res.metrics["oscillating"],
                  "first_unstable": first, "last_stable": last}
    T, m_d, b_d, k_e = sc.dt, params.m_d, params.b_d, sc.k_e
    pb = b_arr if param == "beta" else beta
    rho = np.asarray(spectral_radius(s_arr, b_arr, T, m_d, b_d, k_e), dtype=float)
    predicted = {
        "spectral_radius": rho,
        "growth_rate": np.log(np.maximum(rho, 1e-300)) / T,
        "printed": sigma_bound_printed(pb, T, m_d, b_d),
        "derived": sigma_bound_derived(pb, T, m_d, b_d),
        "exact": critical_sigma(pb, T, m_d, b_d, k_e),
        "k_e": k_e,
    }
    # "T": deprecated spelling of "dt", kept for JSON readers
    fixed = {"controller": controller, "realisation": group.realisation, "environment": environment,
             "t_end": t_end, "dt": T, "T": T, "m_d": m_d, "b_d": b_d, "k_e": k_e,
             ("beta" if param == "sigma" else "sigma"): (beta if param == "sigma" else sigma)}
    return SweepResult(param, values, fixed, out, predicted)

"""Public entry points: one controller (one run or a batch), the six-controller comparison
(Fig. 7/8), and the scenario helpers for Fig. 3 and Fig. 9."""
import warnings

import numpy as np

from ..bounds import sigma_bound_derived, sigma_bound_printed
from ...deprecation import pop_renamed, realisation_name
from ...errors import ParameterError, StabilityWarning, broadcast_batches, check_batch, check_positive
from ..params import ContactScenario, ImpedanceParams
from .controllers import CONTROLLER_NAMES, PAPER_NUMBERS, get_controller
from .impedance_filters import REALISATIONS
from .loop import RunGroup, simulate_batch

__all__ = ["run_group", "simulate_contact", "compare_controllers", "fig3_scenario", "fig9_scenario", "kd_sweep"]


def run_group(controller, sigma, alpha, k_d, realisation):
    """Validate one controller's parameter batch and return its :class:`RunGroup`.

    Shared by the public entry points here, the sweeps, the studies and the report.

    Parameters
    ----------
    controller : str
        One of :data:`foanalysis.paper.simulation.CONTROLLER_NAMES`.
    sigma : float or array_like
        Update rate of eq. 11, >= 0.
    alpha : float or array_like
        FO order, in (1, 2] for the FO controllers.
    k_d : float or array_like
        Elastic term of the ``-ic`` controllers, >= 0.
    realisation : str
        One of :data:`foanalysis.paper.simulation.impedance_filters.REALISATIONS`.

    Returns
    -------
    RunGroup
        ``sigma``, ``alpha`` and ``k_d`` broadcast to one 1-D batch.

    Raises
    ------
    ParameterError
        Unknown controller or realisation, a bad value, or batches that do not broadcast.
    """
    spec = get_controller(controller)
    realisation = realisation_name(realisation)
    if realisation not in REALISATIONS:
        raise ParameterError(f"realisation must be one of {', '.join(REALISATIONS)}, got {realisation!r}")
    a_lo, a_hi, why = (1.0, 2.0, "for the FO controllers") if spec.fractional else (None, None, "")
    s, a, kd = broadcast_batches(sigma=check_batch("sigma", sigma, lo=0.0, lo_open=False),
                                 alpha=check_batch("alpha", alpha, a_lo, a_hi, hi_open=False, why=why),
                                 k_d=check_batch("k_d", k_d, lo=0.0, lo_open=False))
    return RunGroup(spec.name, realisation, s, a, kd)




def _warn_bounds(groups, params, scenario):
    """Warn when an eq. 10 FO-AIC run is predicted unstable by the exact sampled-data bound.

    The bounds (printed eq. 20, corrected derivation, exact ZOH) are derived for the eq. 10 filter
    with ideal tracking and constant ``k_e`` (the mean stiffness is used); they say nothing about
    the GL, Oustaloup or beta-mapped realisations, so those runs are not warned about.
    """
    from ..sampled_data import critical_sigma

    for g in groups:
        spec = get_controller(g.controller)
        if not (spec.adaptive and spec.fractional and g.realisation == "eq10"):
            continue
        beta = g.alpha - 1.0
        exact = np.asarray(critical_sigma(beta, scenario.dt, params.m_d, params.b_d, scenario.k_e), dtype=float)
        derived = sigma_bound_derived(beta, scenario.dt, params.m_d, params.b_d)
        printed = sigma_bound_printed(beta, scenario.dt, params.m_d, params.b_d)
        exact, derived, printed = np.broadcast_arrays(exact, derived, printed)
        over = g.sigma >= exact
        if over.any():
            i = int(np.argmax(over))
            warnings.warn(
                f"sigma={g.sigma[i]:g} for {spec.name} (eq10) is at or above the exact sampled-data bound "
                f"{exact[i]:.4g} (k_e={scenario.k_e:g}; corrected derivation {derived[i]:.4g}, eq. 20 as printed "
                f"{printed[i]:.4g}) for beta={beta[i]:g}, dt={scenario.dt:g}; the loop is predicted unstable",
                StabilityWarning, stacklevel=3)


def _warn_diverged(result):
    """One StabilityWarning line naming the runs that diverged (they end cleanly, flagged)."""
    bad = np.flatnonzero(~np.isnan(result.t_diverged))
    if bad.size:
        names = ", ".join(f"{result.controller[i]} (sigma={result.sigma_param[i]:g}) at t={result.t_diverged[i]:.3g} s"
                          for i in bad[:4])
        more = f" and {bad.size - 4} more" if bad.size > 4 else ""
        warnings.warn(f"{bad.size} of {len(result)} runs diverged and were stopped: {names}{more}",
                      StabilityWarning, stacklevel=3)
    return result


def _defaults(params, scenario, sigma, alpha, k_d):
    """The parameter sets (paper's when None) and the per-run values they supply when not given."""
    params = ImpedanceParams() if params is None else params
    scenario = ContactScenario() if scenario is None else scenario
    return (params, scenario, scenario.sigma_max if sigma is None else sigma,
            params.alpha if alpha is None else alpha, params.k_d if k_d is None else k_d)


def simulate_contact(controller="fo-aic", sigma=None, realisation="gl", environment="paper", force="step",
                     t_end=10.0, alpha=None, k_d=None, params=None, scenario=None, dt=None, **options):
    """Simulate one controller of Sec. 4.1 for one parameter set or a batch.

    Paper: eq. 11, Fig. 6

    Parameters
    ----------
    controller : str
        One of :data:`foanalysis.paper.simulation.CONTROLLER_NAMES` (``io-ic``, ``io-aic``,
        ``fuzzy-io-aic``, ``fo-ic``, ``fo-aic``, ``fuzzy-fo-aic``).
    sigma : float or array_like, optional
        Update rate of eq. 11 (``sigma_max`` for the fuzzy controllers), >= 0; ignored by the
        ``-ic`` controllers.  Arrays make a batch (broadcast with ``alpha`` and ``k_d``).
        Default ``scenario.sigma_max`` (0.05).
    realisation : {"gl", "lubich2", "lubich3", "oustaloup", "beta_mapped", "eq10"}
        FO impedance realisation (FO controllers only; ``"beta"``: deprecated name of ``"beta_mapped"``).
    environment : {"paper", "step", "ramp", "constant", "fig9"}
    force : {"step", "slope", "sine"}
    t_end : float
        Duration in s, > 0.
    alpha : float or array_like, optional
        FO order (default ``params.alpha`` = 1.3, ``beta = 0.3``).
    k_d : float or array_like, optional
        Elastic term of the ``-ic`` controllers, default ``params.k_d`` (484 N/m).
    params : ImpedanceParams, optional
    scenario : ContactScenario, optional
    dt : float, optional
        Sample period override (> 0); ``T`` is its deprecated keyword.
    **options
        Passed to :func:`foanalysis.paper.simulation.loop.simulate_batch` (``inner``, ``approach``,
        ``ideal_tracking``, ``friction``, ``unilateral``, ``memory``, ``fuzzy_options``, the
        Oustaloup ``band`` and ``order`` of the ``oustaloup`` realisation, ...).

    Returns
    -------
    ContactResult

    Raises
    ------
    ParameterError
        Negative sigma, dt <= 0, t_end <= 0, unknown controller/realisation/profile.

    Warns
    -----
    StabilityWarning
        If sigma of an FO adaptive controller realised by eq. 10 is at or above the exact sampled-data
        bound of :func:`foanalysis.paper.sampled_data.critical_sigma` (mean ``k_e``).
    """
    dt = pop_renamed(options, "T", "dt", dt, "simulate_contact")  # not a decorator: warnings below keep their caller
    params, scenario, sigma, alpha, k_d = _defaults(params, scenario, sigma, alpha, k_d)
    if dt is not None:
        scenario = scenario.replace(dt=check_positive("dt", dt))
    check_positive("t_end", t_end)
    groups = [run_group(controller, sigma, alpha, k_d, realisation)]
    _warn_bounds(groups, params, scenario)
    return _warn_diverged(simulate_batch(groups, params=params, scenario=scenario, environment=environment,
                                         force=force, t_end=t_end, **options))


def compare_controllers(sigma=None, realisation="gl", environment="paper", force="step", t_end=10.0,
                        controllers=CONTROLLER_NAMES, alpha=None, k_d=None, params=None, scenario=None,
                        **options):
    """Run the six controllers in one batch (Fig. 7 transient, Fig. 8 steady state).

    ``sigma`` is the constant update rate of IO-AIC/FO-AIC and ``sigma_max`` of the fuzzy ones
    (default ``scenario.sigma_max``, the paper's 0.05, the top of its range ``0 <= sigma <= 0.05``);
    ``alpha`` and ``k_d`` default to ``params.alpha``, ``params.k_d``.  Returns a
    :class:`ContactResult` with one run per controller, in the order of ``controllers``; the
    paper's printed numbers are in :data:`foanalysis.paper.simulation.PAPER_NUMBERS`.

    Paper: Fig. 7, Fig. 8

    Parameters
    ----------
    sigma : float
        Update rate of IO-AIC/FO-AIC and ``sigma_max`` of the fuzzy controllers, >= 0.
    realisation : {"gl", "oustaloup", "beta_mapped", "eq10", "lubich2", "lubich3"}
        FO impedance realisation (FO controllers only).
    environment : {"paper", "step", "ramp", "constant", "fig9"}
        Stiffness profile (:mod:`foanalysis.paper.simulation.environment`).
    force : {"step", "slope", "sine"}
        Desired-force profile.
    t_end : float
        Duration in s, > 0.
    controllers : sequence of str
        The controllers run, in this order (default: the six of the paper).
    alpha : float, optional
        FO order (default ``params.alpha``).
    k_d : float
        Elastic term of the ``-ic`` controllers in N/m.
    params : ImpedanceParams, optional
        ``m_d``, ``b_d``, ``alpha`` (paper defaults when omitted).
    scenario : ContactScenario, optional
        Robot, environment and sampling of Sec. 4.1 (defaults when omitted).
    **options
        Passed to :func:`foanalysis.paper.simulation.loop.simulate_batch`.
    """
    params, scenario, sigma, alpha, k_d = _defaults(params, scenario, sigma, alpha, k_d)
    check_positive("t_end", t_end)
    groups = [run_group(c, sigma, alpha, k_d, realisation) for c in controllers]
    _warn_bounds(groups, params, scenario)
    return _warn_diverged(simulate_batch(groups, params=params, scenario=scenario, environment=environment,
                                         force=force, t_end=t_end, **options))


def kd_sweep(k_d_values=None, t_end=10.0, realisation="gl", params=None, **options):
    """IO-IC and FO-IC for several ``k_d`` in one batch: how overshoot and steady error move with ``k_d``.

    ``k_d_values`` default ``(50, 100, 250, params.k_d, 1000, 2000)`` N/m; FO-IC runs at
    ``params.alpha``.  By eq. 4 (ideal tracking, constant ``k_e``) the steady error is
    ``-k_d F_d / (k_d + k_e)``.

    Paper: eq. 4

    Parameters
    ----------
    k_d_values : sequence of float, optional
        The elastic terms swept, N/m, >= 0.
    t_end : float
        Duration in s, > 0.
    realisation : {"gl", "oustaloup", "beta_mapped", "eq10", "lubich2", "lubich3"}
        FO impedance realisation (FO controllers only).
    params : ImpedanceParams, optional
        The impedance (``alpha`` of FO-IC, ``k_d`` of the default sweep); the paper's by default.
    **options
        Passed to :func:`foanalysis.paper.simulation.loop.simulate_batch`.
    """
    params = ImpedanceParams() if params is None else params
    kd = check_batch("k_d", (50.0, 100.0, 250.0, params.k_d, 1000.0, 2000.0) if k_d_values is None else k_d_values,
                     lo=0.0, lo_open=False)
    groups = [run_group("io-ic", 0.0, 2.0, kd, realisation), run_group("fo-ic", 0.0, params.alpha, kd, realisation)]
    return simulate_batch(groups, params=params, t_end=t_end, **options)


def fig3_scenario(orders=(1.1, 1.3, 1.5, 1.7, 1.9), sigma=None, t_end=5.0, realisation="gl", params=None,
                  scenario=None, **options):
    """Fig. 3: FO-AIC for several orders and IO-AIC, for constant, slope and sine desired force.

    Paper: Fig. 3

    Parameters
    ----------
    orders : sequence of float
        The FO orders alpha of the FO-AIC runs.
    sigma : float
        Update rate, >= 0.
    t_end : float
        Duration in s, > 0.
    realisation : {"gl", "oustaloup", "beta_mapped", "eq10", "lubich2", "lubich3"}
        FO impedance realisation (FO controllers only).
    **options
        Passed to :func:`foanalysis.paper.simulation.loop.simulate_batch`.
    params : ImpedanceParams, optional
        The impedance; the paper's by default.
    scenario : ContactScenario, optional
        The contact scenario (``sigma_max`` is the default ``sigma``); the paper's by default.

    Returns
    -------
    dict
        ``{"step": ContactResult, "slope": ..., "sine": ...}``; in each result the first
        ``len(orders)`` runs are FO-AIC (one per order), the last is IO-AIC.  ``sigma`` defaults to
    ``scenario.sigma_max``.
    """
    params, scenario, sigma, _, _ = _defaults(params, scenario, sigma, None, None)
    a = check_batch("orders", orders)
    out = {}
    for f in ("step", "slope", "sine"):
        groups = [run_group("fo-aic", sigma, a, 0.0, realisation), run_group("io-aic", sigma, 2.0, 0.0, realisation)]
        out[f] = simulate_batch(groups, params=params, scenario=scenario, force=f, t_end=t_end, **options)
    return out


def fig9_scenario(sigma=None, t_end=10.0, realisation="gl", k_d=None, params=None, scenario=None, alpha=None,
                  **options):
    """Fig. 9: IO-IC, Fuzzy-IO-AIC, FO-IC, Fuzzy-FO-AIC with the stiffness step at 4 s and the rise over 6-8 s.

    ``sigma``, ``alpha``, ``k_d`` default to ``scenario.sigma_max``, ``params.alpha``, ``params.k_d``.

    Paper: Fig. 9

    Parameters
    ----------
    sigma : float, optional
        ``sigma_max`` of the fuzzy controllers, >= 0.
    t_end : float
        Duration in s, > 0.
    realisation : {"gl", "oustaloup", "beta_mapped", "eq10", "lubich2", "lubich3"}
        FO impedance realisation (FO controllers only).
    k_d : float, optional
        Elastic term of IO-IC and FO-IC in N/m.
    params : ImpedanceParams, optional
        The impedance; the paper's by default.
    scenario : ContactScenario, optional
        The contact scenario; the paper's by default.
    alpha : float, optional
        FO order of FO-IC and Fuzzy-FO-AIC.
    **options
        Passed to :func:`foanalysis.paper.simulation.loop.simulate_batch`.

    Returns
    -------
    dict
        ``{"step": ContactResult, "ramp": ContactResult}``.
    """
    params, scenario, sigma, alpha, k_d = _defaults(params, scenario, sigma, alpha, k_d)
    names = ("io-ic", "fuzzy-io-aic", "fo-ic", "fuzzy-fo-aic")
    out = {}
    for env in ("step", "ramp"):
        groups = [run_group(c, sigma, alpha, k_d, realisation) for c in names]
        out[env] = simulate_batch(groups, params=params, scenario=scenario, environment=env, t_end=t_end, **options)
    return out


def paper_numbers(controller):
    """The paper's Fig. 7/8 numbers for ``controller`` (empty dict if none).

    Parameters
    ----------
    controller : str
        A controller name (:data:`CONTROLLER_NAMES`).
    """
    return dict(PAPER_NUMBERS.get(get_controller(controller).name, {}))

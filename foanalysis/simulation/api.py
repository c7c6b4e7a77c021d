"""Public entry points: one controller (one run or a batch), the six-controller comparison
(Fig. 7/8), and the scenario helpers for Fig. 3 and Fig. 9."""
import warnings

import numpy as np

from ..bounds import sigma_bound_derived, sigma_bound_printed
from ..errors import ParameterError, StabilityWarning, check_positive
from ..params import ContactScenario, ImpedanceParams
from .controllers import CONTROLLER_NAMES, DEFAULT_K_D, PAPER_NUMBERS, get_controller
from .impedance_filters import REALISATIONS
from .loop import RunGroup, simulate_batch

__all__ = ["simulate_contact", "compare_controllers", "fig3_scenario", "fig9_scenario", "kd_sweep"]


def _as_batch(name, value, lo=None):
    arr = np.atleast_1d(np.asarray(value, dtype=float)).ravel()
    if arr.size == 0:
        raise ParameterError(f"{name} must be a number or a non-empty list of numbers, got {value!r}")
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"{name} must be finite, got {arr[~np.isfinite(arr)][0]}")
    if lo is not None and np.any(arr < lo):
        raise ParameterError(f"{name} must be in [{lo:g}, inf), got {arr[arr < lo][0]:g}")
    return arr


def _group(controller, sigma, alpha, k_d, realisation):
    spec = get_controller(controller)
    if realisation not in REALISATIONS:
        raise ParameterError(f"realisation must be one of {', '.join(REALISATIONS)}, got {realisation!r}")
    s, a, kd = np.broadcast_arrays(_as_batch("sigma", sigma, 0.0), _as_batch("alpha", alpha),
                                   _as_batch("k_d", k_d, 0.0))
    if spec.fractional and (np.any(a <= 1.0) or np.any(a > 2.0)):
        raise ParameterError(f"alpha must be in (1, 2] for the FO controllers, got {a[(a <= 1) | (a > 2)][0]:g}")
    return RunGroup(spec.name, realisation, s.astype(float).copy(), a.astype(float).copy(), kd.astype(float).copy())


def _warn_bounds(groups, params, scenario):
    """Warn when an eq. 10 FO-AIC run is predicted unstable by the exact sampled-data bound.

    The bounds (printed eq. 20, corrected derivation, exact ZOH) are derived for the eq. 10 filter
    with ideal tracking and constant ``k_e`` (the mean stiffness is used); they say nothing about
    the GL, Oustaloup or beta-mapped realisations, so those runs are not warned about.
    """
    from ..stability import critical_sigma

    for g in groups:
        spec = get_controller(g.controller)
        if not (spec.adaptive and spec.fractional and g.realisation == "eq10"):
            continue
        beta = g.alpha - 1.0
        exact = np.asarray(critical_sigma(beta, scenario.T, params.m_d, params.b_d, scenario.k_e), dtype=float)
        derived = sigma_bound_derived(beta, scenario.T, params.m_d, params.b_d)
        printed = sigma_bound_printed(beta, scenario.T, params.m_d, params.b_d)
        exact, derived, printed = np.broadcast_arrays(exact, derived, printed)
        over = g.sigma >= exact
        if over.any():
            i = int(np.argmax(over))
            warnings.warn(
                f"sigma={g.sigma[i]:g} for {spec.name} (eq10) is at or above the exact sampled-data bound "
                f"{exact[i]:.4g} (k_e={scenario.k_e:g}; corrected derivation {derived[i]:.4g}, eq. 20 as printed "
                f"{printed[i]:.4g}) for beta={beta[i]:g}, T={scenario.T:g}; the loop is predicted unstable",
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


def simulate_contact(controller="fo-aic", sigma=0.05, realisation="gl", environment="paper", force="step",
                     t_end=10.0, alpha=None, k_d=DEFAULT_K_D, params=None, scenario=None, T=None, **options):
    """Simulate one controller of Sec. 4.1 for one parameter set or a batch.

    Paper: eq. 11, Fig. 6

    Parameters
    ----------
    controller : str
        One of :data:`foanalysis.simulation.CONTROLLER_NAMES` (``io-ic``, ``io-aic``,
        ``fuzzy-io-aic``, ``fo-ic``, ``fo-aic``, ``fuzzy-fo-aic``).
    sigma : float or array_like
        Update rate of eq. 11 (``sigma_max`` for the fuzzy controllers), >= 0; ignored by the
        ``-ic`` controllers.  Arrays make a batch (broadcast with ``alpha`` and ``k_d``).
    realisation : {"gl", "oustaloup", "beta", "eq10"}
        FO impedance realisation (FO controllers only).
    environment : {"paper", "step", "ramp", "constant"}
    force : {"step", "slope", "sine"}
    t_end : float
        Duration in s, > 0.
    alpha : float or array_like, optional
        FO order (default ``params.alpha`` = 1.3, ``beta = 0.3``).
    k_d : float or array_like
        Elastic term of the ``-ic`` controllers, default ``b_d^2/(4 m_d) = 484 N/m``.
    params : ImpedanceParams, optional
    scenario : ContactScenario, optional
    T : float, optional
        Sample period override (> 0).
    **options
        Passed to :func:`foanalysis.simulation.loop.simulate_batch` (``inner``, ``approach``,
        ``ideal_tracking``, ``friction``, ``unilateral``, ``memory``, ``fuzzy_options``, ...).

    Returns
    -------
    ContactResult

    Raises
    ------
    ParameterError
        Negative sigma, T <= 0, t_end <= 0, unknown controller/realisation/profile.

    Warns
    -----
    StabilityWarning
        If sigma of an FO adaptive controller realised by eq. 10 is at or above the exact sampled-data
        bound of :func:`foanalysis.stability.critical_sigma` (mean ``k_e``).
    """
    params = ImpedanceParams() if params is None else params
    scenario = ContactScenario() if scenario is None else scenario
    if T is not None:
        scenario = scenario.replace(T=check_positive("T", T))
    check_positive("t_end", t_end)
    alpha = params.alpha if alpha is None else alpha
    groups = [_group(controller, sigma, alpha, k_d, realisation)]
    _warn_bounds(groups, params, scenario)
    return _warn_diverged(simulate_batch(groups, params=params, scenario=scenario, environment=environment,
                                         force=force, t_end=t_end, **options))


def compare_controllers(sigma=0.05, realisation="gl", environment="paper", force="step", t_end=10.0,
                        controllers=CONTROLLER_NAMES, alpha=None, k_d=DEFAULT_K_D, params=None, scenario=None,
                        **options):
    """Run the six controllers in one batch (Fig. 7 transient, Fig. 8 steady state).

    ``sigma`` is the constant update rate of IO-AIC/FO-AIC and ``sigma_max`` of the fuzzy ones
    (paper: 0.05, the top of its range ``0 <= sigma <= 0.05``).  Returns a
    :class:`ContactResult` with one run per controller, in the order of ``controllers``; the
    paper's printed numbers are in :data:`foanalysis.simulation.PAPER_NUMBERS`.

    Paper: Fig. 7, Fig. 8

    Parameters
    ----------
    sigma : float
        Update rate of IO-AIC/FO-AIC and ``sigma_max`` of the fuzzy controllers, >= 0.
    realisation : {"gl", "oustaloup", "beta", "eq10", "lubich2", "lubich3"}
        FO impedance realisation (FO controllers only).
    environment : {"paper", "step", "ramp", "constant"}
        Stiffness profile (:mod:`foanalysis.simulation.environment`).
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
        Passed to :func:`foanalysis.simulation.loop.simulate_batch`.
    """
    params = ImpedanceParams() if params is None else params
    scenario = ContactScenario() if scenario is None else scenario
    check_positive("t_end", t_end)
    alpha = params.alpha if alpha is None else alpha
    groups = [_group(c, sigma, alpha, k_d, realisation) for c in controllers]
    _warn_bounds(groups, params, scenario)
    return _warn_diverged(simulate_batch(groups, params=params, scenario=scenario, environment=environment,
                                         force=force, t_end=t_end, **options))


def kd_sweep(k_d_values=(50.0, 100.0, 250.0, DEFAULT_K_D, 1000.0, 2000.0), t_end=10.0, realisation="gl", **options):
    """IO-IC and FO-IC for several ``k_d`` in one batch: how overshoot and steady error move with ``k_d``.

    By eq. 4 (ideal tracking, constant ``k_e``) the steady error is ``-k_d F_d / (k_d + k_e)``.

    Paper: eq. 4

    Parameters
    ----------
    k_d_values : sequence of float
        The elastic terms swept, N/m, >= 0.
    t_end : float
        Duration in s, > 0.
    realisation : {"gl", "oustaloup", "beta", "eq10", "lubich2", "lubich3"}
        FO impedance realisation (FO controllers only).
    **options
        Passed to :func:`foanalysis.simulation.loop.simulate_batch`.
    """
    kd = _as_batch("k_d", k_d_values, 0.0)
    groups = [_group("io-ic", 0.0, 2.0, kd, realisation), _group("fo-ic", 0.0, 1.3, kd, realisation)]
    return simulate_batch(groups, t_end=t_end, **options)


def fig3_scenario(orders=(1.1, 1.3, 1.5, 1.7, 1.9), sigma=0.05, t_end=5.0, realisation="gl", **options):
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
    realisation : {"gl", "oustaloup", "beta", "eq10", "lubich2", "lubich3"}
        FO impedance realisation (FO controllers only).
    **options
        Passed to :func:`foanalysis.simulation.loop.simulate_batch`.

    Returns
    -------
    dict
        ``{"step": ContactResult, "slope": ..., "sine": ...}``; in each result the first
        ``len(orders)`` runs are FO-AIC (one per order), the last is IO-AIC.
    """
    a = _as_batch("orders", orders)
    out = {}
    for f in ("step", "slope", "sine"):
        groups = [_group("fo-aic", sigma, a, 0.0, realisation), _group("io-aic", sigma, 2.0, 0.0, realisation)]
        out[f] = simulate_batch(groups, force=f, t_end=t_end, **options)
    return out


def fig9_scenario(sigma=0.05, t_end=10.0, realisation="gl", k_d=DEFAULT_K_D, **options):
    """Fig. 9: IO-IC, Fuzzy-IO-AIC, FO-IC, Fuzzy-FO-AIC with the stiffness step at 4 s and the rise over 6-8 s.

    Paper: Fig. 9

    Parameters
    ----------
    sigma : float
        ``sigma_max`` of the fuzzy controllers, >= 0.
    t_end : float
        Duration in s, > 0.
    realisation : {"gl", "oustaloup", "beta", "eq10", "lubich2", "lubich3"}
        FO impedance realisation (FO controllers only).
    k_d : float
        Elastic term of IO-IC and FO-IC in N/m.
    **options
        Passed to :func:`foanalysis.simulation.loop.simulate_batch`.

    Returns
    -------
    dict
        ``{"step": ContactResult, "ramp": ContactResult}``.
    """
    names = ("io-ic", "fuzzy-io-aic", "fo-ic", "fuzzy-fo-aic")
    out = {}
    for env in ("step", "ramp"):
        groups = [_group(c, sigma, 1.3, k_d, realisation) for c in names]
        out[env] = simulate_batch(groups, environment=env, t_end=t_end, **options)
    return out


def paper_numbers(controller):
    """The paper's Fig. 7/8 numbers for ``controller`` (empty dict if none).

    Parameters
    ----------
    controller : str
        A controller name (:data:`CONTROLLER_NAMES`).
    """
    return dict(PAPER_NUMBERS.get(get_controller(controller).name, {}))

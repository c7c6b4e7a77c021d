"""The paper's analyses for the study engine (:mod:`foanalysis.studies`), registered when this module is
imported (the engine finds it through the ``foanalysis.analyses`` entry point of ``pyproject.toml``).

``stability``  exact sampled-data loop of eq. 10-11 (:func:`foanalysis.paper.sampled_data.spectral_radius`,
               :func:`foanalysis.paper.sampled_data.critical_sigma`) and the printed / corrected eq. 20
               bounds (:mod:`foanalysis.paper.bounds`).  A few microseconds per point.
``contact``    the contact simulator of Sec. 4.1 (:func:`foanalysis.paper.simulation.loop.simulate_batch`,
               per-run ``m_d, b_d, m, m_hat, c_v, F_c, k_e``) and its force metrics
               (:mod:`foanalysis.paper.simulation.metrics`).  Milliseconds per point.
``margins``    margins, peaks and the closed-loop H2 norm of the contact open loop ``k_e Y(s)``,
               ``Y = 1/(m_d s^alpha + b_d s)`` (:func:`foanalysis.analysis.margins.stability_margins`).
               About 10-20 ms per point.
``quadruped``  the quadruped of Sec. 4.2 (:func:`foanalysis.paper.quadruped.run.run_quadruped`): contact
               softness, gait period, PD gain scale or the FO impedance's parameters against the
               stance peaks, balance, tracking and falls.  About t_end / 12 s per point.
"""
import math
from dataclasses import replace

import numpy as np

from ..errors import ParameterError
from ..studies.analyses import (MARGIN_FIELDS, Analysis, Output, Param, as_flag, choice, margin_numbers,
                                margin_outputs, positive, register_analysis)
from ..time.weights import SCHEMES
from .params import PAPER_DEFAULT as _P, PAPER_SCENARIO as _S, QUADRUPED_IMPEDANCE
from .simulation.controllers import CONTROLLER_NAMES

__all__ = ["STABILITY", "CONTACT", "MARGINS", "QUADRUPED"]


# --------------------------------------------------------------------------- stability
def _stability_compute(options, c):
    from .bounds import sigma_bound_derived, sigma_bound_printed
    from .sampled_data import critical_sigma, spectral_radius

    beta = c["alpha"] - 1.0
    method, update = options["method"], options["update"]
    rho = np.asarray(spectral_radius(c["sigma"], beta, c["T"], c["m_d"], c["b_d"], c["k_e"],
                                     method=method, update=update), dtype=float)
    crit = np.asarray(critical_sigma(beta, c["T"], c["m_d"], c["b_d"], c["k_e"], method=method, update=update),
                      dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        margin = np.where(c["sigma"] > 0, crit / c["sigma"], np.inf)
    return {
        "spectral_radius": rho,
        "stable": as_flag(rho < 1.0),
        "critical_sigma": crit,
        "sigma_margin": margin,
        "printed_bound": np.asarray(sigma_bound_printed(beta, c["T"], c["m_d"], c["b_d"]), dtype=float),
        "derived_bound": np.asarray(sigma_bound_derived(beta, c["T"], c["m_d"], c["b_d"]), dtype=float),
    }



def _stability_cost(options):
    return 6e-6, 2e-3, 2_000



STABILITY = Analysis(
    name="stability",
    doc="exact sampled-data stability of eq. 10-11 and the sigma bounds",
    params={p.name: p for p in (
        Param("sigma", _S.sigma_max, -1e6, 1e6, lo_open=False, hi_open=False, doc="update rate of eq. 11"),
        Param("alpha", _P.alpha, 1.0, 2.0, doc="FO order, beta = alpha - 1 in (0, 1)"),
        Param("T", _S.dt, 0.0, doc="sample period, s"),
        Param("m_d", _P.m_d, 0.0, doc="desired mass"),
        Param("b_d", _P.b_d, 0.0, doc="desired damping, N s/m"),
        Param("k_e", _S.k_e, 0.0, doc="environment stiffness, N/m"),
    )},
    options={"method": ("zoh", choice("method", ("zoh", "tustin", "backward_euler", "forward_euler"))),
             "update": ("previous", choice("update", ("previous", "current")))},
    outputs={o.name: o for o in (
        Output("spectral_radius", "max", "max |z| of the closed loop (< 1 stable)"),
        Output("stable", "", "spectral radius < 1", flag=True),
        Output("critical_sigma", "min", "exact critical sigma (stable for 0 < sigma < it)"),
        Output("sigma_margin", "min", "critical_sigma / sigma (> 1 stable)"),
        Output("printed_bound", "", "eq. 20 as printed"),
        Output("derived_bound", "", "eq. 20 corrected"),
    )},
    compute=_stability_compute,
    cost=_stability_cost,
    chunk_points=200_000,
)



# --------------------------------------------------------------------------- contact
CONTACT_PER_RUN = ("m_d", "b_d", "m", "m_hat", "c_v", "F_c", "k_e")



_METRICS = ("peak_N", "overshoot_N", "settling_time_s", "steady_state_error_N", "stable", "diverged",
            "contact_lost", "oscillating", "growth_rate")



def _contact_compute(options, c):
    from .params import ContactScenario
    from .simulation.api import run_group
    from .simulation.loop import simulate_batch

    scenario = ContactScenario(dt=options["T"])
    groups = [run_group(options["controller"], c["sigma"], c["alpha"], c["k_d"], options["realisation"])]
    # Every per-run value is passed as a column, swept or not, so a point's result does not depend
    # on which of its parameters happened to be swept.
    res = simulate_batch(groups, scenario=scenario, environment=options["environment"], force=options["force"],
                         t_end=options["t_end"], memory=options["memory"],
                         per_run={k: c[k] for k in CONTACT_PER_RUN})
    out = {k: np.asarray(res.metrics[k], dtype=float) for k in _METRICS}
    out["sigma_margin"] = _sigma_margin(c, options["T"])
    return out



def _sigma_margin(c, T):
    """Exact sampled-data critical sigma of eq. 10-11 at the run's mean k_e over its sigma (NaN
    where the model does not apply: alpha = 2, the IO controllers)."""
    from .sampled_data import critical_sigma

    ok = (c["alpha"] > 1.0) & (c["alpha"] < 2.0)
    beta = np.where(ok, c["alpha"] - 1.0, 0.5)
    crit = np.asarray(critical_sigma(beta, T, c["m_d"], c["b_d"], c["k_e"]), dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(ok, np.where(c["sigma"] > 0, crit / c["sigma"], np.inf), np.nan)



def _contact_cost(options):
    n = options["t_end"] / options["T"]
    hist = n * 2e-9 if options["realisation"] in ("gl", "lubich2", "lubich3") and options["memory"] is None else 0.0
    # python loop over time (fixed per chunk) + numpy work per point and step; traces, history
    # and weights of B runs: ~8 arrays of n float64 per point
    return n * (4e-6 + hist), n * 1.2e-3, int(64 * n) + 4096



CONTACT = Analysis(
    name="contact",
    doc="contact simulation of Sec. 4.1 and its force metrics",
    params={p.name: p for p in (
        Param("sigma", _S.sigma_max, 0.0, lo_open=False, doc="update rate of eq. 11 (sigma_max for fuzzy)"),
        Param("alpha", _P.alpha, 1.0, 2.0, hi_open=False, doc="FO order"),
        Param("k_d", _P.k_d, 0.0, lo_open=False, doc="elastic term of the -ic controllers, N/m"),
        Param("m_d", _P.m_d, 0.0, doc="desired mass"),
        Param("b_d", _P.b_d, 0.0, doc="desired damping, N s/m"),
        Param("k_e", _S.k_e, 0.0, doc="mean environment stiffness, N/m (scales the profile)"),
        Param("m", _S.m, 0.0, doc="true robot mass, kg"),
        Param("m_hat", _S.m_hat, 0.0, doc="model mass of the inner servo, kg"),
        Param("c_v", _S.c_v, 0.0, lo_open=False, doc="viscous friction, N s/m"),
        Param("F_c", _S.F_c, 0.0, lo_open=False, doc="Coulomb friction, N"),
    )},
    options={
        "controller": ("fo-aic", choice("controller", CONTROLLER_NAMES)),
        # "beta": the deprecated name of "beta_mapped" (accepted, with a DeprecationWarning from the simulator)
        "realisation": ("gl", choice("realisation", ("gl", "oustaloup", "beta_mapped", "eq10", "lubich2", "lubich3",
                                                      "beta"))),
        "environment": ("paper", choice("environment", ("paper", "step", "ramp", "constant"))),
        "force": ("step", choice("force", ("step", "slope", "sine"))),
        "t_end": (4.0, positive("t_end")),
        "T": (_S.dt, positive("T")),
        "memory": (None, positive("memory", allow_none=True, integer=True)),
    },
    outputs={o.name: o for o in (
        Output("peak_N", "max", "maximum contact force"),
        Output("overshoot_N", "max", "overshoot above f_d in the first 2 s"),
        Output("settling_time_s", "max", "2 % settling time (NaN: never)"),
        Output("steady_state_error_N", "max", "RMS force error over the last 2 s"),
        Output("stable", "", "neither diverged nor lost contact", flag=True),
        Output("diverged", "", "stopped: state left the physical range", flag=True),
        Output("contact_lost", "", "force fell to zero after contact", flag=True),
        Output("oscillating", "", "sustained oscillation in the steady window", flag=True),
        Output("growth_rate", "max", "log growth of the deviation, 1/s"),
        Output("sigma_margin", "min", "exact sampled-data critical sigma (eq. 10-11, mean k_e) / sigma"),
    )},
    compute=_contact_compute,
    cost=_contact_cost,
    chunk_points=256,
    default_outputs=("peak_N", "overshoot_N", "settling_time_s", "steady_state_error_N", "stable"),
)



def _margins_compute(options, c, outputs=None):
    from ..analysis.norms import h2_norm
    from .impedance import fo_admittance_system
    from .params import ImpedanceParams

    names = [n for n, *_ in MARGIN_FIELDS] + ["h2_closed_loop"]
    want_h2 = outputs is None or "h2_closed_loop" in outputs  # ~20 % of a point's time: only when asked
    out = {k: np.full(c["alpha"].size, np.nan) for k in names}
    # No batched kernel exists for FO margins: one system per point (see the module docstring).
    for i in range(c["alpha"].size):
        p = ImpedanceParams(m_d=float(c["m_d"][i]), b_d=float(c["b_d"][i]), alpha=float(c["alpha"][i]))
        L = float(c["k_e"][i]) * fo_admittance_system(p)
        nums, _ = margin_numbers(L)
        if want_h2:
            nums["h2_closed_loop"] = h2_norm(L.feedback()) if nums["stable"] == 1.0 else math.inf
        else:
            nums["h2_closed_loop"] = math.nan
        for k in names:
            out[k][i] = nums[k]
    return out



MARGINS = Analysis(
    name="margins",
    doc="margins, sensitivity peaks and closed-loop norms of the contact open loop k_e / (m_d s^alpha + b_d s)",
    params={p.name: p for p in (
        Param("alpha", _P.alpha, 0.0, 2.0, hi_open=False, doc="FO order"),
        Param("m_d", _P.m_d, 0.0, doc="desired mass"),
        Param("b_d", _P.b_d, 0.0, doc="desired damping, N s/m"),
        Param("k_e", _S.k_e, 0.0, doc="environment stiffness, N/m"),
    )},
    options={},
    outputs=margin_outputs((Output("h2_closed_loop", "max", "H2 norm of the contact loop k_e Y / (1 + k_e Y) "
                                                          "(inf when unstable)"),)),
    compute=_margins_compute,
    # measured: ~10-20 ms per point after the first (imports); the per-chunk cost is the loop's
    cost=lambda options: (0.03, 0.01, 200_000),
    chunk_points=64,
    batched=False,
    # the outputs it had before delay_margin_s and h2_closed_loop: a stored study that lists none
    # keeps its fingerprint, so it resumes
    default_outputs=("stable", "phase_margin_deg", "gain_margin", "peak_sensitivity",
                     "peak_complementary_sensitivity", "bandwidth"),
    takes_outputs=True,
)



# --------------------------------------------------------------------------- quadruped
# (output, worst direction, doc, flag): the walk metrics of foanalysis.paper.quadruped.run
QUADRUPED_FIELDS = (
    ("mean_stance_peak", "max", "mean of the stance force peaks while trotting, N (Sec. 4.2: 'below 50')", False),
    ("peak_force", "max", "largest foot force while trotting, N", False),
    ("landing_peak_N", "max", "largest foot force of the drop, N", False),
    ("landing_settle_time_s", "max", "time from touch-down until the total foot force stays within 10 % of the "
                                     "weight (NaN: not settled before walking starts), s", False),
    ("weight_balance", "", "mean vertical contact force / weight while trotting (1 = carried)", False),
    ("contacts_per_stance", "max", "mean contact episodes per stance (1 = no bounce)", False),
    ("tracking_rms", "max", "free-air foot tracking RMS, m", False),
    ("walk_distance_m", "min", "distance walked, m", False),
    ("pitch_max_abs_rad", "max", "largest |pitch| while trotting, rad", False),
    ("fell", "", "the robot fell (trunk height or attitude out of range)", True),
    ("trunk_contact", "", "the trunk touched the ground", True),
    ("knee_torque_rate_rms", "max", "RMS rate of the knee torques while trotting, N m/s (Sec. 4.2: 'smoother joint "
                                    "output')", False),
    ("hip_torque_rate_rms", "max", "RMS rate of the hip torques while trotting, N m/s", False),
)
# outputs nested in the walk metrics: output -> (metric, joint)
_NESTED = {"knee_torque_rate_rms": ("walking_torque_rate_rms_Nm_per_s", "knee"),
           "hip_torque_rate_rms": ("walking_torque_rate_rms_Nm_per_s", "hip")}



def _quadruped_compute(options, c):
    from .quadruped.controllers import PD_KD, PD_KP
    from .quadruped.gait import TrotGait
    from .quadruped.run import DEFAULT_SOLREF, run_quadruped

    n = c["period"].size
    out = {k: np.full(n, np.nan) for k, *_ in QUADRUPED_FIELDS}
    fo = options["controller"] == "fo"
    for i in range(n):  # one MuJoCo walk per point: a walk has no batched form
        kw = {"solref": (float(c["solref_timeconst"][i]), DEFAULT_SOLREF[1]),
              "gait": TrotGait(period=float(c["period"][i])),
              "drop_height": float(c["drop_height"][i])}
        if fo:
            kw["fo_params"] = {k: float(c[k][i]) for k in ("alpha", "m_d", "b_d", "k_d")}
        else:
            scale = float(c["pd_gain_scale"][i])
            kw["pd_gains"] = (PD_KP * scale, PD_KD * scale)
        m = run_quadruped(options["controller"], t_end=options["t_end"], model=options["model"],
                          fo_scheme=options["fo_scheme"], **kw).metrics
        for k, *_ in QUADRUPED_FIELDS:
            v = (m.get(_NESTED[k][0]) or {}).get(_NESTED[k][1]) if k in _NESTED else m.get(k)
            out[k][i] = np.nan if v is None else float(v)
    return out



def _quadruped_cost(options):
    # measured: a planar walk runs at ~13-19x real time, the 3d one at ~9-10x (benchmarks/bench_quadruped.py)
    rtf = 9.0 if options["model"] == "3d" else 12.0
    return options["t_end"] / rtf, 0.05, 400_000



def _t_end_walk(value):
    from ..errors import check_range

    return check_range("t_end", value, 2.0, 60.0, lo_open=False, hi_open=False,
                       why="s: the drop, 1 s of settling and at least one trot cycle")



# the parameters each controller reads: a study that sweeps one the controller ignores is refused
QUADRUPED_COMMON = ("solref_timeconst", "period", "drop_height")



QUADRUPED_OWN = {"pd": ("pd_gain_scale",), "fo": ("alpha", "m_d", "b_d", "k_d")}



def _quadruped_for(options):
    keep = QUADRUPED_COMMON + QUADRUPED_OWN[options["controller"]]
    return replace(QUADRUPED, params={n: p for n, p in QUADRUPED.params.items() if n in keep}, specialise=None)



def _quadruped_check(options, values):
    # the trot is at full stride from t_walk + one ramp cycle = 1 + period; the walk metrics need
    # at least one full cycle after that
    period = float(np.max(values["period"]))
    need = 1.0 + 2.0 * period
    if options["t_end"] < need:
        raise ParameterError(f"t_end must be at least 1 + 2 period = {need:g} s for period = {period:g} s "
                             f"(the ramp to full stride and one full trot cycle), got {options['t_end']:g}")



QUADRUPED = Analysis(
    name="quadruped",
    doc="the quadruped of Sec. 4.2 on MuJoCo (drop, settle, trot): contact peaks, balance, tracking, falls",
    params={p.name: p for p in (
        Param("solref_timeconst", 0.005, 0.002, 1.0, lo_open=False, hi_open=False,
              doc="MuJoCo contact time constant, s (>= 2 physics steps)"),
        Param("period", 0.5, 0.2, 5.0, lo_open=False, hi_open=False, doc="trot period, s"),
        Param("drop_height", 0.1, 0.0, 0.5, lo_open=False, hi_open=False, doc="gap at release, m"),
        Param("pd_gain_scale", 1.0, 0.0, doc="both PD gains scaled (controller = pd)"),
        Param("alpha", QUADRUPED_IMPEDANCE.alpha, 1.0, 2.0, hi_open=False, doc="FO order (controller = fo)"),
        Param("m_d", QUADRUPED_IMPEDANCE.m_d, 0.0, doc="desired mass (controller = fo)"),
        Param("b_d", QUADRUPED_IMPEDANCE.b_d, 0.0, lo_open=False, doc="desired damping, N s/m (controller = fo)"),
        Param("k_d", QUADRUPED_IMPEDANCE.k_d, 0.0, lo_open=False, doc="desired stiffness, N/m (controller = fo)"),
    )},
    options={"controller": ("fo", choice("controller", ("pd", "fo"))),
             "model": ("planar", choice("model", ("planar", "3d"))),
             "t_end": (3.0, _t_end_walk),
             "fo_scheme": ("gl", choice("fo_scheme", tuple(SCHEMES)))},
    outputs={o.name: o for o in (Output(n, worse, doc, flag=flag) for n, worse, doc, flag in QUADRUPED_FIELDS)},
    compute=_quadruped_compute,
    cost=_quadruped_cost,
    chunk_points=4,
    batched=False,
    default_outputs=("mean_stance_peak", "peak_force", "weight_balance", "tracking_rms", "fell"),
    specialise=_quadruped_for,
    check_values=_quadruped_check,
)

for _analysis in (STABILITY, CONTACT, MARGINS, QUADRUPED):
    register_analysis(_analysis)
from . import space_analysis  # noqa: E402,F401 (registers contact_unknowns)

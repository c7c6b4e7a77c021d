"""``contact_unknowns``: the six controllers of Sec. 4.1 at one setting of the unknowns per point, for
the study engine (:mod:`foanalysis.studies`; registered when :mod:`foanalysis.paper.studies` is
imported).

A point of the study is one setting of the numeric unknowns of :mod:`.unknowns` -- inner-loop
bandwidth, ``k_d``, the adaptive law (``eq11`` = 1: the factor beta(1-beta) of eq. 11 on the
update rate, 0: the gain of eq. 7), the high stiffness of Fig. 9 -- and simulates all six controllers
there, so the claims that compare controllers read one point.  The choices between models (FO and
IO realisations, environment, run length, hence the steady window, the fuzzy rows' defuzzification)
are options: one study each.

Outputs are ``<controller>_<metric>`` (``io_aic_overshoot_N``): overshoot, steady RMS and peak
error over the last 2 s, stable / oscillating flags, and for the Fig. 9 profiles the settling time
after the 4 s step and the detrended peak-to-peak force over 6-8 s and 7.5-8 s.
"""
import numpy as np

from ..studies.analyses import Analysis, Output, Param, as_flag, choice, positive, register_analysis
from .claims import FIG9_DWELL_S, FIG9_RAMP_S, FIG9_SETTLE_BAND_N, FIG9_SETTLE_UNTIL_S, FIG9_STEP_S
from .params import PAPER_DEFAULT as _P, PAPER_SCENARIO as _S
from .simulation.controllers import CONTROLLER_NAMES, get_controller

__all__ = ["CONTACT_UNKNOWNS", "AIC_UNKNOWNS", "METRICS", "AIC_METRICS", "output_name", "EQ11_FACTOR"]

# eq. 11's factor at the paper's order (beta = 0.3): the IO rows borrow it, as the report always did
EQ11_FACTOR = _P.beta * (1.0 - _P.beta)
# metric -> doc, worst direction, flag
METRICS = {
    "overshoot_N": ("overshoot above f_d in the first 2 s, N", "max", False),
    "steady_rms_N": ("RMS force error over the last 2 s, N", "max", False),
    "steady_peak_N": ("largest |force error| over the last 2 s, N", "max", False),
    "stable": ("neither diverged nor lost contact", "", True),
    "oscillating": ("sustained oscillation in the steady window", "", True),
    "settle_s": ("time after the 4 s step until within 5 % of F_d up to 6 s (NaN: never), s", "max", False),
    "p2p_ramp_N": ("detrended peak-to-peak force over 6-8 s, N", "max", False),
    "p2p_resid_N": ("detrended peak-to-peak force over 7.5-8 s, N", "max", False),
}


def output_name(controller, metric):
    """The output of ``metric`` for ``controller`` (``"io_aic_overshoot_N"``).

    Parameters
    ----------
    controller : str
        A controller name.
    metric : str
        A key of :data:`METRICS`.
    """
    return f"{controller.replace('-', '_')}_{metric}"


def _row_of(controller, fo_real, io_real):
    """(simulated controller, realisation, alpha or None) of one of the six rows."""
    spec = get_controller(controller)
    if spec.fractional:
        return controller, fo_real, None
    if io_real == "gl":  # the same GL scheme as the FO rows at alpha = 2: the IO impedance by GL
        return controller.replace("io-", "fo-"), "gl", 2.0
    return controller, "gl", None  # the simulator realises IO rows by exact ZOH whatever the realisation


def _compute(options, c):
    from .simulation.api import run_group
    from .simulation.loop import simulate_batch
    from .simulation.metrics import settle_after, window_stats

    n = c["sigma"].size
    out = {output_name(k, m): np.full(n, np.nan) for k in CONTROLLER_NAMES for m in METRICS}
    # the profile is per batch (one batch per k_high); the servo gains go per run
    for k_high in np.unique(c["k_high"]):
        idx = np.flatnonzero(c["k_high"] == k_high)
        w = c["inner_bandwidth"][idx]
        groups = []
        for name in CONTROLLER_NAMES:
            sim, real, a2 = _row_of(name, options["fo_realisation"], options["io_realisation"])
            spec = get_controller(sim)
            own_law = spec.fractional and real == "eq10"  # the eq. 10 filter's law is eq. 11 already
            factor = np.where((c["eq11"][idx] > 0.5) & spec.adaptive & (not own_law), EQ11_FACTOR, 1.0)
            alpha = c["alpha"][idx] if a2 is None else np.full(idx.size, a2)
            groups.append(run_group(sim, c["sigma"][idx] * factor, alpha, c["k_d"][idx], real))
        gains = {"inner_kp": np.tile(w * w, len(groups)), "inner_kv": np.tile(2.0 * w, len(groups))}
        res = simulate_batch(groups, environment=options["environment"], t_end=options["t_end"], per_run=gains,
                             env_options={"k_high": float(k_high)}, fuzzy_options={"defuzz": options["defuzz"]})
        t_end = options["t_end"]
        steady = window_stats(res.t, res.force, res.f_d, (t_end - 2.0, t_end))
        dev = res.force - res.f_d[None, :]
        extra = {"settle_s": settle_after(res.t, dev, FIG9_STEP_S, min(FIG9_SETTLE_UNTIL_S, t_end), FIG9_SETTLE_BAND_N,
                                          FIG9_DWELL_S) if t_end > FIG9_STEP_S else np.full(len(res.force), np.nan)}
        if t_end >= FIG9_RAMP_S[1]:
            extra["p2p_ramp_N"] = window_stats(res.t, res.force, res.f_d, FIG9_RAMP_S)["p2p_detrended_N"]
            extra["p2p_resid_N"] = window_stats(res.t, res.force, res.f_d,
                                                (FIG9_RAMP_S[1] - 0.5, FIG9_RAMP_S[1]))["p2p_detrended_N"]
        for j, name in enumerate(CONTROLLER_NAMES):
            sl = slice(j * idx.size, (j + 1) * idx.size)
            vals = {"overshoot_N": res.metrics["overshoot_N"][sl], "steady_rms_N": steady["rms_N"][sl],
                    "steady_peak_N": steady["peak_abs_N"][sl], "stable": as_flag(res.metrics["stable"][sl]),
                    "oscillating": as_flag(res.metrics["oscillating"][sl]),
                    **{k: v[sl] for k, v in extra.items()}}
            for m, v in vals.items():
                out[output_name(name, m)][idx] = np.asarray(v, dtype=float)
    return out


def _cost_of(runs):
    """The cost model of ``runs`` contact runs per point."""
    def cost(options):
        n = options["t_end"] / _S.dt
        # the GL rows carry their history (O(n) per step)
        return runs * n * 4e-6, runs * n * (1.2e-3 + 3 * n * 2e-9), int(runs * 64 * n) + 4096
    return cost


# the parameters both analyses share
_BANDWIDTH = Param("inner_bandwidth", 600.0, 0.0, 1500.0, hi_open=False,
                   doc="inner position servo, rad/s (kp = w^2, kv = 2 w)")
_EQ11 = Param("eq11", 0.0, 0.0, 1.0, lo_open=False, hi_open=False,
              doc="1: eq. 11's beta(1-beta) on sigma; 0: eq. 7's gain")


CONTACT_UNKNOWNS = Analysis(
    name="contact_unknowns",
    doc="the six controllers of Sec. 4.1 at one setting of the unstated choices per point (issue 27)",
    params={p.name: p for p in (
        _BANDWIDTH,
        Param("k_d", _P.k_d, 0.0, lo_open=False, doc="elastic term of the -ic controllers, N/m"),
        _EQ11,
        Param("sigma", _S.sigma_max, 0.0, lo_open=False, doc="update rate (sigma_max for fuzzy)"),
        Param("alpha", _P.alpha, 1.0, 2.0, doc="FO order of the FO rows"),
        Param("k_high", 20000.0, 0.0, doc="high stiffness of the Fig. 9 profiles, N/m"),
    )},
    options={
        "fo_realisation": ("gl", choice("fo_realisation", ("gl", "oustaloup", "beta_mapped", "eq10"))),
        "io_realisation": ("zoh", choice("io_realisation", ("zoh", "gl"))),
        "environment": ("paper", choice("environment", ("paper", "step", "ramp", "constant", "fig9"))),
        "t_end": (4.0, positive("t_end")),
        # the fuzzy rows' defuzzification: the text's centre of gravity, or eq. 21's weighted average
        "defuzz": ("centroid", choice("defuzz", ("centroid", "weighted"))),
    },
    outputs={o.name: o for o in (Output(output_name(k, m), worse, doc + f" ({k})", flag=flag)
                                 for k in CONTROLLER_NAMES for m, (doc, worse, flag) in METRICS.items())},
    compute=_compute,
    cost=_cost_of(6),
    chunk_points=128,
)

register_analysis(CONTACT_UNKNOWNS)


# ``aic_unknowns``: FO-AIC alone (and its IO-AIC twin) at one setting of the unknowns per point, with the
# force profile and the environment as options -- the Fig. 3 tracking claim (step, slope and sine force
# over 1-5 s) and the sigma bound against the simulated controller (constant k_e, a sigma grid) read it
AIC_METRICS = {
    "overshoot_N": ("overshoot above f_d in the first 2 s, N", "max", False),
    "track_rms_N": ("RMS force error over the tracking phase (from 1 s to the end of the run), N", "max", False),
    "unstable": ("diverged, lost contact or a growing oscillation (the sigma sweep's test)", "", True),
}
AIC_ROWS = ("fo-aic", "io-aic")


def _aic_compute(options, c):
    from .claims import FIG3_TRACKING_S
    from .simulation.api import run_group
    from .simulation.loop import simulate_batch
    from .simulation.metrics import window_stats
    from .simulation.sweep import run_is_unstable

    rows = AIC_ROWS if options["io_twin"] == "yes" else AIC_ROWS[:1]
    n = c["sigma"].size
    groups = []
    for name in rows:
        sim, real, a2 = _row_of(name, options["fo_realisation"], options["io_realisation"])
        spec = get_controller(sim)
        own_law = spec.fractional and real == "eq10"
        factor = np.where((c["eq11"] > 0.5) & (not own_law), EQ11_FACTOR, 1.0)
        groups.append(run_group(sim, c["sigma"] * factor, c["alpha"] if a2 is None else np.full(n, a2), 0.0, real))
    w = c["inner_bandwidth"]
    res = simulate_batch(groups, environment=options["environment"], force=options["force"], t_end=options["t_end"],
                         per_run={"inner_kp": np.tile(w * w, len(rows)), "inner_kv": np.tile(2.0 * w, len(rows))})
    track = window_stats(res.t, res.force, res.f_d, (FIG3_TRACKING_S[0], options["t_end"]))["rms_N"]
    unst = run_is_unstable(res.metrics, res)
    out = {output_name(k, m): np.full(n, np.nan) for k in AIC_ROWS for m in AIC_METRICS}
    for j, name in enumerate(rows):
        sl = slice(j * n, (j + 1) * n)
        vals = {"overshoot_N": res.metrics["overshoot_N"][sl], "track_rms_N": track[sl], "unstable": as_flag(unst[sl])}
        for m, v in vals.items():
            out[output_name(name, m)] = np.asarray(v, dtype=float)
    return out


AIC_UNKNOWNS = Analysis(
    name="aic_unknowns",
    doc="FO-AIC and its IO-AIC twin at one setting of the unstated choices per point (issue 27: Fig. 3, eq. 20)",
    params={p.name: p for p in (
        _BANDWIDTH,
        _EQ11,
        Param("sigma", _S.sigma_max, 0.0, lo_open=False, doc="update rate"),
        Param("alpha", _P.alpha, 1.0, 2.0, doc="FO order of the FO-AIC row"),
    )},
    options={
        "fo_realisation": ("gl", choice("fo_realisation", ("gl", "oustaloup", "beta_mapped", "eq10"))),
        "io_realisation": ("zoh", choice("io_realisation", ("zoh", "gl"))),
        "environment": ("paper", choice("environment", ("paper", "constant"))),
        "force": ("step", choice("force", ("step", "slope", "sine"))),
        "t_end": (5.0, positive("t_end")),
        "io_twin": ("yes", choice("io_twin", ("yes", "no"))),
    },
    outputs={o.name: o for o in (Output(output_name(k, m), worse, doc + f" ({k})", flag=flag)
                                 for k in AIC_ROWS for m, (doc, worse, flag) in AIC_METRICS.items())},
    compute=_aic_compute,
    cost=_cost_of(2),
    chunk_points=128,
)

register_analysis(AIC_UNKNOWNS)

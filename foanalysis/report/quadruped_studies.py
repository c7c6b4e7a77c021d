"""The quadruped walks of the report, run once on the study engine and cached (issue 27).

Two sections read walks: the quadruped section (its sensitivity study, one setting changed at a time
around the default) and the verdicts over the unknowns (quadruped model x contact softness x trot
period x PD gain scale).  Both read the same cached studies from here, so a walk that both need is
simulated once (:func:`foanalysis.report.study_cache.cached_study` serialises two sections that ask
for the same study at once), and a rerun reads them all.

Every walk is a point of the ``quadruped`` analysis (:mod:`foanalysis.paper.studies`), whose
defaults are those of :func:`foanalysis.paper.quadruped.run.run_quadruped`.
"""
import math

__all__ = ["T_END", "OUTPUTS", "ROW_KEYS", "unknowns_walks", "sensitivity_from_studies"]

T_END = 3.0  # s per walk: the drop, 1 s of settling and at least one full trot cycle at the longest period
# the walk metrics the sections read (the sensitivity rows' keys first)
ROW_KEYS = ("peak_force", "mean_stance_peak", "weight_balance", "contacts_per_stance", "tracking_rms", "fell")
OUTPUTS = list(ROW_KEYS) + ["knee_torque_rate_rms"]


def _study(name, ctrl, model, grid, run):
    from .study_cache import cached_study, study_records

    return study_records(cached_study({"name": name, "analysis": "quadruped",
                                  "fixed": {"controller": ctrl, "model": model, "t_end": T_END},
                                  "outputs": OUTPUTS, "grid": grid}, run))


def unknowns_walks(run=True):
    """Every walk over the quadruped unknowns: ``{(controller, model, softness, period, PD gain scale): record}``.

    Parameters
    ----------
    run : bool
        Compute what is not cached (else :class:`~foanalysis.report.study_cache.NotCached`).
    """
    from ..paper.unknowns import UNKNOWNS

    grid = {"solref_timeconst": list(UNKNOWNS["contact_softness"].values),
            "period": list(UNKNOWNS["gait_period"].values)}
    out = {}
    for model in UNKNOWNS["quadruped_model"].values:
        for ctrl in ("pd", "fo"):
            g = dict(grid, **({"pd_gain_scale": [0.5, 1.0]} if ctrl == "pd" else {}))
            for r in _study(f"unknowns-quadruped-{ctrl}-{model}", ctrl, model, g, run):
                out[(ctrl, model, float(r["solref_timeconst"]), float(r["period"]),
                     float(r.get("pd_gain_scale", 1.0)))] = r
    return out


def _metrics(r):
    out = {}
    for k in ROW_KEYS:
        v = r.get(k)
        v = None if v is None or not math.isfinite(float(v)) else float(v)
        out[k] = bool(v) if k == "fell" and v is not None else v
    return out


def sensitivity_from_studies(run=True, matched=True):
    """The quadruped section's sensitivity study (:data:`foanalysis.paper.quadruped.study.DEFAULT_SETTINGS`)
    read from the cached walks: the contact-softness, gait-period and PD-gain rows are points of the
    planar walks of :func:`unknowns_walks`, the other values small studies of their own; the default
    setting is one walk per controller.

    Parameters
    ----------
    run : bool
        Compute what is not cached.
    matched : bool
        Also compare at equal free-air tracking (:func:`foanalysis.paper.quadruped.study.matched_tuning`,
        a bisection of a few walks in this process).

    Returns
    -------
    QuadrupedStudy
        The same rows as :func:`foanalysis.paper.quadruped.study.sensitivity_study` would give.
    """
    from ..paper.quadruped.study import DEFAULT_SETTINGS, SETTING_DEFAULTS, QuadrupedStudy, matched_tuning

    walks = unknowns_walks(run)
    d = SETTING_DEFAULTS

    def planar(ctrl, soft=d["solref_timeconst"], period=d["period"], scale=1.0):
        return walks.get((ctrl, "planar", float(soft), float(period), float(scale)))

    own = {}  # (controller, parameter) -> {value: record} for the values the planar walks do not hold
    for _, p, values in DEFAULT_SETTINGS:
        ctrl = "pd" if p == "pd_gain_scale" else ("fo" if p in ("alpha", "m_d", "b_d") else None)
        if ctrl is None:
            continue
        extra = [float(v) for v in values if v != d[p] and not (p == "pd_gain_scale" and float(v) in (0.5, 1.0))]
        if extra:
            own[(ctrl, p)] = {float(r[p]): r for r in _study(f"sensitivity-quadruped-{ctrl}-{p}", ctrl, "planar",
                                                             {p: extra}, run)}
    rows = []
    for g, p, values in DEFAULT_SETTINGS:
        for v in values:
            v = float(v)
            if p == "solref_timeconst":
                pd, fo = planar("pd", soft=v), planar("fo", soft=v)
            elif p == "period":
                pd, fo = planar("pd", period=v), planar("fo", period=v)
            elif p == "pd_gain_scale":
                pd = planar("pd", scale=v) if v in (0.5, 1.0) else own[("pd", p)][v]
                fo = planar("fo")
            else:  # an FO parameter: PD runs its default walk
                pd, fo = planar("pd"), (planar("fo") if v == d[p] else own[("fo", p)][v])
            pm, fm = _metrics(pd), _metrics(fo)
            ok = not pm["fell"] and not fm["fell"] and None not in (pm["mean_stance_peak"], fm["mean_stance_peak"])
            rows.append({"group": g, "parameter": p, "value": v, "pd": pm, "fo": fm,
                         "fo_below_pd": bool(fm["mean_stance_peak"] < pm["mean_stance_peak"]) if ok else None})
    return QuadrupedStudy(rows, {"t_end": T_END, "workers": 1,
                                 "varied": [{"group": g, "parameter": p, "values": [float(v) for v in vals]}
                                            for g, p, vals in DEFAULT_SETTINGS],
                                 "one_at_a_time": "each setting changes one value of the default scenario",
                                 "engine": "cached walks of the study engine (foanalysis.report.quadruped_studies)"},
                          matched_tuning(T_END) if matched else None)

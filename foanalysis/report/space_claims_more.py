"""The last three claims of issue 27 judged over the space of unknowns: Fig. 3's 'slight enhancement in
force tracking', the sigma bounds against the simulated controller, and the landing of Fig. 11 (one
:func:`foanalysis.paper.space.verdict_over_space` each, from the records of the cached studies of
:func:`fig3_studies`, :func:`bound_studies` and :func:`landing_studies`).

Records are dicts, one per study point: the grid coordinates, the outputs and the study's options.
"""
import math

__all__ = ["K_FIG3_TRACK", "K_BOUNDS_GL", "K_LANDING", "FIG3_T_END", "BOUND_SIGMAS", "LANDING_T_END",
           "fig3_studies", "fig3_tracking_claim", "bound_studies", "bounds_gl_claim", "landing_studies",
           "landing_claim"]

K_FIG3_TRACK = "fig__3__a_lower_order_tracks_slightly_better_in_the_tracking"
K_BOUNDS_GL = "the_sigma_bounds__eq__17_20__describe_the_fo_aic_controller_"
K_LANDING = "neither_controller_damps_the_landing_oscillation"
FIG3_T_END = 5.0  # the tracking phase of Fig. 3 is 1-5 s
FIG3_ORDERS = (1.1, 1.9)  # the report's reading: the lowest against the highest order of Fig. 3
FIG3_FORCES = ("step", "slope", "sine")
# sigma grid of the bound study (eq. 7's gain); fine about the exact eq. 10 bound 0.19 (within 10 % of it:
# 0.19-0.211), then to ten times it
BOUND_SIGMAS = (0.1, 0.17, 0.19, 0.21, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1.0, 1.1, 1.25,
                1.5, 2.0)
BOUND_T_END = 8.0  # the simulation section's sigma sweep
BOUND_REALISATIONS = ("gl", "oustaloup")  # the FO operator (its definition, and Oustaloup's filter of it)
LANDING_T_END = 2.0  # the drop and 1 s of settling, then one trot cycle (the shortest walk the analysis runs)


def _records(desc, run):
    from .study_cache import cached_study, study_records

    return study_records(cached_study(desc, run))


def _slight_margin(gain, band):
    """Signed distance of a relative gain to the 'slight' band, in percentage points (positive inside)."""
    return 100.0 * min(gain - band[0], band[1] - gain)


def fig3_studies(run):
    """Records of Fig. 3's runs over the unknowns: FO-AIC at alpha = 1.1 and 1.9 with its IO-AIC twin, per
    force profile, FO realisation (IO rows by ZOH) and IO realisation (GL FO rows), over the inner-loop
    bandwidth and the adaptive law (``aic_unknowns``, 5 s runs in the paper's environment).

    Parameters
    ----------
    run : bool
        Compute what is not cached (else :class:`~foanalysis.report.study_cache.NotCached`).
    """
    from ..paper.unknowns import UNKNOWNS as U

    grid = {"inner_bandwidth": list(U["inner_bandwidth"].values), "eq11": [0.0, 1.0], "alpha": list(FIG3_ORDERS)}
    combos = [(fo, "zoh") for fo in U["fo_realisation"].values] + [("gl", "gl")]
    out = []
    for fo, io in combos:
        for f in FIG3_FORCES:
            desc = {"name": f"unknowns-fig3-{fo}-{io}-{f}", "analysis": "aic_unknowns",
                    "fixed": {"fo_realisation": fo, "io_realisation": io, "force": f, "t_end": FIG3_T_END},
                    "grid": grid}
            out += [dict(r, fo_realisation=fo, io_realisation=io, force=f) for r in _records(desc, run)]
    return out


def fig3_tracking_claim(F3):
    """'A lower order tracks slightly better in the tracking phase' (Fig. 3) over the unknowns.

    The claim is read two ways (the unknown ``fig3_comparison``): the lower order against the higher
    (FO-AIC at alpha = 1.1 against 1.9: the FO realisation, bandwidth and law enter) or FO-AIC at
    alpha = 1.1 against IO-AIC (the IO realisation enters too).  At a setting it holds when the relative
    gain ``1 - rms / rms_reference`` of the RMS force error over 1-5 s lies in ``SLIGHT_GAIN`` (slight but
    present) for each of the three force profiles.  Margin: the smallest signed distance of a gain to
    that band, in percentage points; the scale is the band's lower edge (1 %).

    Parameters
    ----------
    F3 : list of dict
        Records of :func:`fig3_studies` (``fo_aic_track_rms_N``, ``io_aic_track_rms_N`` per alpha).

    Returns
    -------
    SpaceVerdict
    """
    from ..paper import claims as P
    from ..paper.space import space_row
    from .space_claims import judge, law_of_row, value

    groups = {}
    for r in F3:
        groups.setdefault((r["fo_realisation"], r["io_realisation"], float(r["inner_bandwidth"]), float(r["eq11"])),
                          {}).setdefault(r["force"], {})[round(float(r["alpha"]), 6)] = r
    rows = []
    lo, hi = (round(a, 6) for a in FIG3_ORDERS)
    for (fo, io, w, law), by_force in groups.items():
        for comp in ("orders", "io_aic"):
            if comp == "orders":
                if io != "zoh":
                    continue  # the IO rows do not enter
                setting = {"fig3_comparison": comp, "inner_bandwidth": w, "fo_realisation": fo, "io_realisation": "n/a",
                           "adaptive_law": law_of_row({"fo_realisation": fo, "eq11": law}, "fo-aic")}
            else:
                if io == "gl" and fo != "gl":
                    continue
                # the flag sets IO-AIC's law (the eq. 10 filter's FO row runs eq. 11 whatever it says)
                setting = {"fig3_comparison": comp, "inner_bandwidth": w, "fo_realisation": fo, "io_realisation": io,
                           "adaptive_law": law_of_row({"fo_realisation": fo, "eq11": law}, "io-aic")}
            gains = []
            for f in FIG3_FORCES:
                rs = by_force.get(f, {})
                if lo not in rs or hi not in rs:
                    gains.append(None)
                    continue
                ref = value(rs[hi], "fo-aic", "track_rms_N") if comp == "orders" else value(rs[lo], "io-aic",
                                                                                              "track_rms_N")
                x = value(rs[lo], "fo-aic", "track_rms_N")
                gains.append(None if None in (x, ref) or ref <= 0.0 else 1.0 - x / ref)
            if None in gains:
                rows.append(space_row(setting, None))
                continue
            m = min(_slight_margin(g, P.SLIGHT_GAIN) for g in gains)
            rows.append(space_row(setting, m >= 0.0, m, 100.0 * min(gains)))
    return judge(K_FIG3_TRACK, rows, 100.0 * P.SLIGHT_GAIN[0], "percentage points")


def bound_studies(run):
    """Records of the sigma-bound study: FO-AIC alone on the full plant (inner servo, unilateral contact,
    constant k_e = 8000 N/m, 8 s runs) over :data:`BOUND_SIGMAS` x inner-loop bandwidth, per realisation
    of the FO operator (``aic_unknowns``, eq. 7's gain).

    Parameters
    ----------
    run : bool
        Compute what is not cached.
    """
    from ..paper.unknowns import UNKNOWNS as U

    out = []
    for fo in BOUND_REALISATIONS:
        desc = {"name": f"unknowns-bound-{fo}", "analysis": "aic_unknowns",
                "fixed": {"fo_realisation": fo, "environment": "constant", "t_end": BOUND_T_END, "io_twin": "no",
                          "eq11": 0.0},
                "outputs": ["fo_aic_unstable"],
                "grid": {"inner_bandwidth": list(U["inner_bandwidth"].values), "sigma": list(BOUND_SIGMAS)}}
        out += [dict(r, fo_realisation=fo) for r in _records(desc, run)]
    return out


def _edge(sigmas, unstable):
    """(first unstable sigma or None, last stable sigma below it or None) along an ascending grid."""
    last = None
    for s, u in zip(sigmas, unstable):
        if u:
            return s, last
        last = s
    return None, last


def bounds_gl_claim(SB, bound):
    """'The sigma bounds describe the FO-AIC controller as simulated with the exact FO operator' over the
    unknowns.

    At a setting (inner-loop bandwidth, adaptive law, realisation of the FO operator: GL or Oustaloup)
    the simulated loop loses stability at the edge ``e`` (the first unstable sigma of the grid); the
    bound describes it when :func:`foanalysis.paper.claims.verdict_bound_accuracy` says "holds" (within
    ``BOUND_REL_TOL`` of ``e`` and not above it).  Eq. 11's law runs ``sigma beta (1 - beta)`` in the
    simulator, so its edge is eq. 7's divided by that factor (the same runs).  Margin: ``BOUND_REL_TOL -
    |bound / e - 1|`` (relative; scale ``BOUND_REL_TOL``); without an unstable grid point ``e`` is taken
    as the grid's top (the true margin is at most that).

    Parameters
    ----------
    SB : list of dict
        Records of :func:`bound_studies` (``sigma``, ``inner_bandwidth``, ``fo_aic_unstable``).
    bound : float
        The bound judged (the exact sampled-data bound of the eq. 10 filter at the paper's setting).

    Returns
    -------
    (SpaceVerdict, dict)
        The verdict and the edges ``{(realisation, bandwidth, law): (first unstable, last stable)}``.
    """
    from ..paper import claims as P
    from ..paper.space import space_row
    from ..paper.space_analysis import EQ11_FACTOR
    from .space_claims import judge

    groups = {}
    for r in SB:
        groups.setdefault((r["fo_realisation"], float(r["inner_bandwidth"])), []).append(r)
    rows, edges = [], {}
    for (fo, w), rs in groups.items():
        rs = sorted(rs, key=lambda r: r["sigma"])
        first, last = _edge([float(r["sigma"]) for r in rs], [r["fo_aic_unstable"] > 0.5 for r in rs])
        top = float(rs[-1]["sigma"])
        for law, k in (("eq7", 1.0), ("eq11", EQ11_FACTOR)):
            e = (first if first is not None else top) / k
            edges[(fo, w, law)] = (None if first is None else first / k, None if last is None else last / k)
            ok = first is not None and P.verdict_bound_accuracy(bound, e) == "holds"
            rows.append(space_row({"inner_bandwidth": w, "adaptive_law": law, "fo_realisation": fo}, ok,
                                  P.BOUND_REL_TOL - abs(bound / e - 1.0), e))
    return judge(K_BOUNDS_GL, rows, P.BOUND_REL_TOL, ""), edges


def landing_studies(run):
    """Records of the landing over the unknowns: ``{(controller, model, softness, drop height, PD gain scale):
    record}`` (``quadruped`` analysis, 2 s runs: the drop, 1 s of settling, one trot cycle).

    Parameters
    ----------
    run : bool
        Compute what is not cached.
    """
    from ..paper.unknowns import UNKNOWNS as U

    grid = {"solref_timeconst": list(U["contact_softness"].values), "drop_height": list(U["drop_height"].values)}
    out = {}
    for model in U["quadruped_model"].values:
        for ctrl in ("pd", "fo"):
            g = dict(grid, **({"pd_gain_scale": [0.5, 1.0]} if ctrl == "pd" else {}))
            desc = {"name": f"unknowns-landing-{ctrl}-{model}", "analysis": "quadruped",
                    "fixed": {"controller": ctrl, "model": model, "t_end": LANDING_T_END},
                    "outputs": ["landing_peak_N", "landing_settle_time_s", "fell"], "grid": g}
            for r in _records(desc, run):
                out[(ctrl, model, float(r["solref_timeconst"]), float(r["drop_height"]),
                     float(r.get("pd_gain_scale", 1.0)))] = r
    return out


def _num(r, k):
    x = None if r is None else r.get(k)
    return None if x is None or not math.isfinite(float(x)) else float(x)


def landing_claim(walks):
    """'Neither controller damps the landing oscillation' (Fig. 11, Sec. 4.2) over the unknowns.

    At a setting (quadruped model, contact time constant, drop height, PD damping against FO damping)
    it holds when both parts of the report's reading hold: the landing peaks of PD and FO lie within
    ``LANDING_SAME_PEAK_REL`` of each other ('neither reduces' it), and an oscillation outlasts
    ``LANDING_SETTLE_S`` (a landing not settled before walking starts: ``landing_settle_time_s`` NaN).
    Margin, in fractions of each part's tolerance: ``1 - |fo - pd| / (LANDING_SAME_PEAK_REL pd)`` for the
    peaks, ``max settle / LANDING_SETTLE_S - 1`` for the settling (none when a landing has not settled:
    that part holds by an unmeasured amount); the row's margin is the smaller.  Scale 1.

    Parameters
    ----------
    walks : dict
        :func:`landing_studies`.

    Returns
    -------
    (SpaceVerdict, dict)
        The verdict and the counts ``{"n": settings measured, "same_peak": ..., "persists": ...,
        "longest_settle_s": the latest settling of the landings that settled}``.
    """
    from ..paper import claims as P
    from ..paper.space import space_row
    from .space_claims import judge

    def ok(r):
        return r is not None and not (r.get("fell", 0.0) > 0.5) and _num(r, "landing_peak_N") is not None

    rows, counts = [], {"n": 0, "same_peak": 0, "persists": 0, "longest_settle_s": None}
    for (ctrl, model, soft, h, _), fo in walks.items():
        if ctrl != "fo":
            continue
        for scale, damping in ((1.0, 100.0), (0.5, 50.0)):
            pd = walks.get(("pd", model, soft, h, scale))
            setting = {"quadruped_model": model, "contact_softness": soft, "drop_height": h,
                       "quadruped_damping": damping}
            if not (ok(fo) and ok(pd)):
                rows.append(space_row(setting, None))
                continue
            p_pd, p_fo = _num(pd, "landing_peak_N"), _num(fo, "landing_peak_N")
            m_peak = 1.0 - abs(p_fo - p_pd) / (P.LANDING_SAME_PEAK_REL * p_pd)
            settles = [_num(pd, "landing_settle_time_s"), _num(fo, "landing_settle_time_s")]
            persists = None in settles or max(settles) >= P.LANDING_SETTLE_S
            m_settle = None if None in settles else max(settles) / P.LANDING_SETTLE_S - 1.0
            counts["n"] += 1
            counts["same_peak"] += m_peak >= 0.0
            counts["persists"] += persists
            if None not in settles:
                counts["longest_settle_s"] = max(counts["longest_settle_s"] or 0.0, max(settles))
            margin = m_peak if m_settle is None else min(m_peak, m_settle)
            rows.append(space_row(setting, m_peak >= 0.0 and persists, margin, p_fo / p_pd))
    return judge(K_LANDING, rows, 1.0, "of the tolerance"), counts

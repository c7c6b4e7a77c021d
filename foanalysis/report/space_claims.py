"""The claims of the paper judged over the space of unknowns from the records of the studies of
:mod:`.unknowns_section` (issue 27 item 2): one :func:`foanalysis.paper.space.verdict_over_space` per claim.

Records are dicts, one per study point: the grid coordinates, the ``contact_unknowns`` outputs
(``<controller>_<metric>``) and the study's options (``fo_realisation``, ``io_realisation``,
``steady_window``, ``defuzzification``).
"""
import math

__all__ = ["contact_claims", "quadruped_claims", "order_claim", "rate_overshoot_claim", "fig3_order_claim", "judge",
           "value", "law_of_row", "ADAPTIVE", "WINDOWS"]

ADAPTIVE = ("io-aic", "fuzzy-io-aic", "fo-aic", "fuzzy-fo-aic")
FIG9 = ("io-ic", "fuzzy-io-aic", "fo-ic", "fuzzy-fo-aic")
WINDOWS = {"2-4": 4.0, "8-10": 10.0}  # steady window -> run length (the window is the last 2 s)
# the keys of the claims judged here (make_claim's keys in the sections that state them)
K_RANK = "fig__7_overshoot_ranking_io_aic___fuzzy_io_aic___io_ic___fo_"
K_ONE_KD = "one_k_d_gives_both_the_fig__7_overshoot_and_the_fig__8_error"
K_RATE = "a_higher_update_rate_gives_a_smaller_steady_state_error__fig"
K_SIGMA_MAX = "the_steady_accuracy_is_set_by_sigma_max__whatever_the_impeda"
K_FIG9_STEP = "fig__9__after_the_stiffness_step_at_4_s_fo_converges_faster_"
K_FIG9_RAMP = "fig__9__under_rising_stiffness__6_8_s__fuzzy_io_aic_oscillat"
K_FIG9_MINOR = "fig__9__io_ic_shows_only_minor_fluctuations__6_8_s__that_do_"
K_STABLE = "lowering_the_order_makes_the_contact_more_stable__sec__3_1__"
K_PD70 = "fig__11__under_pd_the_walking_contact_peaks_reach_about_70_n"
K_FO50 = "fig__11__fo_impedance_keeps_all_walking_peaks_below_50_n"
K_FO_PD = "fo_impedance_lowers_the_walking_peaks_below_pd_s"
K_ORDER = "fo_lowers_the_overshoot_because_of_its_order__not_its_discre"
K_RATE_OVER = "lower_update_rates_give_lower_overshoot__fig__7__longitudina"
K_FIG3_ORDER = "fig__3__lowering_the_order_lowers_the_contact_overshoot__fo_"
# the FO rows against the same GL scheme at alpha = 2 (what the IO rows are under io_realisation = gl)
ORDER_PAIRS = (("fo-aic", "io-aic"), ("fuzzy-fo-aic", "fuzzy-io-aic"))

def law_of_row(r, controller):
    """The adaptive law a row ran: the eq. 10 filter's own law is eq. 11 whatever the flag.

    Parameters
    ----------
    r : dict
        A record of the contact study over the unknowns.
    controller : str
        The controller whose row is read (e.g. ``"fo-aic"``).

    Returns
    -------
    str
        ``"eq7"`` or ``"eq11"``.
    """
    if controller.startswith("fo") or controller.startswith("fuzzy-fo"):
        if r["fo_realisation"] == "eq10":
            return "eq11"
    return "eq11" if r["eq11"] > 0.5 else "eq7"


def _setting(r, names, controller=None):
    full = {"inner_bandwidth": float(r.get("inner_bandwidth", 600.0)), "k_d": float(r.get("k_d", 484.0)),
            "adaptive_law": law_of_row(r, controller or "io-aic") if "eq11" in r else "eq7",
            "fo_realisation": r.get("fo_realisation"), "io_realisation": r.get("io_realisation"),
            "steady_window": r.get("steady_window"), "k_high": float(r.get("k_high", 20000.0)),
            "defuzzification": r.get("defuzzification", "centroid")}
    return {n: full[n] for n in names}


def value(r, controller, metric):
    """One controller's output in a record, None where it is missing or not finite.

    Parameters
    ----------
    r : dict
        A record of the contact study over the unknowns.
    controller : str
        E.g. ``"fuzzy-fo-aic"``.
    metric : str
        E.g. ``"overshoot_N"``.
    """
    from ..paper.space_analysis import output_name

    x = r[output_name(controller, metric)]
    return None if x is None or not math.isfinite(x) else float(x)


def _own(records, controller):
    """The records that carry ``controller``'s own realisation once: an FO row from the studies with ZOH IO
    rows, an IO row from the studies with the GL FO rows (the other realisation does not touch it)."""
    if not controller.startswith("fuzzy"):  # the defuzzification touches the fuzzy rows only
        records = [r for r in records if r.get("defuzzification", "centroid") == "centroid"]
    if controller.startswith(("fo", "fuzzy-fo")):
        return [r for r in records if r["io_realisation"] == "zoh"]
    return [r for r in records if r["fo_realisation"] == "gl"]


def judge(key, rows, scale=None, unit=""):
    """The verdict of claim ``key`` over its unknowns (:func:`foanalysis.paper.space.verdict_over_space`).

    Parameters
    ----------
    key : str
        The claim's key in :data:`foanalysis.paper.unknowns.CLAIM_UNKNOWNS`.
    rows : list
        ``space_row`` per setting.
    scale : float, optional
        The tolerance's scale, for the near-edge flag.
    unit : str
        Unit of the margins, for the text.
    """
    from ..paper.space import verdict_over_space
    from ..paper.unknowns import unknowns_for

    return verdict_over_space(rows, unknowns_for(key), scale=scale, unit=unit)


def contact_claims(S4, S10, SIG, F9):
    """Space verdicts of the Sec. 4.1 claims: key -> SpaceVerdict.

    Parameters
    ----------
    S4, S10 : list of dict
        Records of the contact studies over the unknowns (4 s and 10 s runs).
    SIG : list of dict
        Records of the sigma_max sweep.
    F9 : list of dict
        Records of the Fig. 9 stiffness-step runs.
    """
    from ..paper import claims as P
    from ..paper.space import margin_to_interval, space_row
    from ..paper.unknowns import CLAIM_UNKNOWNS as CU

    out = {}
    # Fig. 7 overshoot, one claim per controller
    for c, pv in P.FIG7_OVERSHOOT_N.items():
        key = f"fig__7_overshoot_of_{c.replace('-', '_')}"
        rows = [space_row(_setting(r, CU[key], c), pv.accepts(value(r, c, "overshoot_N")),
                          margin_to_interval(value(r, c, "overshoot_N"), pv.interval), value(r, c, "overshoot_N"))
                for r in _own(S4, c)]
        out[key] = judge(key, rows, pv.tol, "N")
    # the ranking: the IO rows of one realisation beside the FO rows of another (each row depends on its own only)
    key = K_RANK
    io_names = [c for c in P.FIG7_OVERSHOOT_N if c.startswith(("io", "fuzzy-io"))]
    fo_names = [c for c in P.FIG7_OVERSHOOT_N if c not in io_names]
    io_rows, fo_rows = {}, {}
    for r in S4:
        common = (r["inner_bandwidth"], r["k_d"], r["eq11"], r["defuzzification"])
        if r["fo_realisation"] == "gl":
            io_rows[(r["io_realisation"],) + common] = {c: value(r, c, "overshoot_N") for c in io_names}
        if r["io_realisation"] == "zoh":
            fo_rows[(r["fo_realisation"],) + common] = {c: value(r, c, "overshoot_N") for c in fo_names}
    rows = []
    for (fo, w, k_d, law, dz), fv in fo_rows.items():
        for io in ("zoh", "gl"):
            if (io, w, k_d, law, dz) not in io_rows:
                continue
            vals = dict(fv, **io_rows[(io, w, k_d, law, dz)])
            setting = {"inner_bandwidth": w, "io_realisation": io, "fo_realisation": fo,
                       "adaptive_law": law_of_row({"fo_realisation": fo, "eq11": law}, "fo-aic"), "k_d": k_d,
                       "defuzzification": dz}
            if None in vals.values():
                rows.append(space_row(setting, None))
                continue
            gaps = [min(vals[a] for a in g1) - max(vals[b] for b in g2)
                    for g1, g2 in zip(P.FIG7_RANKING, P.FIG7_RANKING[1:])]
            rows.append(space_row(setting, min(gaps) > 0, min(gaps)))
    out[key] = judge(key, rows, None, "N")
    # Fig. 8 -IC and -AIC errors over both windows
    both = S4 + S10
    for c in ("io-ic", "fo-ic"):
        key = f"fig__8_steady_state_error_of_{c.replace('-', '_')}"
        rows = [space_row(_setting(r, CU[key], c), P.FIG8_IC.accepts(value(r, c, "steady_rms_N")),
                          margin_to_interval(value(r, c, "steady_rms_N"), P.FIG8_IC.interval), value(r, c, "steady_rms_N"))
                for r in _own(both, c) if r["inner_bandwidth"] == 600.0]
        out[key] = judge(key, rows, P.FIG8_IC.tol, "N")
    for c in ADAPTIVE:
        key = f"fig__8_steady_state_error_of_{c.replace('-', '_')}"
        rows = []
        for r in _own(both, c):
            if r["inner_bandwidth"] != 600.0:
                continue
            ms = [margin_to_interval(value(r, c, m), P.FIG8_AIC.interval) for m in ("steady_rms_N", "steady_peak_N")]
            ms = [m for m in ms if m is not None]
            rows.append(space_row(_setting(r, CU[key], c), bool(ms) and max(ms) >= 0, max(ms) if ms else None,
                                  value(r, c, "steady_rms_N")))
        out[key] = judge(key, rows, P.FIG8_AIC.tol, "N")
    # one k_d for both Fig. 7 and Fig. 8 (IO-IC): the two k_d intervals overlap
    key = K_ONE_KD
    groups = {}
    for r in _own(both, "io-ic"):
        groups.setdefault((r["io_realisation"], r["inner_bandwidth"], r["steady_window"]), []).append(r)
    rows = []
    for (io, w, win), rs in groups.items():
        rs = {r["k_d"]: r for r in rs if r["eq11"] < 0.5}
        kds = sorted(rs)
        _, _, r7 = P.verdict_param_interval(kds, [value(rs[k], "io-ic", "overshoot_N") for k in kds],
                                            P.FIG7_OVERSHOOT_N["io-ic"], "k_d", "N/m")
        _, _, r8 = P.verdict_param_interval(kds, [value(rs[k], "io-ic", "steady_rms_N") for k in kds], P.FIG8_IC,
                                            "k_d", "N/m")
        ok = r7 is not None and r8 is not None and max(r7[0], r8[0]) <= min(r7[1], r8[1])
        rows.append(space_row({"io_realisation": io, "inner_bandwidth": w, "steady_window": win}, ok))
    out[key] = judge(key, rows)
    # higher rate, smaller steady error; and sigma_max sets the accuracy
    key = K_RATE
    key2 = K_SIGMA_MAX
    lim = P.FIG8_AIC.interval[1] / P.FIG8_AIC.interval[0]
    rows, rows2 = [], []
    for win in WINDOWS:
        for law in (0.0, 1.0):
            rs = sorted((r for r in SIG if r["steady_window"] == win and r["eq11"] == law), key=lambda r: r["sigma"])
            seqs = {c: [value(r, c, "steady_rms_N") for r in rs] for c in ADAPTIVE}
            v, _ = P.verdict_monotonic(seqs, increasing=False, tol=P.STEADY_NOISE_N)
            setting = {"adaptive_law": "eq11" if law else "eq7", "steady_window": win}
            rows.append(space_row(setting, v == "holds"))
            top = [seqs[c][-1] for c in ADAPTIVE]
            ratio = max(top) / min(top)
            rows2.append(space_row(setting, ratio <= lim, lim - ratio, ratio))
    out[key] = judge(key, rows)
    out[key2] = judge(key2, rows2, lim, "")
    out.update(fig9_claims(F9))
    return out


def fig9_claims(F9):
    """Space verdicts of the three Fig. 9 claims: key -> SpaceVerdict.

    Parameters
    ----------
    F9 : (list of dict, list of dict)
        Records of the stiffness-step runs and of the rising-stiffness runs (sigma_max = 0.05), each
        with ``k_high``, ``defuzzification`` and ``fig9_run`` (``"split"``: the event alone, ``"single"``:
        the paper's one run).
    """
    from ..paper import claims as P
    from ..paper.space import space_row
    from ..paper.unknowns import CLAIM_UNKNOWNS as CU

    out = {}
    step, ramp = F9

    def nan9(x):
        return 9.0 if x is None else x
    def fig9_setting(r, names):
        full = {"k_high": float(r["k_high"]), "defuzzification": r.get("defuzzification", "centroid"),
                "fig9_run": r.get("fig9_run", "split")}
        return {n: full[n] for n in names}

    rows = [space_row(fig9_setting(r, CU[K_FIG9_STEP]),
                      nan9(value(r, "fo-ic", "settle_s")) < nan9(value(r, "io-ic", "settle_s"))
                      and nan9(value(r, "fuzzy-fo-aic", "settle_s")) < nan9(value(r, "fuzzy-io-aic", "settle_s")))
            for r in step]
    out[K_FIG9_STEP] = judge(K_FIG9_STEP, rows)
    rows, rows2 = [], []
    for r in ramp:
        p2p = {c: value(r, c, "p2p_ramp_N") for c in FIG9}
        ok = None if None in p2p.values() else (p2p["fuzzy-io-aic"] == max(p2p.values()) and max(
            p2p["fo-ic"], p2p["fuzzy-fo-aic"]) < min(p2p["io-ic"], p2p["fuzzy-io-aic"]))
        rows.append(space_row(fig9_setting(r, CU[K_FIG9_RAMP]), ok))
        if r.get("defuzzification", "centroid") != "centroid":
            continue  # IO-IC has no fuzzy schedule: its rows once
        resid = value(r, "io-ic", "p2p_resid_N")
        rows2.append(space_row(fig9_setting(r, CU[K_FIG9_MINOR]), p2p["io-ic"] is not None and resid is not None and
                               p2p["io-ic"] <= P.FIG9_MINOR_P2P_N and resid > P.FIG9_RESIDUAL_P2P_N,
                               None, p2p["io-ic"]))  # two conditions: no one margin
    out[K_FIG9_RAMP] = judge(K_FIG9_RAMP, rows)
    out[K_FIG9_MINOR] = judge(K_FIG9_MINOR, rows2)
    return out


def quadruped_claims(runs):
    """Space verdicts of the Sec. 4.2 quadruped claims: key -> SpaceVerdict.

    Parameters
    ----------
    runs : dict
        ``{(controller, model, softness, period, damping scale): walk metrics or None}``.
    """
    from ..paper import claims as P
    from ..paper.space import margin_below, margin_to_interval, space_row

    def ok(r):
        return r is not None and r["fell"] < 0.5 and math.isfinite(r["mean_stance_peak"])

    rows_pd, rows_fo, rows_or = [], [], []
    for (ctrl, model, soft, period, scale), r in runs.items():
        s = {"quadruped_model": model, "contact_softness": soft, "gait_period": period}
        if ctrl == "pd" and scale == 1.0:
            m = r["mean_stance_peak"] if ok(r) else None
            rows_pd.append(space_row(s, None if m is None else P.FIG11_PD.accepts(m),
                                     margin_to_interval(m, P.FIG11_PD.interval), m))
        if ctrl == "fo":
            m = r["peak_force"] if ok(r) else None
            rows_fo.append(space_row(s, None if m is None else m < P.FIG11_FO_LIMIT_N, margin_below(m, P.FIG11_FO_LIMIT_N),
                                     m))
            for pd_scale, damping in ((1.0, 100.0), (0.5, 50.0)):
                pd = runs.get(("pd", model, soft, period, pd_scale))
                both = ok(r) and ok(pd)
                rows_or.append(space_row(dict(s, quadruped_damping=damping),
                                         (r["mean_stance_peak"] < pd["mean_stance_peak"]) if both else None,
                                         (pd["mean_stance_peak"] - r["mean_stance_peak"]) if both else None))
    tol = P.FIG11_PD.tol  # a round number of tens of newtons: half a step, 5 N
    return {K_PD70: judge(
                K_PD70, rows_pd, tol, "N"),
            K_FO50: judge(
                K_FO50, rows_fo, tol, "N"),
            K_FO_PD: judge(
                K_FO_PD, rows_or, tol, "N")}


def order_claim(S4):
    """'FO lowers the overshoot because of its order, not its discretisation' over the unknowns.

    The order is isolated where the discretisation is the same: the GL scheme at alpha = 1.3 (the FO
    rows) against the GL scheme at alpha = 2 (the IO rows under ``io_realisation = gl``).  Only the
    GL operator runs at both orders, so the FO realisation is fixed; the claim is judged over the
    inner-loop bandwidth, the adaptive law and the defuzzification.  At a setting it holds when
    FO-AIC and Fuzzy-FO-AIC each overshoot less than their alpha = 2 twin by more than the Fig. 7
    reading tolerance; the margin is the smaller excess (N).

    Parameters
    ----------
    S4 : list of dict
        Records of the contact studies over the unknowns (4 s runs).

    Returns
    -------
    SpaceVerdict
    """
    from ..paper import claims as P
    from ..paper.space import space_row

    rows = []
    for r in S4:
        if r["fo_realisation"] != "gl" or r["io_realisation"] != "gl" or r["k_d"] != 484.0:
            continue  # the adaptive rows do not read k_d: one k_d is every k_d
        gaps = []
        for fo, twin in ORDER_PAIRS:
            a, b = value(r, fo, "overshoot_N"), value(r, twin, "overshoot_N")
            gaps.append(None if None in (a, b) else b - a - P.FIG7_OVERSHOOT_N[fo].tol)
        setting = {"inner_bandwidth": float(r["inner_bandwidth"]), "adaptive_law": "eq11" if r["eq11"] > 0.5 else "eq7",
                   "defuzzification": r["defuzzification"]}
        rows.append(space_row(setting, None if None in gaps else min(gaps) > 0, None if None in gaps else min(gaps)))
    return judge(K_ORDER, rows, min(P.FIG7_OVERSHOOT_N[fo].tol for fo, _ in ORDER_PAIRS), "N")


def rate_overshoot_claim(SIG4):
    """'Lower update rates give lower overshoot' (Fig. 7, longitudinal comparison) over the unknowns.

    At a setting (inner-loop bandwidth, adaptive law, IO and FO realisations, defuzzification) every
    adaptive controller's overshoot must not fall as sigma grows (within ``OVERSHOOT_NOISE_N``) and
    must rise by more than ``OVERSHOOT_RISE_N`` over the sigma range.  Each row depends only on its
    own realisation, so the IO rows of one realisation are paired with the FO rows of every other,
    as for the ranking.  Margin (N): the smaller of the smallest rise minus ``OVERSHOOT_RISE_N`` and
    the largest fall against sigma subtracted from ``OVERSHOOT_NOISE_N``.

    Parameters
    ----------
    SIG4 : list of dict
        Records of the sigma studies over the unknowns (4 s runs; grid sigma x bandwidth x law).

    Returns
    -------
    SpaceVerdict
    """
    from ..paper import claims as P
    from ..paper.space import space_row

    groups = {}
    for r in SIG4:
        groups.setdefault((r["fo_realisation"], r["io_realisation"], float(r["inner_bandwidth"]), float(r["eq11"]),
                           r["defuzzification"]), []).append(r)
    io_names = [c for c in ADAPTIVE if c.startswith(("io", "fuzzy-io"))]
    fo_names = [c for c in ADAPTIVE if c not in io_names]
    io_seq, fo_seq = {}, {}
    for (fo, io, w, law, dz), rs in groups.items():
        rs = sorted(rs, key=lambda r: r["sigma"])
        if fo == "gl":
            io_seq[(io, w, law, dz)] = {c: [value(r, c, "overshoot_N") for r in rs] for c in io_names}
        if io == "zoh":
            fo_seq[(fo, w, law, dz)] = {c: [value(r, c, "overshoot_N") for r in rs] for c in fo_names}
    rows = []
    for (fo, w, law, dz), fs in fo_seq.items():
        for io in ("zoh", "gl"):
            if (io, w, law, dz) not in io_seq:
                continue
            seqs = dict(fs, **io_seq[(io, w, law, dz)])
            setting = {"inner_bandwidth": w, "adaptive_law": "eq11" if law > 0.5 else "eq7", "io_realisation": io,
                       "fo_realisation": fo, "defuzzification": dz}
            if any(None in q for q in seqs.values()):
                rows.append(space_row(setting, None))
                continue
            _, bad = P.verdict_monotonic(seqs, increasing=True, tol=P.OVERSHOOT_NOISE_N)
            rise = min(q[-1] - q[0] for q in seqs.values()) - P.OVERSHOOT_RISE_N
            back = min(b - a for q in seqs.values() for a, b in zip(q, q[1:])) + P.OVERSHOOT_NOISE_N
            rows.append(space_row(setting, not bad and rise > 0, min(rise, back)))
    return judge(K_RATE_OVER, rows, P.OVERSHOOT_RISE_N, "N")


def fig3_order_claim(AL):
    """'Lowering the order lowers the contact overshoot' (Fig. 3, FO-AIC) over the unknowns.

    At a setting (inner-loop bandwidth, adaptive law, FO realisation) FO-AIC's overshoot must rise with
    alpha over the studied orders (the report's default-setting verdict: strictly).  The study runs
    the step of the desired force (the slope and sine profiles of Fig. 3 change the contact overshoots
    by hundredths of a newton, see the simulation section).  Margin (N): the smallest rise from one
    order to the next.

    Parameters
    ----------
    AL : list of dict
        Records of the order studies over the unknowns (grid alpha x bandwidth x law, 4 s runs).

    Returns
    -------
    SpaceVerdict
    """
    from ..paper import claims as P
    from ..paper.space import space_row

    groups = {}
    for r in AL:
        groups.setdefault((r["fo_realisation"], float(r["inner_bandwidth"]), float(r["eq11"])), []).append(r)
    rows = []
    for (fo, w, law), rs in groups.items():
        seq = [value(r, "fo-aic", "overshoot_N") for r in sorted(rs, key=lambda r: r["alpha"])]
        setting = {"inner_bandwidth": w, "adaptive_law": law_of_row({"fo_realisation": fo, "eq11": law}, "fo-aic"),
                   "fo_realisation": fo}
        if None in seq:
            rows.append(space_row(setting, None))
            continue
        step = min(b - a for a, b in zip(seq, seq[1:]))
        rows.append(space_row(setting, step > 0, step))
    return judge(K_FIG3_ORDER, rows, P.OVERSHOOT_RISE_N, "N")

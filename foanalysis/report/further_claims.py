"""Claims of the paper the report did not judge before (issue 27 item 4), judged on data the toolkit has,
or declared not checkable with the reason.  Built by :mod:`.unknowns_section` (which holds the studies
several of them read); each returns ``(claim, SpaceVerdict or None)``.
"""
import math

__all__ = ["KEYS", "TITLES", "placeholder", "ablation", "smoother_joints", "update_rate_suppression", "short_memory", "eq21_defuzzification",
           "mapping_efficiency", "conclusion_vs_sec42"]

KEYS = {
    "ablation": "each_of_fo_order__adaptation_and_fuzzy_scheduling_is_needed",
    "smoother": "fo_impedance_gives_smoother_joint_output_while_walking",
    "suppression": "a_lower_update_rate_suppresses_the_instability_only_a_little",
    "memory": "short_memory_gl_serves_the_real_time_controller",
    "eq21": "eq__21_is_centre_of_gravity_defuzzification",
    "efficiency": "the_beta_mapping_to_an_integer_impedance_is_computationally_efficient",
    "conclusion": "conclusion__fo_significantly_reduces_the_peak_contact_overshoot",
}


TITLES = {
    "ablation": "Each of the FO order, the adaptation and the fuzzy schedule is needed (ablation)",
    "smoother": "FO impedance gives smoother joint output while walking (Sec. 4.2)",
    "suppression": "A lower update rate suppresses the Fig. 9 instability, but only a little",
    "memory": "A short-memory GL operator serves the real-time controller (Sec. 2)",
    "eq21": "Eq. 21 is centre-of-gravity defuzzification",
    "efficiency": "The beta mapping to an integer impedance is computationally efficient (Sec. 1, 3.2)",
    "conclusion": "Conclusion: FO significantly reduces the peak contact overshoot (Sec. 5)",
}
CATEGORY = {"eq21": "erratum", "conclusion": "erratum"}


def placeholder(name):
    """The claim ``name`` when its studies are not at hand (``--quick`` without the cache): inconclusive, marked.

    Parameters
    ----------
    name : str
        A key of :data:`TITLES`.

    Returns
    -------
    dict
        The claim, with ``judged_over_unknowns`` False.
    """
    c = _claim(name, TITLES[name], "", "not reached in quick mode", "inconclusive",
               "Quick mode: not judged over the unknowns (the studies this claim reads are not in the cache; the "
               "full report computes them).",
               condition="not reached in quick mode", category=CATEGORY.get(name, "result"))
    c["judged_over_unknowns"] = False
    return c


def _claim(name, claim, paper, ours, verdict, reason, **kw):
    from ..paper.claims import make_claim

    return make_claim(claim, paper, ours, verdict, reason, key=KEYS[name], **kw)


def _judged(name, claim, paper, rows, why, source, scale=None, unit=""):
    from ..paper.space import verdict_over_space
    from ..paper.unknowns import label_of, unknowns_for

    v = verdict_over_space(rows, unknowns_for(KEYS[name]), scale=scale, unit=unit)
    names = ", ".join(label_of(u.name) for u in unknowns_for(KEYS[name]))
    return _claim(name, claim, paper, f"over {names}: {v.text()}", v.verdict, why, source=source,
                  condition=v.condition), v


def ablation(S4, value):
    """Removing any one of the three ingredients of Fuzzy-FO-AIC makes something worse (Sec. 4.1, Fig. 7/8):
    the FO order (Fuzzy-IO-AIC: larger overshoot), the adaptation (FO-IC: larger steady error), the fuzzy
    schedule (FO-AIC: larger overshoot).

    Parameters
    ----------
    S4 : list of dict
        Records of the contact study over the unknowns (one per setting).
    value : callable
        ``value(record, controller, output)``: the output of one controller in a record, or None.

    Returns
    -------
    tuple
        ``(claim dict, verdict over the space or None)``.
    """
    from ..paper.space import space_row

    rows = []
    for r in S4:
        if r["io_realisation"] != "zoh" or (r["fo_realisation"] != "gl" and r["defuzzification"] != "centroid"):
            continue
        ov = {c: value(r, c, "overshoot_N") for c in ("fuzzy-fo-aic", "fuzzy-io-aic", "fo-aic")}
        err = {c: value(r, c, "steady_rms_N") for c in ("fuzzy-fo-aic", "fo-ic")}
        if None in ov.values() or None in err.values():
            continue
        law = "eq11" if (r["eq11"] > 0.5 or r["fo_realisation"] == "eq10") else "eq7"
        setting = {"inner_bandwidth": r["inner_bandwidth"], "fo_realisation": r["fo_realisation"],
                   "adaptive_law": law, "k_d": r["k_d"], "defuzzification": r["defuzzification"]}
        gaps = [ov["fuzzy-io-aic"] - ov["fuzzy-fo-aic"], ov["fo-aic"] - ov["fuzzy-fo-aic"]]
        rows.append(space_row(setting, min(gaps) > 0 and err["fo-ic"] > err["fuzzy-fo-aic"], min(gaps)))
    return _judged("ablation", TITLES["ablation"],
                   "implied by the design of Fuzzy-FO-AIC", rows,
                   "Fuzzy-FO-AIC against the controller without each part: without the FO order (Fuzzy-IO-AIC) and "
                   "without the fuzzy schedule (FO-AIC) the Fig. 7 overshoot must be larger, without the adaptation "
                   "(FO-IC) the steady error (last 2 s of a 4 s run) must be larger; margin: the smaller overshoot gap.",
                   "Sec. 3.4, 4.1", unit="N")


def smoother_joints(runs):
    """Sec. 4.2: FO 'promotes smoother joint output throughout the walking cycle': knee torque-rate RMS.

    Parameters
    ----------
    runs : dict
        ``{(controller, model, softness, period, damping scale): walk metrics or None}``.

    Returns
    -------
    tuple
        ``(claim dict, verdict over the space or None)``.
    """
    from ..paper.space import space_row

    rows = []
    for (ctrl, model, soft, period, scale), r in runs.items():
        if ctrl != "fo":
            continue
        for pd_scale, damping in ((1.0, 100.0), (0.5, 50.0)):
            pd = runs.get(("pd", model, soft, period, pd_scale))
            ok = all(x is not None and x["fell"] < 0.5 and math.isfinite(x["knee_torque_rate_rms"]) for x in (r, pd))
            setting = {"quadruped_model": model, "contact_softness": soft, "gait_period": period,
                       "quadruped_damping": damping}
            rows.append(space_row(setting, (r["knee_torque_rate_rms"] < pd["knee_torque_rate_rms"]) if ok else None,
                                  (pd["knee_torque_rate_rms"] - r["knee_torque_rate_rms"]) if ok else None))
    return _judged("smoother", TITLES["smoother"], "smoother than PD",
                   rows, "Smoother read as a smaller RMS rate of the knee torques while trotting (the joint that carries "
                   "the stance load); margin in N m/s.", "Sec. 4.2", unit="N m/s")


def update_rate_suppression(ramp_by_sigma, value):
    """Sec. 4.1 (Fig. 9): 'a reduction in the update rate may provide some degree of suppression of such
    unstable behaviour, although its effectiveness is limited'.

    Parameters
    ----------
    ramp_by_sigma : dict
        ``{(k_high, defuzzification, Fig. 9 run): [record per sigma_max]}`` of the Fig. 9 ramp runs (``"split"``:
        the rise alone, ``"single"``: the paper's one run with the step before it).
    value : callable
        ``value(record, controller, output)``: the output of one controller in a record, or None.

    Returns
    -------
    tuple
        ``(claim dict, verdict over the space or None)``.
    """
    from ..paper.space import space_row

    rows = []
    for (k_high, dz, run9), recs in sorted(ramp_by_sigma.items()):
        recs = sorted(recs, key=lambda r: r["sigma"])
        lo, hi = recs[0], recs[-1]
        p_lo, p_hi = value(lo, "fuzzy-io-aic", "p2p_ramp_N"), value(hi, "fuzzy-io-aic", "p2p_ramp_N")
        fo = [value(hi, c, "p2p_ramp_N") for c in ("fo-ic", "fuzzy-fo-aic")]
        ok = None if None in (p_lo, p_hi, *fo) else (p_lo < p_hi and p_lo > max(fo))
        rows.append(space_row({"k_high": k_high, "defuzzification": dz, "fig9_run": run9}, ok))
    sig = sorted({r["sigma"] for recs in ramp_by_sigma.values() for r in recs})
    return _judged("suppression", TITLES["suppression"],
                   "'some degree of suppression ... effectiveness is limited'", rows,
                   f"Fuzzy-IO-AIC's peak-to-peak force over 6-8 s at sigma_max = {sig[0]:g} must be below that at "
                   f"{sig[-1]:g} (some suppression) and still above the FO controllers' (limited).", "Sec. 4.1, Fig. 9")


def short_memory(memory_runs, tol_over, tol_err):
    """Sec. 2: real-time FO operators follow the short-memory principle: a window of L samples must give the
    full-memory numbers within the tolerances the claims use.

    Parameters
    ----------
    memory_runs : dict
        ``{window in samples or None (full memory): {"overshoot_N", "steady_rms_N"}}``.
    tol_over, tol_err : float
        Accepted differences of the overshoot and of the steady RMS error (N).

    Returns
    -------
    tuple
        ``(claim dict, verdict over the space or None)``.
    """
    from ..paper.claims import fmt

    full = memory_runs[None]
    diffs = {L: (abs(r["overshoot_N"] - full["overshoot_N"]), abs(r["steady_rms_N"] - full["steady_rms_N"]))
             for L, r in memory_runs.items() if L is not None}
    ok = {L: d[0] <= tol_over and d[1] <= tol_err for L, d in diffs.items()}
    good = [L for L, v in ok.items() if v]
    verdict = "holds" if all(ok.values()) else ("does not hold" if not good else "inconclusive")
    ours = "; ".join(f"window {L} samples ({L * 0.004:g} s): overshoot off by {fmt(d[0])} N, steady RMS by {fmt(d[1])} N"
                     for L, d in diffs.items())
    return _claim("memory", TITLES["memory"],
                  "real-time FO operators follow the short-memory principle", ours, verdict,
                  f"FO-AIC (GL, sigma = 0.05, 10 s) with a memory window against full memory; accepted when the "
                  f"overshoot is within {fmt(tol_over)} N (the Fig. 7 reading tolerance) and the steady RMS error within "
                  f"{fmt(tol_err)} N (Fig. 8's).", source="Sec. 2",
                  condition=None if verdict != "inconclusive" else f"holds for windows of {min(good)} samples and more"), None


def eq21_defuzzification(max_diff, sigma_max):
    """Eq. 21 against the text's 'center of gravity': eq. 21 is a weighted average of the output-set centres.

    Parameters
    ----------
    max_diff : float
        Largest difference of sigma between eq. 21 and the Mamdani centroid over the input grid.
    sigma_max : float
        The schedule's largest sigma (the scale of the difference).

    Returns
    -------
    tuple
        ``(claim dict, verdict over the space or None)``.
    """
    from ..paper.claims import fmt

    return _claim("eq21", TITLES["eq21"], "'the center of gravity defuzzification "
                  "technique ... (21)'", f"eq. 21 (weighted average of the output centres, product weights) against the "
                  f"Mamdani centroid: sigma differs by up to {fmt(max_diff)} ({fmt(100 * max_diff / sigma_max, 2)} % of "
                  "sigma_max) over the input grid", "does not hold",
                  "Eq. 21 sums rule weights times output centres (a height / weighted-average method); a centre of "
                  "gravity integrates the aggregated output set. The simulator offers both (FuzzyScheduler defuzz).",
                  source="eq. 21, Sec. 3.4", category="erratum"), None


def mapping_efficiency(order, n_steps):
    """Sec. 1, 3.2: the beta mapping (eq. 9) to integer-order impedances 'improves computational efficiency'.

    Parameters
    ----------
    order : int
        Oustaloup order N of the comparison filter.
    n_steps : int
        Steps of the run (the GL memory at its end).

    Returns
    -------
    tuple
        ``(claim dict, verdict over the space or None)``.
    """
    states = {"beta-mapped (eq. 9)": 2, f"Oustaloup (N = {order})": 2 * order + 1 + 2,
              f"GL full memory after {n_steps} steps": n_steps}
    ours = ", ".join(f"{k}: {v} numbers per step" for k, v in states.items())
    return _claim("efficiency", TITLES["efficiency"],
                  "improves computational efficiency", ours, "holds",
                  "Work per control step: the mapped model is a two-state filter, cheaper than an Oustaloup filter and "
                  "than the GL sum whose memory grows with time. Whether it is still the FO impedance is another claim "
                  "(eq. 9 approximates the FO impedance: partly).", source="Sec. 1, 3.2"), None


def conclusion_vs_sec42(landing_same_peak_rel):
    """Sec. 5 says FO 'significantly reduces peak contact force overshoot' with no exception; Sec. 4.2 says
    neither controller reduces the landing overshoot.

    Parameters
    ----------
    landing_same_peak_rel : float
        Relative difference of the two landing peaks measured by the quadruped section.

    Returns
    -------
    tuple
        ``(claim dict, verdict over the space or None)``.
    """
    return _claim("conclusion", TITLES["conclusion"],
                  "stated without exception", "Sec. 4.2: at landing 'neither of the control strategies ... effectively "
                  "reduces the oscillatory overshooting contact force'; the Sec. 4.2 claim of the quadruped section "
                  f"measures the two landing peaks within {100 * landing_same_peak_rel:g} %", "does not hold",
                  "As written the conclusion contradicts the paper's own Sec. 4.2 (landing); it holds for the 1-DOF "
                  "contact of Sec. 4.1 and for the walking peaks only, which are judged in their own claims.",
                  source="Sec. 5, Sec. 4.2", category="erratum"), None

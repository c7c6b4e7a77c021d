"""Report section: the quadruped walking experiment of Sec. 4.2 on MuJoCo (Fig. 11 analogue) and
the sensitivity study that judges its claims over the settings the paper does not state."""
from .section import Section

TITLE = "Quadruped walking on MuJoCo (Sec. 4.2, Fig. 11)"


def _fmt(v):
    return f"{v:.3g}" if isinstance(v, float) else str(v)


def _over_settings(study, holds):
    # the study's own rule (fraction of settings) for any per-setting outcome
    from ..paper.quadruped.study import study_verdict

    rows = [r for r in study.unique_rows() if r["fo_below_pd"] is not None]  # the default once
    yes = [f"{r['parameter']} = {r['value']:g}" for r in rows if holds(r)]
    frac = len(yes) / len(rows) if rows else None
    return study_verdict(frac), frac, yes


def fig11_caption(m):
    """The Fig. 11 analogue's caption, from the two runs' metrics (what the figure draws).

    Parameters
    ----------
    m : dict
        ``{"pd": metrics, "fo": metrics}`` of :func:`foanalysis.paper.quadruped.run.run_quadruped`.
    """
    from ..paper import claims as P
    from ..paper.claims import fmt

    return ("Fig. 11 analogue: vertical contact force of the four feet against time under PD (top) and FO impedance "
            "(bottom), scheduled stance of the pair FL/RR shaded; the landing spike at touch-down "
            f"({fmt(m['pd']['touchdown_s'], 2)} s, PD peak {fmt(m['pd']['landing_peak_N'])} N; FO "
            f"{fmt(m['fo']['touchdown_s'], 2)} s, {fmt(m['fo']['landing_peak_N'])} N) and the walking peaks from "
            f"{fmt(m['pd']['walking_from_s'], 2)} s on (largest: PD {fmt(m['pd']['peak_force'])} N, FO "
            f"{fmt(m['fo']['peak_force'])} N, black dashed) against the paper's values (magenta dash-dot: about "
            f"{P.FIG11_PD.value:g} N under PD, below {P.FIG11_FO_LIMIT_N:g} N under FO)")


def _where(rows, holds):
    yes = [f"{r['parameter']} = {r['value']:g}" for r in rows if holds(r)]
    return ", ".join(yes) if yes else "no setting"


def sensitivity_caption(study):
    """The sensitivity figure's caption, from the rows it draws (each setting once, the default once).

    Parameters
    ----------
    study : QuadrupedStudy
        The study drawn.
    """
    from ..paper import claims as P

    rows = [r for r in study.unique_rows() if r["fo_below_pd"] is not None]
    lo, hi = P.FIG11_PD.interval
    return ("Sensitivity of the stance peaks (one setting changed at a time around the default): mean stance peak "
            "(dots) and largest peak (triangles) of PD (red) and FO (blue) against contact softness, gait period, PD "
            f"gain scale, FO order, m_d and b_d; dash-dot: the paper's {P.FIG11_PD.value:g} N (PD) and "
            f"{P.FIG11_FO_LIMIT_N:g} N (FO bound). FO's mean stance peak is below PD's at "
            f"{_where(rows, lambda r: r['fo_below_pd'])}; PD's is within {lo:g}-{hi:g} N at "
            f"{_where(rows, lambda r: lo <= r['pd']['mean_stance_peak'] <= hi)}; FO's largest peak is below "
            f"{P.FIG11_FO_LIMIT_N:g} N at {_where(rows, lambda r: r['fo']['peak_force'] < P.FIG11_FO_LIMIT_N)}")


def build(ctx):
    """The quadruped section: PD and FO walking runs on MuJoCo (Sec. 4.2), the Fig. 11 analogue, the
    sensitivity study and the claims judged from it.

    Paper: Fig. 10, Fig. 11

    Parameters
    ----------
    ctx : ReportContext
        Output folder, quick flag and progress printer (:class:`~foanalysis.report.section.ReportContext`).
    """
    from ..paper import claims as P
    from ..paper.claims import fmt, make_claim
    from ..plotting.quadruped import plot_quadruped_forces
    from ..paper.quadruped.run import DEFAULT_SOLREF, run_quadruped
    from ..paper.quadruped.study import HOLDS_FRACTION, NOT_HOLDS_FRACTION
    from .quadruped_studies import sensitivity_from_studies

    ctx.progress("  PD and FO runs")
    runs = {c: run_quadruped(c, t_end=5.0, drop_height=0.1) for c in ("pd", "fo")}
    paper_lines = {"pd": (P.FIG11_PD.value, f"paper: about {P.FIG11_PD.value:g} N"),
                   "fo": (P.FIG11_FO_LIMIT_N, f"paper: below {P.FIG11_FO_LIMIT_N:g} N")}
    fig = ctx.figure(plot_quadruped_forces([runs["pd"], runs["fo"]], paper=paper_lines), "fig11_quadruped_forces")
    m = {c: r.as_dict()["metrics"] for c, r in runs.items()}
    ctx.progress("  sensitivity study (cached walks of the study engine, shared with the verdicts over the unknowns)")
    # the same study in --quick: its verdict is near a threshold and must not depend on the mode
    study = sensitivity_from_studies(run=True)
    sfig = ctx.figure(study.plot(), "quadruped_sensitivity")
    sens_cap = sensitivity_caption(study)

    keys = [("weight_balance", "weight balance (cycle-averaged summed vertical force / weight)"),
            ("contacts_per_stance", "contact episodes per stance (1 = no bounce)"),
            ("tracking_rms", "free-air swing tracking RMS (m)"),
            ("peak_force", "largest walking peak (N)"), ("mean_stance_peak", "mean peak per stance (N)"),
            ("walking_step_peak_std_N", "std of the stance peaks (N)"), ("walking_steps", "stances (4 legs)"),
            ("landing_peak_N", "landing peak (N)"), ("landing_settle_time_s", "landing settles (s)"),
            ("walk_speed_m_per_s", "walking speed (m/s)"), ("pitch_max_abs_rad", "largest |pitch| walking (rad)"),
            ("fell", "fell")]
    rows = ["| metric | PD | FO impedance |", "|---|---|---|"]
    for k, label in keys:
        rows.append(f"| {label} | {_fmt(m['pd'].get(k))} | {_fmt(m['fo'].get(k))} |")
    srows = ["| setting | PD mean / largest stance peak (N) | FO mean / largest (N) | FO below PD |", "|---|---|---|---|"]
    for r in study.rows:
        p, f = r["pd"], r["fo"]
        srows.append(f"| {r['group']}: {r['parameter']} = {r['value']:g} | {fmt(p['mean_stance_peak'])} / "
                     f"{fmt(p['peak_force'])} | {fmt(f['mean_stance_peak'])} / {fmt(f['peak_force'])} | "
                     f"{r['fo_below_pd']} |")
    pd_w, fo_w = m["pd"]["peak_force"], m["fo"]["peak_force"]
    weight = runs["pd"].settings["weight_N"]
    # "neither ... effectively reduces the oscillatory overshooting contact force" at landing: (a) the peaks of the
    # two controllers within 10 % of each other, (b) the oscillation not settled within the 1 s before walking
    same_peak = (abs(m["fo"]["landing_peak_N"] - m["pd"]["landing_peak_N"])
                 <= P.LANDING_SAME_PEAK_REL * m["pd"]["landing_peak_N"])
    persists = any((m[c]["landing_settle_time_s"] is None) or m[c]["landing_settle_time_s"] >= P.LANDING_SETTLE_S
                   for c in m)
    landing_verdict = P.verdict_all([same_peak, persists])
    v_pd, f_pd, y_pd = _over_settings(study, lambda r: P.fig11_pd_peak_verdict(r["pd"]["mean_stance_peak"]) == "holds")
    v_fo, f_fo, y_fo = _over_settings(study, lambda r: P.fig11_fo_peak_verdict(r["fo"]["peak_force"]) == "holds")
    v_or, f_or = study.verdict, study.fo_below_pd_fraction
    mt = study.matched
    y_or = [f"{r['parameter']} = {r['value']:g}" for r in study.rows if r["fo_below_pd"]]
    rule = (f"over the {len(study.rows)} settings of the sensitivity study: holds in >= {HOLDS_FRACTION:g} of them, "
            f"does not hold in <= {NOT_HOLDS_FRACTION:g}, otherwise inconclusive")

    def cond(verdict, yes):
        return None if verdict != "inconclusive" else "holds for " + ", ".join(yes)

    model_note = ("the contact softness, gait and leg geometry are not given in the paper; the verdict is the "
                  "study's, not one setting's")
    claims = [
        make_claim("Fig. 11: under PD the walking contact peaks reach about 70 N", P.FIG11_PD.printed,
                   f"mean peak per stance {fmt(m['pd']['mean_stance_peak'])} N (largest {fmt(pd_w)} N) in the default "
                   f"run; within {P.FIG11_PD.interval[0]:g}-{P.FIG11_PD.interval[1]:g} N in {fmt(f_pd, 2)} of the "
                   "study's settings", v_pd,
                   f"A step is one stance of one leg; {model_note}.", source="Fig. 11, Sec. 4.2",
                   tolerance=P.FIG11_PD.tolerance_text + "; " + rule, condition=cond(v_pd, y_pd)),
        make_claim("Fig. 11: FO impedance keeps all walking peaks below 50 N", f"< {P.FIG11_FO_LIMIT_N:g} N",
                   f"largest {fmt(fo_w)} N, mean peak per stance {fmt(m['fo']['mean_stance_peak'])} N in the default "
                   f"run; below the bound in {fmt(f_fo, 2)} of the study's settings", v_fo,
                   "With the paper's m_d = 1, b_d = 50, k_d = 1000, alpha = 1.7 (read for 'beta = 1.7') as a Cartesian "
                   f"foot impedance; {model_note}.", source="Fig. 11, Sec. 4.2",
                   tolerance="a bound: the largest walking peak must be below it; " + rule, condition=cond(v_fo, y_fo)),
        make_claim("FO impedance lowers the walking peaks below PD's", "FO < PD",
                   f"mean stance peak PD {fmt(m['pd']['mean_stance_peak'])} N, FO {fmt(m['fo']['mean_stance_peak'])} N "
                   f"at the default contact time constant {DEFAULT_SOLREF[0]:g} s; FO below PD in {fmt(f_or, 2)} of the "
                   "study's settings", v_or,
                   f"Ordering of the mean stance peaks with the paper's gains; {model_note}. At equal free-air "
                   f"tracking (PD gains x {mt['pd_gain_scale']:.2f}, {1e3 * mt['pd']['tracking_rms']:.1f} mm both) "
                   f"the mean stance peaks are PD {fmt(mt['pd']['mean_stance_peak'])} N and FO "
                   f"{fmt(mt['fo']['mean_stance_peak'])} N (FO below PD: {mt['fo_below_pd']}).",
                   source="Fig. 11, Sec. 4.2",
                   tolerance=rule, condition=cond(v_or, y_or)),
        make_claim("Neither controller damps the landing oscillation", "neither", f"landing settles in "
                   f"{fmt(m['pd']['landing_settle_time_s'], 2)} s (PD), {fmt(m['fo']['landing_settle_time_s'], 2)} s "
                   f"(FO); peaks {fmt(m['pd']['landing_peak_N'])} / {fmt(m['fo']['landing_peak_N'])} N", landing_verdict,
                   f"Neither lowers the impact peak ({fmt(m['pd']['landing_peak_N'] / weight, 2)}x (PD) and "
                   f"{fmt(m['fo']['landing_peak_N'] / weight, 2)}x (FO) the weight {fmt(weight)} N on one foot), as the "
                   "paper says, but both oscillations settle "
                   + (f"within the {P.LANDING_SETTLE_S:g} s before walking starts" if not persists
                      else "only partly before walking starts") + ".", source="Fig. 11, Sec. 4.2",
                   tolerance=f"'neither reduces': landing peaks within {100 * P.LANDING_SAME_PEAK_REL:g} % of each "
                             f"other; 'not damped': not settled within {P.LANDING_SETTLE_S:g} s (our reading)"),
    ]
    md = f"""
A planar quadruped in MuJoCo with the paper's masses (trunk 2 kg, upper and lower legs 0.5 kg each) and MIT Mini
Cheetah's leg lengths and drive (hip and knee joints, spherical feet; sources in `quadruped.xml`), 1 ms physics,
4 ms control, dropped from 0.1 m, settling for 1 s, then trotting (0.5 s cycle, duty 0.6, Bezier swing with zero
touch-down velocity). Both controllers are impedances of the foot about its gait reference with the same feed-forward
(leg gravity, swing inertia, stance forces holding trunk height and pitch): PD kp = 1e3 N/m, kd = 1e2 N s/m against
the FO impedance m_d = 1, b_d = 50, k_d = 1000, alpha = 1.7 (the paper's "beta = 1.7" read as the order), the
Grunwald-Letnikov operator on the foot velocity. Form and reasons: `foanalysis.quadruped.cartesian`.

{chr(10).join(rows)}

![{fig11_caption(m)}]({fig})

Sensitivity study (one setting changed at a time around the default; FO below PD in {fmt(f_or, 2)} of the settings,
verdict "{v_or}"). With the paper's gains PD tracks the free-air swing more tightly ({1e3 * m['pd']['tracking_rms']:.1f}
mm against {1e3 * m['fo']['tracking_rms']:.1f} mm); with the PD gains scaled by {mt['pd_gain_scale']:.2f} both track
to {1e3 * mt['fo']['tracking_rms']:.1f} mm, and the mean stance peaks are PD {fmt(mt['pd']['mean_stance_peak'])} N,
FO {fmt(mt['fo']['mean_stance_peak'])} N.

{chr(10).join(srows)}

![{sens_cap}]({sfig})
"""
    numbers = {"metrics": m, "study": study.as_dict()}
    regenerate = [("foanalysis quadruped --controller both --out fig11.png --json", "Fig. 11 analogue and metrics"),
                  ("foanalysis quadruped --study --study-out study.png --json", "the sensitivity study")]
    return Section("quadruped", TITLE, md, numbers, claims, regenerate)

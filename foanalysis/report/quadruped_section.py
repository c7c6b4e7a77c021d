"""Report section: the quadruped walking experiment of Sec. 4.2 on MuJoCo (Fig. 11 analogue)."""
from .build import Section

TITLE = "Quadruped walking on MuJoCo (Sec. 4.2, Fig. 11)"


def _fmt(v):
    return f"{v:.3g}" if isinstance(v, float) else str(v)


def build(ctx):
    """The quadruped section: PD and FO walking runs on MuJoCo (Sec. 4.2), the Fig. 11 analogue and its claims.

    Paper: Fig. 10, Fig. 11

    Parameters
    ----------
    ctx : ReportContext
        Output folder, quick flag and progress printer (:class:`~foanalysis.report.build.ReportContext`).
    """
    from ..plotting.quadruped import plot_quadruped_forces
    from ..quadruped.run import DEFAULT_SOLREF, contact_sensitivity, run_quadruped

    ctx.progress("  PD and FO runs")
    runs = {c: run_quadruped(c, t_end=5.0, drop_height=0.1) for c in ("pd", "fo")}
    from ..paper.claims import FIG11_FO_LIMIT_N, FIG11_PD

    paper_lines = {"pd": (FIG11_PD.value, f"paper: about {FIG11_PD.value:g} N"),
                   "fo": (FIG11_FO_LIMIT_N, f"paper: below {FIG11_FO_LIMIT_N:g} N")}
    fig = ctx.figure(plot_quadruped_forces([runs["pd"], runs["fo"]], paper=paper_lines), "fig11_quadruped_forces")
    m = {c: r.as_dict()["metrics"] for c, r in runs.items()}
    ctx.progress("  contact-softness sensitivity")
    timeconsts = (0.005, 0.02) if ctx.quick else (0.004, 0.005, 0.01, 0.02)
    sens = {c: contact_sensitivity(c, timeconsts=timeconsts, t_end=5.0, drop_height=0.1) for c in ("pd", "fo")}

    keys = [("landing_peak_N", "landing peak (N)"), ("landing_settle_time_s", "landing settles (s)"),
            ("walking_peak_N", "walking peak (N)"), ("walking_step_peak_mean_N", "mean peak per step (N)"),
            ("walking_step_peak_std_N", "std of the step peaks (N)"), ("walking_steps", "steps (stances, 4 legs)"),
            ("walking_contact_episodes_per_step", "contact episodes per stance (bounces + 1)"),
            ("walking_touchdown_speed_mean_m_per_s", "touch-down speed (m/s)"), ("walk_speed_m_per_s", "walking speed (m/s)"),
            ("fell", "fell")]
    rows = ["| metric | joint PD | FO impedance |", "|---|---|---|"]
    for k, label in keys:
        a, b = m["pd"].get(k), m["fo"].get(k)
        rows.append(f"| {label} | {_fmt(a)} | {_fmt(b)} |")
    srows = ["| solref timeconst (s) | PD walking peak / mean per step (N) | FO walking peak / mean per step (N) |",
             "|---|---|---|"]
    for sp, sf in zip(sens["pd"], sens["fo"]):
        srows.append(f"| {sp['solref'][0]:g} | {sp['walking_peak_N']:.0f} / {sp['walking_step_peak_mean_N']:.0f} | "
                     f"{sf['walking_peak_N']:.0f} / {sf['walking_step_peak_mean_N']:.0f} |")
    from ..paper import claims as P
    from ..paper.claims import fmt, make_claim

    pd_w, fo_w = m["pd"]["walking_peak_N"], m["fo"]["walking_peak_N"]
    weight = runs["pd"].settings["weight_N"]
    # "neither ... effectively reduces the oscillatory overshooting contact force" at landing: (a) the peaks of the
    # two controllers within 10 % of each other, (b) the oscillation not settled within the 1 s before walking
    same_peak = (abs(m["fo"]["landing_peak_N"] - m["pd"]["landing_peak_N"])
                 <= P.LANDING_SAME_PEAK_REL * m["pd"]["landing_peak_N"])
    persists = any((m[c]["landing_settle_time_s"] is None) or m[c]["landing_settle_time_s"] >= P.LANDING_SETTLE_S
                   for c in m)
    landing_verdict = P.verdict_all([same_peak, persists])
    soft = [f"{sp['solref'][0]:g} s" for sp in sens["pd"]]
    pd_by_soft = {lab: P.fig11_pd_peak_verdict(sp["walking_step_peak_mean_N"]) == "holds"
                  for lab, sp in zip(soft, sens["pd"])}
    fo_by_soft = {lab: P.fig11_fo_peak_verdict(sf["walking_peak_N"]) == "holds" for lab, sf in zip(soft, sens["fo"])}
    order_by_soft = {lab: sf["walking_peak_N"] < sp["walking_peak_N"]
                     for lab, sp, sf in zip(soft, sens["pd"], sens["fo"])}
    model_note = ("the leg lengths, foot geometry, gait and contact model are not given in the paper, so a verdict that "
                  "flips with the contact softness is inconclusive")
    v_pd, c_pd = P.verdict_over_conditions(pd_by_soft, "contact time constant")
    v_fo, c_fo = P.verdict_over_conditions(fo_by_soft, "contact time constant")
    v_or, c_or = P.verdict_over_conditions(order_by_soft, "contact time constant")
    lo, hi = P.FIG11_PD.interval
    claims = [
        make_claim("Fig. 11: under joint PD the walking contact peaks reach about 70 N", P.FIG11_PD.printed,
                   f"mean peak per stance {fmt(m['pd']['walking_step_peak_mean_N'])} N (max {fmt(pd_w)} N); over the "
                   "contact softnesses: " + ", ".join(f"{lab} {fmt(sp['walking_step_peak_mean_N'])} N"
                                                      for lab, sp in zip(soft, sens["pd"])), v_pd,
                   "A step is one stance of one leg (gait cycle windows); the feet bounce within a stance "
                   f"({m['pd']['walking_contact_episodes_per_step']:.1f} contact episodes per stance under PD); "
                   + model_note + ".", source="Fig. 11, Sec. 4.2", tolerance=P.FIG11_PD.tolerance_text, condition=c_pd),
        make_claim("Fig. 11: FO impedance keeps all walking peaks below 50 N", f"< {P.FIG11_FO_LIMIT_N:g} N",
                   f"max {fmt(fo_w)} N, mean peak per step {fmt(m['fo']['walking_step_peak_mean_N'])} N; largest peak "
                   "over the contact softnesses: " + ", ".join(f"{lab} {fmt(sf['walking_peak_N'])} N"
                                                               for lab, sf in zip(soft, sens["fo"])), v_fo,
                   "With the paper's m_d = 1, b_d = 50, k_d = 1000, alpha = 1.7 (read for 'beta = 1.7') in a position-"
                   "based scheme; " + model_note + ".", source="Fig. 11, Sec. 4.2",
                   tolerance="a bound: the largest walking peak must be below it", condition=c_fo),
        make_claim("FO impedance lowers the walking peaks below PD's", "FO < PD",
                   f"PD {fmt(pd_w)} N, FO {fmt(fo_w)} N at the default contact time constant {DEFAULT_SOLREF[0]:g} s; " + ", ".join(
                       f"{lab}: PD {fmt(sp['walking_peak_N'])} / FO {fmt(sf['walking_peak_N'])} N"
                       for lab, sp, sf in zip(soft, sens["pd"], sens["fo"])), v_or,
                   "Ordering of the largest walking peaks; " + model_note + ".", source="Fig. 11, Sec. 4.2",
                   condition=c_or),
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
A planar quadruped in MuJoCo (body 2 kg, upper and lower legs 0.5 kg each, hip and knee joints, spherical feet,
1 ms physics with 4 ms control), dropped from 0.1 m, settling for 1 s, then trotting (0.5 s cycle). Joint PD
(kp = 1e3, kd = 1e2, as MuJoCo position servos: a sampled PD at 4 ms with these gains is unstable) against the FO
impedance m_d = 1, b_d = 50, k_d = 1000, alpha = 1.7 (the paper's "beta = 1.7" read as the order), realised by the
Grunwald-Letnikov operator in the paper's position-based scheme. Model and controller choices:
`foanalysis quadruped --help` and `foanalysis.quadruped`.

{chr(10).join(rows)}

![Fig. 11 analogue: vertical contact force of the four feet against time under joint PD (top) and FO impedance (bottom); the landing spike at touch-down ({fmt(m['pd']['touchdown_s'], 2)} s, PD peak {fmt(m['pd']['landing_peak_N'])} N; FO {fmt(m['fo']['touchdown_s'], 2)} s, {fmt(m['fo']['landing_peak_N'])} N) and the walking peaks from {fmt(m['pd']['walking_from_s'], 2)} s on (largest: PD {fmt(pd_w)} N, FO {fmt(fo_w)} N, black dashed) against the paper's values (magenta dash-dot: about {P.FIG11_PD.value:g} N under PD, below {P.FIG11_FO_LIMIT_N:g} N under FO)]({fig})

How the walking peaks move with MuJoCo's soft-contact time constant (solref, damping ratio 1):

{chr(10).join(srows)}
"""
    numbers = {"metrics": m, "contact_sensitivity": sens}
    regenerate = [("foanalysis quadruped --controller both --out fig11.png --json", "Fig. 11 analogue and metrics")]
    return Section("quadruped", TITLE, md, numbers, claims, regenerate)

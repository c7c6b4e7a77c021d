"""Report section: the quadruped walking experiment of Sec. 4.2 on MuJoCo (Fig. 11 analogue)."""
from .build import Section, claim

TITLE = "Quadruped walking on MuJoCo (Sec. 4.2, Fig. 11)"


def _fmt(v):
    return f"{v:.3g}" if isinstance(v, float) else str(v)


def _close70(metrics):
    # "about 70 N": the mean stance peak within 30 % of it
    return abs(metrics["walking_step_peak_mean_N"] - 70.0) <= 0.3 * 70.0


def build(ctx):
    from ..plotting.quadruped import plot_quadruped_forces
    from ..quadruped.run import contact_sensitivity, run_quadruped

    ctx.progress("  PD and FO runs")
    runs = {c: run_quadruped(c, t_end=5.0, drop_height=0.1) for c in ("pd", "fo")}
    fig = ctx.figure(plot_quadruped_forces([runs["pd"], runs["fo"]]), "fig11_quadruped_forces")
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
    pd_w, fo_w = m["pd"]["walking_peak_N"], m["fo"]["walking_peak_N"]
    claims = [
        claim("Fig. 11: under joint PD the walking contact peaks reach about 70 N", "~70 N",
              f"max {pd_w:.0f} N, mean peak per stance {m['pd']['walking_step_peak_mean_N']:.0f} N", _close70(m["pd"]),
              "A step is one stance of one leg (gait cycle windows); the feet bounce within a stance "
              f"({m['pd']['walking_contact_episodes_per_step']:.1f} contact episodes per stance under PD). Peaks depend "
              "on MuJoCo's contact softness (table) and on the model dimensions, which the paper does not give."),
        claim("Fig. 11: FO impedance keeps all walking peaks below 50 N", "< 50 N",
              f"max {fo_w:.0f} N, mean peak per step {m['fo']['walking_step_peak_mean_N']:.0f} N", fo_w < 50.0,
              "With the paper's m_d = 1, b_d = 50, k_d = 1000, alpha = 1.7 (read for 'beta = 1.7') in a position-based "
              "scheme, the feet touch down faster than under PD and the peaks are higher; see the sensitivity table."),
        claim("FO impedance lowers the walking peaks below PD's", "FO < PD", f"PD {pd_w:.0f} N, FO {fo_w:.0f} N",
              fo_w < pd_w, "Ordering of the maxima in our model at the default contact softness."),
        claim("Neither controller damps the landing oscillation", "neither", f"landing settles in "
              f"{m['pd']['landing_settle_time_s']:.2f} s (PD), {m['fo']['landing_settle_time_s']:.2f} s (FO); peaks "
              f"{m['pd']['landing_peak_N']:.0f} / {m['fo']['landing_peak_N']:.0f} N", None,
              "Neither lowers the impact peak (about 10x the weight), as the paper says, but both oscillations die out "
              "within the 1 s settling window."),
    ]
    md = f"""
A planar quadruped in MuJoCo (body 2 kg, upper and lower legs 0.5 kg each, hip and knee joints, spherical feet,
1 ms physics with 4 ms control), dropped from 0.1 m, settling for 1 s, then trotting (0.5 s cycle). Joint PD
(kp = 1e3, kd = 1e2, as MuJoCo position servos: a sampled PD at 4 ms with these gains is unstable) against the FO
impedance m_d = 1, b_d = 50, k_d = 1000, alpha = 1.7 (the paper's "beta = 1.7" read as the order), realised by the
Grunwald-Letnikov operator in the paper's position-based scheme. Model and controller choices:
`foanalysis quadruped --help` and `foanalysis.quadruped`.

{chr(10).join(rows)}

![Fig. 11 analogue: vertical contact force of the four feet against time under joint PD (top) and FO impedance (bottom); look at the landing spike near 0.15 s and at the walking peaks after 1.5 s]({fig})

How the walking peaks move with MuJoCo's soft-contact time constant (solref, damping ratio 1):

{chr(10).join(srows)}
"""
    numbers = {"metrics": m, "contact_sensitivity": sens}
    regenerate = [("foanalysis quadruped --controller both --out fig11.png --json", "Fig. 11 analogue and metrics")]
    return Section("quadruped", TITLE, md, numbers, claims, regenerate)

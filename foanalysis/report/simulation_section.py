"""Report section: the 1-DOF contact simulations of Sec. 4.1 (Fig. 3, 7, 8, 9 analogues) and their claims."""
import numpy as np

from .build import Section, claim

TITLE = "Contact simulations of Sec. 4.1 (Fig. 3, 7, 8, 9)"

# A value read off a figure of the paper "holds" when ours is within max(3 N, 50 %) of it.
ABS_TOL_N, REL_TOL = 3.0, 0.5


def _close(ours, paper):
    return abs(ours - paper) <= max(ABS_TOL_N, REL_TOL * abs(paper))


def _settle_after(t, dev, t0, t1, band, dwell=0.2):
    """Time after ``t0`` until ``|dev|`` stays within ``band`` up to ``t1``, per run.

    NaN when the run is never in band for at least ``dwell`` seconds before ``t1``.
    """
    m = (t >= t0) & (t <= t1)
    tt, d = t[m], np.abs(dev[:, m])
    outside = d > band
    # last sample outside the band, per run
    last = np.where(outside.any(axis=1), tt.size - 1 - np.argmax(outside[:, ::-1], axis=1), -1)
    settle = np.where(last < 0, 0.0, tt[np.minimum(last + 1, tt.size - 1)] - t0)
    return np.where((last >= tt.size - 1) | (t1 - t0 - settle < dwell), np.nan, settle)


def build(ctx):
    from ..plotting.simulation import plot_contact_force, plot_fig3, plot_fig9, plot_force_error, plot_sweep
    from ..simulation import compare_controllers, fig3_scenario, fig9_scenario, kd_sweep, sweep_stability
    from ..simulation.controllers import DEFAULT_K_D, PAPER_NUMBERS

    ctx.progress("  six controllers (Fig. 7/8)")
    cmp = compare_controllers(sigma=0.05, t_end=10.0)
    fig7 = ctx.figure(plot_contact_force(cmp, window=(0.0, 1.5), title="Fig. 7 analogue: contact transient"), "fig7_transient")
    fig8 = ctx.figure(plot_force_error(cmp, window=(8.0, 10.0), title="Fig. 8 analogue: steady-state tracking"), "fig8_steady")
    met = {c: {k: v[i].item() if np.ndim(v[i]) == 0 else v[i] for k, v in cmp.metrics.items()}
           for i, c in enumerate(cmp.controller)}
    ctx.progress("  Fig. 3 (orders, three force profiles)")
    f3 = fig3_scenario(t_end=2.0 if ctx.quick else 5.0)
    fig3 = ctx.figure(plot_fig3(f3), "fig3_orders")
    ctx.progress("  Fig. 9 (stiffness step at 4 s, rise 6-8 s)")
    f9 = fig9_scenario(t_end=10.0)
    fig9 = ctx.figure(plot_fig9(f9), "fig9_stiffness")
    ctx.progress("  k_d sweep of IO-IC / FO-IC")
    kd = kd_sweep(t_end=4.0 if ctx.quick else 10.0)
    ctx.progress("  FO controllers at alpha = 2 (the GL scheme of the FO rows, integer order)")
    gl2 = compare_controllers(sigma=0.05, t_end=3.0, alpha=2.0, controllers=("fo-ic", "fo-aic", "fuzzy-fo-aic"))
    over2 = dict(zip(gl2.controller, gl2.metrics["overshoot_N"].tolist()))
    ctx.progress("  sigma sweeps of FO-AIC: eq. 10 filter and GL operator (ideal tracking and full plant)")
    sweep_t = 5.0 if ctx.quick else 8.0
    sw = sweep_stability("sigma", np.linspace(0.0, 0.4, 21 if ctx.quick else 81), t_end=sweep_t)
    fig_sw = ctx.figure(plot_sweep(sw), "sigma_sweep")
    sw_gl = sweep_stability("sigma", np.linspace(0.0, 2.0, 21 if ctx.quick else 41), realisation="gl", t_end=sweep_t)
    fig_sw_gl = ctx.figure(plot_sweep(sw_gl), "sigma_sweep_gl")

    names = list(cmp.controller)
    over = {c: met[c]["overshoot_N"] for c in names}
    sse = {c: met[c]["steady_state_error_N"] for c in names}
    # Fig. 7 ranking of the paper, highest first, with its ties as groups.
    groups = [["io-aic"], ["fuzzy-io-aic", "io-ic"], ["fo-aic"], ["fuzzy-fo-aic", "fo-ic"]]
    ranking_ok = all(min(over[a] for a in g1) > max(over[b] for b in g2) for g1, g2 in zip(groups, groups[1:]))
    ours_rank = sorted(names, key=lambda c: -over[c])

    # the last run of each Fig. 3 batch is IO-AIC (exact ZOH filter), not FO-AIC at alpha = 2
    f3_over = {k: dict(zip([("IO-AIC (ZOH)" if c == "io-aic" else f"a={a:g}") for c, a in zip(r.controller, r.alpha)],
                           r.metrics["overshoot_N"].tolist())) for k, r in f3.items()}
    fo_rows = {k: r.metrics["overshoot_N"][:-1] for k, r in f3.items()}
    lower_order_less = all(bool(np.all(np.diff(v) > 0)) for v in fo_rows.values())

    step9 = f9["step"]
    dev = step9.force - step9.f_d[None, :]
    settle = dict(zip(step9.controller, _settle_after(step9.t, dev, 4.0, 6.0, 1.5).tolist()))
    lost9 = [c for c, lost in zip(step9.controller, step9.metrics["contact_lost"]) if lost]
    ramp9 = f9["ramp"]
    m68 = ramp9.t >= 6.0
    p2p = dict(zip(ramp9.controller, np.ptp(ramp9.force[:, m68], axis=1).tolist()))
    # Eq. 4 with the stiffness the steady window actually sees (mean of k_e(t) over it).
    ss_kd = kd.t >= kd.t[-1] - 2.0
    k_ss = float(np.mean(kd.k_e[ss_kd]))
    kd_rows = ["| controller | k_d (N/m) | overshoot (N) | steady-state error (N) | "
               f"eq. 4: k_d F_d/(k_d + k_e), k_e = {k_ss:.0f} N/m |", "|---|---|---|---|---|"]
    for i, c in enumerate(kd.controller):
        kd_rows.append(f"| {c} | {kd.k_d[i]:g} | {kd.metrics['overshoot_N'][i]:.3g} | "
                       f"{kd.metrics['steady_state_error_N'][i]:.3g} | {kd.k_d[i] * 30 / (kd.k_d[i] + k_ss):.3g} |")
    k_cmp = float(np.mean(cmp.k_e[cmp.t >= cmp.t[-1] - 2.0]))
    kd_lo, kd_hi = (e * k_cmp / (30.0 - e) for e in (0.2, 0.3))
    rows = ["| controller | peak (N) | overshoot (N) | paper Fig. 7 (N) | settling (s) | steady-state RMS error (N) | "
            "paper Fig. 8 (N) | stable |", "|---|---|---|---|---|---|---|---|"]
    for c in names:
        p = PAPER_NUMBERS.get(c, {})
        rows.append(f"| {c} | {met[c]['peak_N']:.3g} | {over[c]:.3g} | {p.get('figure_7_overshoot_N', '')} | "
                    f"{met[c]['settling_time_s']:.3g} | {sse[c]:.3g} | {p.get('figure_8_steady_state_error_N', '')} | "
                    f"{bool(met[c]['stable'])} |")

    claims = [claim("Fig. 7 overshoot ranking IO-AIC > Fuzzy-IO-AIC ~ IO-IC > FO-AIC > Fuzzy-FO-AIC ~ FO-IC",
                    "30 > 15 ~ 15 > 10 > 2 ~ 2 N", "ours: " + " > ".join(f"{c} {over[c]:.1f}" for c in ours_rank),
                    ranking_ok, "Order of the paper's groups checked with its ties; values below.")]
    for c in names:
        pv = PAPER_NUMBERS[c]["figure_7_overshoot_N"]
        scheme = ("Grunwald-Letnikov operator (alpha = 1.3)" if c.startswith(("fo", "fuzzy-fo"))
                  else "exact ZOH integer-order filter")
        claims.append(claim(f"Fig. 7 overshoot of {c}", f"~{pv:g} N", f"{over[c]:.2f} N", _close(over[c], pv),
                            f"Agreement = within max({ABS_TOL_N:g} N, {REL_TOL:.0%}) of the value read off the figure; "
                            f"{scheme}; k_d = {DEFAULT_K_D:g} N/m for the -IC controllers; the robot starts at rest "
                            "on the surface."))
    claims.append(claim("FO lowers the overshoot because of its order, not its discretisation", "(implied by Fig. 7)",
                        f"GL scheme at alpha = 2: FO-AIC {over2['fo-aic']:.1f} N, FO-IC {over2['fo-ic']:.1f} N, "
                        f"Fuzzy-FO-AIC {over2['fuzzy-fo-aic']:.1f} N; at alpha = 1.3: {over['fo-aic']:.1f}, "
                        f"{over['fo-ic']:.1f}, {over['fuzzy-fo-aic']:.1f} N; ZOH IO rows: {over['io-aic']:.1f}, "
                        f"{over['io-ic']:.1f}, {over['fuzzy-io-aic']:.1f} N", over['fo-aic'] < over2['fo-aic'],
                        "Same GL discretisation at alpha = 2 against alpha = 1.3 isolates the order; the rest of the gap "
                        "to the IO rows comes from the discretisation (backward-difference GL against exact ZOH)."))
    for c in ("io-ic", "fo-ic"):
        claims.append(claim(f"Fig. 8 steady-state error of {c}", "0.2-0.3 N", f"{sse[c]:.3g} N at k_d = {DEFAULT_K_D:g}",
                            0.2 <= sse[c] <= 0.3,
                            f"Set by eq. 4, k_d F_d/(k_d + k_e): with the mean k_e = {k_cmp:.0f} N/m of the last 2 s, "
                            f"0.2-0.3 N needs k_d of {kd_lo:.0f}-{kd_hi:.0f} N/m, which the paper does not state (k_d table)."))
    for c in ("io-aic", "fuzzy-io-aic", "fo-aic", "fuzzy-fo-aic"):
        osc = bool(met[c]["oscillating"])
        why = ("larger than printed: a sustained friction limit cycle (oscillating flag set; it vanishes without "
               "friction)" if osc and sse[c] > 0.1 else
               "smaller than printed: the FO filter tracks the stiffness ripple closely" if sse[c] < 0.016 else
               "close to the printed value")
        claims.append(claim(f"Fig. 8 steady-state error of {c}", "~0.04 N", f"{sse[c]:.3g} N",
                            0.016 <= sse[c] <= 0.1, f"Agreement = within a factor 2.5 of 0.04 N; ours is {why}. RMS over "
                            "the last 2 s of a 10 s run with k_e = 8000 + 800 sin(pi t/2)."))
    claims += [
        claim("Fig. 3: lowering the order lowers the contact overshoot (FO-AIC, all three force profiles)",
              "qualitative", "; ".join(f"{k}: " + ", ".join(f"{a} {v:.1f} N" for a, v in d.items()) for k, d in f3_over.items()),
              lower_order_less, "Overshoot rises monotonically with alpha in every profile."),
        claim("Fig. 9: after the stiffness step at 4 s FO converges faster than IO",
              "qualitative", ", ".join(f"{c} {v:.2f} s" if np.isfinite(v) else f"{c} never" for c, v in settle.items()),
              bool(np.nan_to_num(settle["fo-ic"], nan=9) < np.nan_to_num(settle["io-ic"], nan=9)
                   and np.nan_to_num(settle["fuzzy-fo-aic"], nan=9) < np.nan_to_num(settle["fuzzy-io-aic"], nan=9)),
              "Time after 4 s until |f - f_d| stays within 1.5 N (5 % of F_d) up to 6 s (at least 0.2 s in band). "
              f"Contact lost after the step: {', '.join(lost9) if lost9 else 'none'}."),
        claim("Fig. 9: under rising stiffness (6-8 s) Fuzzy-IO-AIC oscillates most and FO suppresses it",
              "qualitative", "peak-to-peak force after 6 s: " + ", ".join(f"{c} {v:.2f} N" for c, v in p2p.items()),
              bool(p2p["fuzzy-io-aic"] == max(p2p.values()) and max(p2p["fo-ic"], p2p["fuzzy-fo-aic"])
                   < min(p2p["io-ic"], p2p["fuzzy-io-aic"])), "From the 'ramp' stiffness profile."),
    ]
    gl_on = {m: (d["last_stable"], d["first_unstable"]) for m, d in sw_gl.modes.items()}
    claims.append(claim("The sigma bounds (eq. 17-20) describe the FO-AIC controller as simulated with the exact FO operator",
                        "(the bounds are derived for the eq. 10 filter)",
                        "GL operator loses stability at sigma " + ", ".join(
                            f"{lo}..{hi} ({m})" for m, (lo, hi) in gl_on.items())
                        + f"; exact bound of the eq. 10 filter {float(np.asarray(sw.predicted['exact'])):.3g}", False,
                        "The bounds hold for the eq. 10 filter (sweep above); the true FO impedance tolerates several "
                        "times larger update rates, so eq. 20 says nothing about the controller the paper simulates."))
    md = f"""
The 1-DOF robot of Sec. 4.1 (true mass 0.8 kg, model 1 kg, viscous 1 N s/m and Coulomb 3 N friction), a
position-based impedance scheme with an inner position controller, a unilateral spring environment
k_e = 8000 + 800 sin(pi t/2) N/m, the controller at T = 4 ms, F_d = 30 N step, sigma = 0.05 (sigma_max for the
fuzzy ones), FO impedance by the Grunwald-Letnikov operator (alpha = 1.3), k_d = {DEFAULT_K_D:g} N/m for IO-IC and
FO-IC (the paper gives none: b_d^2/(4 m_d), the critically damped IO impedance). Modelling choices are in
`foanalysis simulate --help` and the `foanalysis.simulation` docstrings.

{chr(10).join(rows)}

![Fig. 7 analogue: contact force of the six controllers during the first 1.5 s; compare the overshoot above the dashed 30 N line, largest for IO-AIC and smallest for the FO controllers]({fig7})

![Fig. 8 analogue: force error f_e - f_d over 8-10 s; the adaptive controllers settle near zero while IO-IC and FO-IC keep the offset eq. 4 predicts for the chosen k_d]({fig8})

How the -IC results move with k_d (the steady error follows eq. 4 with the mean stiffness of the steady window;
FO-IC's overshoot stays near zero):

{chr(10).join(kd_rows)}

![Fig. 3 analogue: FO-AIC for alpha = 1.1 to 1.9 and IO-AIC under a constant, a slope and a sine desired force; the overshoot at contact grows with the order]({fig3})

![Fig. 9 analogue: IO-IC, Fuzzy-IO-AIC, FO-IC and Fuzzy-FO-AIC with a stiffness step at 4 s (top) and rising stiffness over 6-8 s (bottom); the dotted grey line is k_e]({fig9})

![Sigma sweep of FO-AIC (eq. 10 realisation, constant k_e = 8000): measured growth rate of the force deviation against sigma with the printed, derived and exact bounds; the simulated loss of stability sits on the exact bound]({fig_sw})

![The same sweep with the FO impedance realised by the Grunwald-Letnikov operator (the realisation of Fig. 7/8): the loss of stability lies several times beyond the bounds, which are derived for the eq. 10 filter only]({fig_sw_gl})

The IO rows use the exact zero-order-hold integer-order filter; the FO rows the Grunwald-Letnikov operator
(backward-difference based). The same GL scheme at alpha = 2 gives overshoots of
{over2['fo-aic']:.1f} N (FO-AIC), {over2['fo-ic']:.1f} N (FO-IC) and {over2['fuzzy-fo-aic']:.1f} N (Fuzzy-FO-AIC): the gap between
these and the alpha = 1.3 rows is the effect of the order, the rest of the gap to the IO rows that of the discretisation.
The slope profile of Fig. 3 adds 4 N/s to the 30 N step, so its contact transient equals the step's.
"""
    numbers = {
        "controllers": met, "k_d": DEFAULT_K_D, "ranking": ours_rank, "fig3_overshoot_N": f3_over,
        "fig9_settling_after_step_s": settle, "fig9_peak_to_peak_after_6s_N": p2p,
        "k_d_sweep": [{"controller": c, "k_d": float(kd.k_d[i]), "overshoot_N": float(kd.metrics["overshoot_N"][i]),
                       "steady_state_error_N": float(kd.metrics["steady_state_error_N"][i])}
                      for i, c in enumerate(kd.controller)],
        "sigma_sweep": {m: {"first_unstable": d["first_unstable"], "last_stable": d["last_stable"]}
                        for m, d in sw.modes.items()},
        "sigma_sweep_bounds": {k: float(np.asarray(sw.predicted[k])) for k in ("printed", "derived", "exact")},
        "sigma_sweep_gl": {m: {"last_stable": lo, "first_unstable": hi} for m, (lo, hi) in gl_on.items()},
        "overshoot_gl_alpha_2_N": over2,
        "k_e_mean_steady_window": k_cmp,
    }
    regenerate = [("foanalysis simulate --controller all --out fig7.png --json", "Fig. 7/8 analogues (six controllers)"),
                  ("foanalysis simulate --controller fo-aic --force sine --out fo_aic_sine.png", "one Fig. 3 panel"),
                  ("foanalysis simulate --controller all --environment step --out fig9_step.png", "Fig. 9 (stiffness step)"),
                  ("foanalysis simulate sweep --param sigma --range 0 0.4 --points 81 --t-end 8", "the sigma sweep (eq. 10)"),
                  ("foanalysis simulate sweep --param sigma --range 0 2 --points 41 --t-end 8 --realisation gl",
                   "the sigma sweep (GL operator)")]
    return Section("simulation", TITLE, md, numbers, claims, regenerate)

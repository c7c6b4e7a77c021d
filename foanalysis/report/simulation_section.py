"""Report section: the 1-DOF contact simulations of Sec. 4.1 (Fig. 3, 7, 8, 9 analogues) and their claims.

Runs the simulations, renders tables and figures; every verdict comes from :mod:`foanalysis.paper.claims`.
"""
import numpy as np

from ..deprecation import REALISATION_ALIASES, with_old_keys
from ..paper.params import PAPER_DEFAULT, PAPER_SCENARIO
from ..paper.simulation.controllers import ADAPTIVE_NAMES, CONTROLLERS, get_controller
from .section import Section
from .sweep_captions import FIT_MIN_RATE, sweep_caption, sweep_facts

TITLE = "Contact simulations of Sec. 4.1 (Fig. 3, 7, 8, 9)"

# from the controller specs' flags, in their order
FO_NAMES = tuple(n for n, c in CONTROLLERS.items() if c.fractional)  # fo-ic, fo-aic, fuzzy-fo-aic
ADAPTIVE = ADAPTIVE_NAMES  # io-aic, fuzzy-io-aic, fo-aic, fuzzy-fo-aic
REALISATION_LABEL = {"gl": "GL operator", "oustaloup": "Oustaloup", "beta_mapped": "beta-mapped (eq. 9)",
                     "eq10": "eq. 10 filter"}
SIGMAS = (0.01, 0.02, 0.03, 0.04, 0.05)  # the paper's range 0 <= sigma <= 0.05, sampled
K_D_VALUES = (25.0, 50.0, 75.0, 100.0, 150.0, 250.0, PAPER_DEFAULT.k_d, 1000.0, 2000.0)


def law_of(controller, realisation):
    """Which adaptive law a simulated controller uses (module docstring of foanalysis.paper.simulation.controllers).

    Parameters
    ----------
    controller : str
        A controller name.
    realisation : str
        Its FO realisation.
    """
    spec = get_controller(controller)
    if not spec.adaptive:
        return "none (k_d, rho = 0)"
    if spec.fractional and realisation == "eq10":
        return "eq. 11: rho += sigma beta(1-beta) c / b_d"
    return "eq. 7 gain: rho += sigma c / b_d (no beta(1-beta))"


def _subset(res, start, n):
    """Runs ``start..start+n`` of a batch as a result of their own (traces and metrics sliced)."""
    from ..paper.simulation.loop import ContactResult

    sl = slice(start, start + n)
    return ContactResult(res.t, res.force[sl], res.sigma[sl], res.position[sl], res.command[sl], res.f_d, res.k_e,
                         res.controller[sl], res.realisation[sl], res.sigma_param[sl], res.alpha[sl], res.k_d[sl],
                         res.t_diverged[sl], {k: v[sl] for k, v in res.metrics.items()}, res.settings)


def _per_run(res, key):
    return dict(zip(res.controller, np.asarray(res.metrics[key], dtype=float).tolist()))


def build(ctx):
    """Build the simulation section of the report.

    Parameters
    ----------
    ctx : ReportContext
        Output folder, quick flag and progress printer (:class:`~foanalysis.report.section.ReportContext`).
    """
    from ..paper import claims as P
    from ..paper.claims import fmt, make_claim
    from ..plotting.simulation import plot_fig3, plot_fig7, plot_fig8, plot_fig9, plot_sweep
    from ..paper.simulation import compare_controllers, fig3_scenario, fig9_scenario, sweep_stability
    from ..paper.simulation.api import run_group
    from ..paper.simulation.controllers import CONTROLLER_NAMES
    from ..paper.simulation.loop import simulate_batch
    from ..paper.simulation.metrics import settle_after, window_stats

    # Quick mode: shorter runs, the steady and tracking windows moved to their ends (not the paper's windows).
    t_end = 4.0 if ctx.quick else P.FIG8_WINDOW_S[1]
    ss_win = (t_end - 2.0, t_end) if ctx.quick else P.FIG8_WINDOW_S
    f3_end = 2.0 if ctx.quick else P.FIG3_TRACKING_S[1]
    track_win = (P.FIG3_TRACKING_S[0], f3_end)
    alpha, beta, sigma, DEFAULT_K_D = PAPER_DEFAULT.alpha, PAPER_DEFAULT.beta, PAPER_SCENARIO.sigma_max, PAPER_DEFAULT.k_d
    factor = beta * (1.0 - beta)
    ctx.progress("  six controllers (Fig. 7/8) under every realisation and both laws, over sigma, and the k_d sweep: one batch")
    # One batch (one loop over time) for every run in the paper environment with the step force:
    # the six controllers (GL), the FO ones under the other realisations, the adaptive ones with the
    # eq. 11 factor, and the adaptive ones over the paper's sigma range.
    blocks = {"gl": [(c, sigma, "gl") for c in CONTROLLER_NAMES]}
    for r in ("oustaloup", "beta_mapped", "eq10"):
        blocks[r] = [(c, sigma, r) for c in FO_NAMES]
    blocks["factor"] = [(c, sigma * factor, "gl") for c in ADAPTIVE]
    blocks["sigma"] = [(c, np.array(SIGMAS), "gl") for c in ADAPTIVE]
    groups = [run_group(c, s_, alpha, DEFAULT_K_D, r) for b in blocks.values() for c, s_, r in b]
    # and the k_d sweep of IO-IC / FO-IC (as foanalysis.paper.simulation.kd_sweep builds it)
    kd_values = np.array(K_D_VALUES)
    groups += [run_group("io-ic", 0.0, 2.0, kd_values, "gl"), run_group("fo-ic", 0.0, alpha, kd_values, "gl")]
    allrun = simulate_batch(groups, t_end=t_end)
    parts, start = {}, 0
    for key, b in blocks.items():
        n = sum(np.size(s_) for _, s_, _ in b)
        parts[key] = _subset(allrun, start, n)
        start += n
    kd = _subset(allrun, start, 2 * kd_values.size)
    cmp = parts["gl"]
    names = list(cmp.controller)
    met = {c: {k: v[i].item() if np.ndim(v[i]) == 0 else v[i] for k, v in cmp.metrics.items()}
           for i, c in enumerate(names)}
    by_real = {"gl": cmp, **{r: parts[r] for r in ("oustaloup", "beta_mapped", "eq10")}}
    with_factor = parts["factor"]
    sig_runs = parts["sigma"]
    ctx.progress("  Fig. 3 (orders, three force profiles)")
    f3 = fig3_scenario(t_end=f3_end)
    ctx.progress("  Fig. 9 (stiffness step at 4 s, rise 6-8 s)")
    f9 = fig9_scenario(t_end=P.FIG9_RAMP_S[1] if ctx.quick else 10.0)
    ctx.progress("  FO controllers at alpha = 2 (the GL scheme of the FO rows, integer order)")
    gl2 = compare_controllers(sigma=sigma, t_end=3.0, alpha=2.0, controllers=FO_NAMES)
    over2 = _per_run(gl2, "overshoot_N")
    ctx.progress("  sigma sweeps of FO-AIC: eq. 10 filter and GL operator (ideal tracking and full plant)")
    sweep_t = 4.0 if ctx.quick else 8.0
    sw = sweep_stability("sigma", np.linspace(0.0, 0.4, 21 if ctx.quick else 81), t_end=sweep_t)
    sw_gl = sweep_stability("sigma", np.linspace(0.0, 2.0, 21 if ctx.quick else 41), realisation="gl", t_end=sweep_t)

    # ------------------------------------------------------------------ measurements

    def steady(res):
        st = window_stats(res.t, res.force, res.f_d, ss_win)
        return {c: {"rms_N": float(st["rms_N"][i]), "peak_abs_N": float(st["peak_abs_N"][i])}
                for i, c in enumerate(res.controller)}

    over = _per_run(cmp, "overshoot_N")
    sse = {c: v["rms_N"] for c, v in steady(cmp).items()}
    steady_gl = steady(cmp)
    real_over = {r: _per_run(res, "overshoot_N") for r, res in by_real.items()}
    real_steady = {r: steady(res) for r, res in by_real.items()}
    fac_over = _per_run(with_factor, "overshoot_N")
    fac_steady = steady(with_factor)

    # sigma sweep: per controller, values along SIGMAS
    sig_over, sig_err = {}, {}
    st_sig = window_stats(sig_runs.t, sig_runs.force, sig_runs.f_d, ss_win)
    for c in ADAPTIVE:
        idx = [i for i, n in enumerate(sig_runs.controller) if n == c]
        sig_over[c] = [float(sig_runs.metrics["overshoot_N"][i]) for i in idx]
        sig_err[c] = [float(st_sig["rms_N"][i]) for i in idx]

    # k_d sweep
    k_ss = float(np.mean(kd.k_e[(kd.t >= ss_win[0]) & (kd.t <= ss_win[1])]))
    kd_st = window_stats(kd.t, kd.force, kd.f_d, ss_win)
    kd_rows_data = {c: {"k_d": [], "overshoot_N": [], "steady_rms_N": []} for c in ("io-ic", "fo-ic")}
    for i, c in enumerate(kd.controller):
        kd_rows_data[c]["k_d"].append(float(kd.k_d[i]))
        kd_rows_data[c]["overshoot_N"].append(float(kd.metrics["overshoot_N"][i]))
        kd_rows_data[c]["steady_rms_N"].append(float(kd_st["rms_N"][i]))

    # Fig. 3
    f3_over = {k: dict(zip([("IO-AIC (ZOH)" if c == "io-aic" else f"a={a:g}") for c, a in zip(r.controller, r.alpha)],
                           r.metrics["overshoot_N"].tolist())) for k, r in f3.items()}
    f3_track = {}
    for k, r in f3.items():
        st = window_stats(r.t, r.force, r.f_d, track_win)
        f3_track[k] = dict(zip([("IO-AIC (ZOH)" if c == "io-aic" else f"a={a:g}") for c, a in zip(r.controller, r.alpha)],
                               st["rms_N"].tolist()))

    # Fig. 9
    step9 = f9["step"]
    settle = dict(zip(step9.controller, settle_after(step9.t, step9.force - step9.f_d[None, :], P.FIG9_STEP_S,
                                                     P.FIG9_SETTLE_UNTIL_S, P.FIG9_SETTLE_BAND_N,
                                                     P.FIG9_DWELL_S).tolist()))
    lost9 = [c for c, lost in zip(step9.controller, step9.metrics["contact_lost"]) if lost]
    ramp9 = f9["ramp"]
    p2p = dict(zip(ramp9.controller, window_stats(ramp9.t, ramp9.force, ramp9.f_d, P.FIG9_RAMP_S)["p2p_detrended_N"].tolist()))
    resid = dict(zip(ramp9.controller, window_stats(ramp9.t, ramp9.force, ramp9.f_d,
                                                    (P.FIG9_RAMP_S[1] - 0.5, P.FIG9_RAMP_S[1]))["p2p_detrended_N"].tolist()))

    # ------------------------------------------------------------------ claims (verdicts from paper.claims)
    claims = []
    # Fig. 7 ranking, per realisation of the FO rows
    rank_out, rank_text = {}, []
    for r in by_real:
        vals = dict(over)
        vals.update(real_over[r])
        v, ok, n = P.verdict_ranking(P.FIG7_RANKING, vals)
        rank_out[REALISATION_LABEL[r]] = v == "holds"
        rank_text.append(f"{REALISATION_LABEL[r]}: {ok}/{n} steps in order")
    v, cond = P.verdict_over_conditions(rank_out, "FO realisation")
    ours_rank = sorted(names, key=lambda c: -over[c])
    claims.append(make_claim(
        "Fig. 7 overshoot ranking IO-AIC > Fuzzy-IO-AIC ~ IO-IC > FO-AIC > Fuzzy-FO-AIC ~ FO-IC",
        "30 > 15 ~ 15 > 10 > 2 ~ 2 N",
        "GL: " + " > ".join(f"{c} {fmt(over[c], 2)}" for c in ours_rank) + "; " + "; ".join(rank_text),
        v, "Groups of the paper's ties in order when the smallest of the higher group exceeds the largest of the "
        "lower one; the FO rows under each realisation the simulator offers (table).", source="Fig. 7",
        tolerance="ordering, no tolerance", condition=cond))
    # Fig. 7 overshoot per controller
    pv = P.FIG7_OVERSHOOT_N["io-ic"]
    vk, condk, _ = P.verdict_param_interval(kd_rows_data["io-ic"]["k_d"], kd_rows_data["io-ic"]["overshoot_N"], pv,
                                            "k_d", "N/m")
    claims.append(make_claim(
        "Fig. 7 overshoot of io-ic", pv.printed, f"{fmt(over['io-ic'])} N at k_d = {DEFAULT_K_D:g} N/m; "
        f"{fmt(min(kd_rows_data['io-ic']['overshoot_N']))}-{fmt(max(kd_rows_data['io-ic']['overshoot_N']))} N over "
        f"k_d = {K_D_VALUES[0]:g}-{K_D_VALUES[-1]:g} N/m", vk,
        "The paper gives no k_d for IO-IC; the k_d sweep (table) shows where the overshoot is inside the tolerance "
        "(range by linear interpolation between the swept k_d).",
        source="Fig. 7", tolerance=pv.tolerance_text, condition=condk))
    for c in ("io-aic", "fuzzy-io-aic"):
        pv = P.FIG7_OVERSHOOT_N[c]
        outcomes = {"the eq. 7 gain (simulated default)": pv.accepts(over[c]),
                    "eq. 11 with beta(1-beta) = 0.21": pv.accepts(fac_over[c])}
        v, cond = P.verdict_over_conditions(outcomes, "the adaptive law")
        claims.append(make_claim(
            f"Fig. 7 overshoot of {c}", pv.printed,
            f"{fmt(over[c])} N (eq. 7 gain), {fmt(fac_over[c])} N (eq. 11 with beta(1-beta))", v,
            "The paper prints two laws (eq. 7 without, eq. 11 with the factor beta(1-beta)) and does not say which its "
            "IO controllers use; exact ZOH integer-order filter; the robot starts at rest on the surface.",
            source="Fig. 7", tolerance=pv.tolerance_text, condition=cond))
    for c in FO_NAMES:
        pv = P.FIG7_OVERSHOOT_N[c]
        outcomes = {REALISATION_LABEL[r]: pv.accepts(real_over[r][c]) for r in by_real}
        v, cond = P.verdict_over_conditions(outcomes, "the FO realisation")
        claims.append(make_claim(
            f"Fig. 7 overshoot of {c}", pv.printed,
            ", ".join(f"{REALISATION_LABEL[r]} {fmt(real_over[r][c])} N" for r in by_real), v,
            "The paper does not say how it realises the FO impedance in its simulation; each realisation with its "
            f"own adaptive law (table); k_d = {DEFAULT_K_D:g} N/m for FO-IC.", source="Fig. 7",
            tolerance=pv.tolerance_text, condition=cond))
    claims.append(make_claim(
        "FO lowers the overshoot because of its order, not its discretisation", "attributed to FO's 'inherent damping'",
        f"GL scheme at alpha = 2: FO-AIC {fmt(over2['fo-aic'], 3)} N, FO-IC {fmt(over2['fo-ic'], 3)} N, Fuzzy-FO-AIC "
        f"{fmt(over2['fuzzy-fo-aic'], 3)} N; at alpha = 1.3: {fmt(over['fo-aic'], 2)}, {fmt(over['fo-ic'], 2)}, "
        f"{fmt(over['fuzzy-fo-aic'], 2)} N; ZOH IO rows: {fmt(over['io-aic'], 3)}, {fmt(over['io-ic'], 3)}, "
        f"{fmt(over['fuzzy-io-aic'], 3)} N",
        P.verdict_all([over[c] < over2[c] - P.FIG7_OVERSHOOT_N[c].tol for c in ("fo-aic", "fuzzy-fo-aic")]),
        "Same GL discretisation at alpha = 2 against alpha = 1.3 isolates the order (lower by more than the reading "
        "tolerance for FO-AIC and Fuzzy-FO-AIC); the rest of the gap to the IO rows comes from the discretisation "
        "(backward-difference GL against exact ZOH).", source="Fig. 7 text"))
    # lower sigma, lower overshoot (Fig. 7, longitudinal comparison)
    mono, bad = P.verdict_monotonic({c: sig_over[c] for c in ADAPTIVE}, increasing=True, tol=P.OVERSHOOT_NOISE_N)
    drop_ok = {c: sig_over[c][-1] - sig_over[c][0] > P.OVERSHOOT_RISE_N for c in ADAPTIVE}
    v = P.verdict_all([c not in bad and drop_ok[c] for c in ADAPTIVE])
    claims.append(make_claim(
        "Lower update rates give lower overshoot (Fig. 7, longitudinal comparison)", "qualitative",
        "; ".join(f"{c}: " + ", ".join(f"{fmt(x, 3)}" for x in sig_over[c]) + " N" for c in ADAPTIVE)
        + f" at sigma = {', '.join(f'{s:g}' for s in SIGMAS)}", v,
        f"Holds for a controller when its overshoot does not fall as sigma grows (within {P.OVERSHOOT_NOISE_N:g} N of "
        f"noise) and rises by more than the {P.OVERSHOOT_RISE_N:g} N reading precision between sigma = {SIGMAS[0]:g} "
        f"and {SIGMAS[-1]:g} (GL operator, the simulated default laws).", source="Fig. 7 text",
        tolerance=f"monotone within {P.OVERSHOOT_NOISE_N:g} N, total rise > {P.OVERSHOOT_RISE_N:g} N"))
    # Fig. 8 -IC errors: eq. 4 and the k_d interval
    for c in ("io-ic", "fo-ic"):
        pv = P.FIG8_IC
        vk, condk, _ = P.verdict_param_interval(kd_rows_data[c]["k_d"], kd_rows_data[c]["steady_rms_N"], pv, "k_d", "N/m")
        lo, hi = (P.eq4_k_d_for_error(e, k_ss) for e in pv.interval)
        claims.append(make_claim(
            f"Fig. 8 steady-state error of {c}", pv.printed, f"{fmt(sse[c])} N at k_d = {DEFAULT_K_D:g} N/m", vk,
            f"Set by eq. 4, k_d F_d/(k_d + k_e): with the mean k_e = {k_ss:.0f} N/m of the steady window, the accepted "
            f"errors need k_d of {lo:.0f}-{hi:.0f} N/m, which the paper does not state; the simulated k_d sweep (table) "
            "gives the interval of the condition (linear interpolation between the swept k_d).", source="Fig. 8",
            tolerance=pv.tolerance_text, condition=condk))
    # one k_d for both figures? IO-IC's Fig. 7 overshoot and Fig. 8 error each need their own k_d range
    _, _, rng7 = P.verdict_param_interval(kd_rows_data["io-ic"]["k_d"], kd_rows_data["io-ic"]["overshoot_N"],
                                          P.FIG7_OVERSHOOT_N["io-ic"], "k_d", "N/m")
    _, _, rng8 = P.verdict_param_interval(kd_rows_data["io-ic"]["k_d"], kd_rows_data["io-ic"]["steady_rms_N"],
                                          P.FIG8_IC, "k_d", "N/m")
    overlap = rng7 is not None and rng8 is not None and max(rng7[0], rng8[0]) <= min(rng7[1], rng8[1])

    def _rng(r):
        return "none" if r is None else f"{fmt(r[0])}-{fmt(r[1])} N/m"
    claims.append(make_claim(
        "One k_d gives both the Fig. 7 overshoot and the Fig. 8 error of IO-IC", "~15 N and 0.2-0.3 N",
        f"Fig. 7 needs k_d {_rng(rng7)}, Fig. 8 needs k_d {_rng(rng8)}", "holds" if overlap else "does not hold",
        "The k_d ranges of the two inconclusive IO-IC verdicts above (same sweep, same tolerances): a k_d in both would "
        "reproduce both printed numbers.", source="Fig. 7, Fig. 8"))
    pv = P.FIG8_AIC
    for c in ADAPTIVE:
        if c.startswith(("fo", "fuzzy-fo")):
            outcomes = {REALISATION_LABEL[r]: (pv.accepts(real_steady[r][c]["rms_N"])
                                               or pv.accepts(real_steady[r][c]["peak_abs_N"])) for r in by_real}
            ours = ", ".join(f"{REALISATION_LABEL[r]} {fmt(real_steady[r][c]['rms_N'])} / "
                             f"{fmt(real_steady[r][c]['peak_abs_N'])} N" for r in by_real)
            what = "the FO realisation"
        else:
            outcomes = {"the eq. 7 gain": pv.accepts(steady_gl[c]["rms_N"]) or pv.accepts(steady_gl[c]["peak_abs_N"]),
                        "eq. 11 with beta(1-beta)": (pv.accepts(fac_steady[c]["rms_N"])
                                                     or pv.accepts(fac_steady[c]["peak_abs_N"]))}
            ours = (f"eq. 7 gain {fmt(steady_gl[c]['rms_N'])} / {fmt(steady_gl[c]['peak_abs_N'])} N, eq. 11 "
                    f"{fmt(fac_steady[c]['rms_N'])} / {fmt(fac_steady[c]['peak_abs_N'])} N")
            what = "the adaptive law"
        v, cond = P.verdict_over_conditions(outcomes, what)
        osc = bool(met[c]["oscillating"])
        claims.append(make_claim(
            f"Fig. 8 steady-state error of {c}", pv.printed, ours + " (RMS / peak)", v,
            f"Over {ss_win[0]:g}-{ss_win[1]:g} s of a {t_end:g} s run with k_e = 8000 + 800 sin(pi t/2)"
            + ("; the IO rows carry a sustained friction limit cycle (oscillating flag; it vanishes without friction)"
               if osc else "") + ".", source="Fig. 8", tolerance=pv.tolerance_text, condition=cond))
    # sigma_max sets the steady accuracy; higher rate, better accuracy; irrespective of FO/IO
    mono, bad = P.verdict_monotonic({c: sig_err[c] for c in ADAPTIVE}, increasing=False, tol=P.STEADY_NOISE_N)
    claims.append(make_claim(
        "A higher update rate gives a smaller steady-state error (Fig. 8)", "qualitative",
        "; ".join(f"{c}: " + ", ".join(fmt(x, 2) for x in sig_err[c]) + " N" for c in ADAPTIVE)
        + f" (RMS) at sigma = {', '.join(f'{s:g}' for s in SIGMAS)}", mono,
        f"Holds for a controller when its steady RMS error does not grow with sigma (within {P.STEADY_NOISE_N:g} N)"
        + (f"; fails for {', '.join(bad)}" if bad else "") + ".", source="Fig. 8 text",
        tolerance=f"monotone within {P.STEADY_NOISE_N:g} N"))
    err05 = {c: sse[c] for c in ADAPTIVE}
    ratio = max(err05.values()) / min(err05.values())
    lim = P.FIG8_AIC.interval[1] / P.FIG8_AIC.interval[0]
    claims.append(make_claim(
        "The steady accuracy is set by sigma_max, whatever the impedance type (Fig. 8)",
        "~0.04 N for all four adaptive controllers",
        ", ".join(f"{c} {fmt(v, 2)} N" for c, v in err05.items()) + f" at sigma_max = 0.05 (max/min {fmt(ratio, 3)})",
        "holds" if ratio <= lim else "does not hold",
        "The four errors would all print as ~0.04 N only if they lie within a factor "
        f"{fmt(lim, 3)} of each other (the rounding interval of FIG8_AIC).", source="Fig. 8 text",
        tolerance=f"max/min <= {fmt(lim, 3)}"))
    # Fig. 3
    fo_rows = {k: r.metrics["overshoot_N"][:-1].tolist() for k, r in f3.items()}
    v3, _ = P.verdict_monotonic(fo_rows, increasing=True)
    claims.append(make_claim(
        "Fig. 3: lowering the order lowers the contact overshoot (FO-AIC, all three force profiles)", "qualitative",
        "; ".join(f"{k}: " + ", ".join(f"{a} {fmt(v, 2)} N" for a, v in d.items()) for k, d in f3_over.items()),
        v3, "Overshoot rises monotonically with alpha in every profile.", source="Fig. 3"))
    # "a slight enhancement in force tracking ... not substantial": read against the orders (a = 1.1 vs 1.9)
    # and against IO-AIC; "slight" = a relative gain in P.SLIGHT_GAIN (our reading)
    gain_orders = {k: 1.0 - d["a=1.1"] / d["a=1.9"] for k, d in f3_track.items()}
    gain_io = {k: 1.0 - d["a=1.1"] / d["IO-AIC (ZOH)"] for k, d in f3_track.items()}
    slight = {"lower against higher order (a = 1.1 vs 1.9)": P.verdict_slight_gain(gain_orders.values()) == "holds",
              "FO-AIC (a = 1.1) against IO-AIC": P.verdict_slight_gain(gain_io.values()) == "holds"}
    v, cond = P.verdict_over_conditions(slight, "the reading")
    claims.append(make_claim(
        f"Fig. 3: a lower order tracks slightly better in the tracking phase ({track_win[0]:g}-{track_win[1]:g} s)", "slight, not substantial",
        "RMS error gain of a = 1.1 over a = 1.9: " + ", ".join(f"{k} {100 * g:+.1f} %" for k, g in gain_orders.items())
        + "; over IO-AIC: " + ", ".join(f"{k} {100 * g:+.0f} %" for k, g in gain_io.items()), v,
        f"RMS force error over {track_win[0]:g}-{track_win[1]:g} s (numbers.json: fig3_tracking_rms_N): across the FO orders it changes by at most "
        f"{100 * max(abs(g) for g in gain_orders.values()):.1f} %, against IO-AIC the FO error is smaller by "
        f"{100 * min(gain_io.values()):.0f}-{100 * max(gain_io.values()):.0f} %.",
        source="Fig. 3 text", tolerance=f"slight: a gain of {100 * P.SLIGHT_GAIN[0]:g}-{100 * P.SLIGHT_GAIN[1]:g} % "
                                        "(our reading, the paper gives no number)",
        condition=cond))
    # Fig. 9
    def _nan9(x):
        return 9.0 if not np.isfinite(x) else x
    claims.append(make_claim(
        "Fig. 9: after the stiffness step at 4 s FO converges faster than IO", "qualitative",
        ", ".join(f"{c} {fmt(v, 2)} s" if np.isfinite(v) else f"{c} never" for c, v in settle.items()),
        P.verdict_all([_nan9(settle["fo-ic"]) < _nan9(settle["io-ic"]),
                       _nan9(settle["fuzzy-fo-aic"]) < _nan9(settle["fuzzy-io-aic"])]),
        f"Time after 4 s until |f - f_d| stays within {P.FIG9_SETTLE_BAND_N:g} N (5 % of F_d) up to 6 s (at least "
        f"{P.FIG9_DWELL_S:g} s in band), FO-IC against IO-IC and Fuzzy-FO-AIC against Fuzzy-IO-AIC. Contact lost after "
        f"the step: {', '.join(lost9) if lost9 else 'none'}.", source="Fig. 9"))
    claims.append(make_claim(
        "Fig. 9: under rising stiffness (6-8 s) Fuzzy-IO-AIC oscillates most and FO suppresses it", "qualitative",
        "peak-to-peak force about its trend over 6-8 s: " + ", ".join(f"{c} {fmt(v, 3)} N" for c, v in p2p.items()),
        P.verdict_all([p2p["fuzzy-io-aic"] == max(p2p.values()),
                       max(p2p["fo-ic"], p2p["fuzzy-fo-aic"]) < min(p2p["io-ic"], p2p["fuzzy-io-aic"])]),
        "From the 'ramp' stiffness profile.", source="Fig. 9"))
    minor = p2p["io-ic"] <= P.FIG9_MINOR_P2P_N
    lingering = resid["io-ic"] > P.FIG9_RESIDUAL_P2P_N
    claims.append(make_claim(
        "Fig. 9: IO-IC shows only minor fluctuations (6-8 s) that do not entirely dissipate", "qualitative",
        f"IO-IC peak-to-peak about the trend {fmt(p2p['io-ic'], 3)} N over 6-8 s, {fmt(resid['io-ic'], 3)} N over "
        "7.5-8 s",
        P.verdict_all([minor, lingering]),
        f"'Minor' read as a peak-to-peak below {P.FIG9_MINOR_P2P_N:g} N (10 % of F_d), 'not dissipated' as above "
        f"{P.FIG9_RESIDUAL_P2P_N:g} N in the last 0.5 s; k_d = {DEFAULT_K_D:g} N/m.", source="Fig. 9 text",
        tolerance=f"minor: p2p <= {P.FIG9_MINOR_P2P_N:g} N (our reading, the paper gives no number)"))
    # the bounds and the simulated controller
    gl_on = {m: (d["last_stable"], d["first_unstable"]) for m, d in sw_gl.modes.items()}
    exact_eq10 = float(np.asarray(sw.predicted["exact"]))
    claims.append(make_claim(
        "The sigma bounds (eq. 17-20) describe the FO-AIC controller as simulated with the exact FO operator",
        "(the bounds are derived for the eq. 10 filter)",
        "GL operator loses stability at sigma " + ", ".join(f"{fmt(lo)}..{fmt(hi)} ({m})" for m, (lo, hi) in gl_on.items())
        + "; force at zero (contact lost) from sigma " + ", ".join(
            f"{fmt(d['first_lost'])} ({m})" for m, d in sweep_facts(sw_gl)["modes"].items())
        + f"; exact bound of the eq. 10 filter {fmt(exact_eq10)}", "does not hold",
        "The bounds hold for the eq. 10 filter (sweep above); the GL realisation of the FO impedance tolerates several "
        "times larger update rates, so eq. 20 says nothing about the controller the paper simulates.",
        source="eq. 20, Sec. 4.1"))

    # ------------------------------------------------------------------ figures
    fig7 = ctx.figure(plot_fig7(cmp, window=P.FIG7_WINDOW_S), "fig7_transient")
    fig8 = ctx.figure(plot_fig8(cmp, window=ss_win), "fig8_steady")
    fig3 = ctx.figure(plot_fig3(f3, inset=(0.0, 0.1)), "fig3_orders")
    fig9 = ctx.figure(plot_fig9(f9), "fig9_stiffness")
    fig_sw = ctx.figure(plot_sweep(sw, title="FO-AIC, eq. 10 filter: growth rate of the force deviation against sigma"),
                        "sigma_sweep")
    fig_sw_gl = ctx.figure(plot_sweep(sw_gl, title="FO-AIC, GL operator: growth rate of the force deviation against "
                                                   "sigma"), "sigma_sweep_gl")

    # ------------------------------------------------------------------ tables
    rows = ["| controller | adaptive law | peak (N) | overshoot (N) | paper Fig. 7 (N) | settling (s) | steady RMS / peak "
            "error (N) | paper Fig. 8 (N) | stable |", "|---|---|---|---|---|---|---|---|---|"]
    for c in names:
        p8 = P.FIG8_IC if c.endswith("-ic") else P.FIG8_AIC
        rows.append(f"| {c} | {law_of(c, 'gl')} | {fmt(met[c]['peak_N'])} | {fmt(over[c])} | "
                    f"{P.FIG7_OVERSHOOT_N[c].printed} | {fmt(met[c]['settling_time_s'])} | "
                    f"{fmt(steady_gl[c]['rms_N'])} / {fmt(steady_gl[c]['peak_abs_N'])} | {p8.printed} | "
                    f"{bool(met[c]['stable'])} |")
    real_rows = ["| controller | " + " | ".join(REALISATION_LABEL[r] for r in by_real) + " |",
                 "|---|" + "---|" * len(by_real)]
    for c in FO_NAMES:
        real_rows.append(f"| {c}: overshoot (N) | " + " | ".join(fmt(real_over[r][c]) for r in by_real) + " |")
        real_rows.append(f"| {c}: steady RMS error (N) | " + " | ".join(fmt(real_steady[r][c]["rms_N"]) for r in by_real)
                         + " |")
    real_rows.append("| adaptive law of the -AIC rows | " + " | ".join(law_of("fo-aic", r) for r in by_real) + " |")
    law_rows = ["| controller | eq. 7 gain: overshoot / steady RMS (N) | eq. 11 with beta(1-beta): overshoot / steady RMS (N) |",
                "|---|---|---|"]
    for c in ADAPTIVE:
        law_rows.append(f"| {c} | {fmt(over[c])} / {fmt(sse[c])} | {fmt(fac_over[c])} / {fmt(fac_steady[c]['rms_N'])} |")
    sig_rows = ["| controller | " + " | ".join(f"sigma = {s:g}" for s in SIGMAS) + " |", "|---|" + "---|" * len(SIGMAS)]
    for c in ADAPTIVE:
        sig_rows.append(f"| {c}: overshoot (N) | " + " | ".join(fmt(x) for x in sig_over[c]) + " |")
        sig_rows.append(f"| {c}: steady RMS error (N) | " + " | ".join(fmt(x) for x in sig_err[c]) + " |")
    kd_rows = ["| controller | k_d (N/m) | overshoot (N) | steady-state RMS error (N) | "
               f"eq. 4: k_d F_d/(k_d + k_e), k_e = {k_ss:.0f} N/m |", "|---|---|---|---|---|"]
    for c, d in kd_rows_data.items():
        for k_d, o, e in zip(d["k_d"], d["overshoot_N"], d["steady_rms_N"]):
            kd_rows.append(f"| {c} | {k_d:g} | {fmt(o)} | {fmt(e)} | {fmt(P.eq4_steady_error(k_d, k_ss))} |")

    # Fig. 8: the rows that never settle (a sustained friction limit cycle), said in the caption with its size
    p2p8 = dict(zip(cmp.controller, window_stats(cmp.t, cmp.force, cmp.f_d, ss_win)["p2p_N"].tolist()))
    cyc = [c for c in names if met[c]["oscillating"]]
    limit_cycle_text = ("; " + ", ".join(f"{get_controller(c).label} ({fmt(p2p8[c], 2)} N peak-to-peak)" for c in cyc)
                        + (" holds" if len(cyc) == 1 else " hold") + " a sustained friction limit cycle that does not "
                        "decay") if cyc else ""
    # the sweep captions say what the drawn runs show (stable, grown, force at zero, contact lost, fit error)
    sweep_cap = sweep_caption(sw, "Sigma sweep of FO-AIC (eq. 10 realisation, constant k_e = 8000): growth rate of the "
                              "force deviation fitted on its envelope against sigma, with the exact ZOH rate "
                              "log(rho)/T and the printed, derived and exact bounds", fmt)
    sweep_cap_gl = sweep_caption(sw_gl, "The same sweep with the FO impedance realised by the Grunwald-Letnikov "
                                 "operator (the realisation of Fig. 7/8); the dashed curve is the eq. 10 filter's "
                                 "exact rate, drawn for comparison, not a model of this loop", fmt, bound_text=False,
                                 fit=False)
    fit = sweep_facts(sw)["fit"]
    fit_text = (f"it follows log(rho)/T within {fmt(fit['median_pct'], 2)} % at the median and "
                f"{fmt(fit['max_pct'], 2)} % at worst where |log(rho)/T| > {FIT_MIN_RATE:g} /s" if fit["n"] else
                "no run is measurable against it")
    md = f"""
The 1-DOF robot of Sec. 4.1 (true mass 0.8 kg, model 1 kg, viscous 1 N s/m and Coulomb 3 N friction), a
position-based impedance scheme with an inner position controller, a unilateral spring environment
k_e = 8000 + 800 sin(pi t/2) N/m, the controller at T = 4 ms, F_d = 30 N step, sigma = 0.05 (sigma_max for the
fuzzy ones), FO impedance by the Grunwald-Letnikov operator (alpha = 1.3), k_d = {DEFAULT_K_D:g} N/m for IO-IC and
FO-IC (the paper gives none: b_d^2/(4 m_d), the critically damped IO impedance). Modelling choices are in
`foanalysis simulate --help` and the `foanalysis.simulation` docstrings.

**Which adaptive law.** The simulator writes the law in force units, `w_k = w_(k-1) + sigma c_(k-1)` with the
compensation force `w` = (damping of the filter) x rho. For the eq. 10 filter (damping b_d/(beta(1-beta))) that is eq. 11
exactly, with the factor beta(1-beta); for the IO filter and the GL, Oustaloup and beta-mapped FO filters (damping
b_d) it is `rho += sigma c / b_d`, the gain of eq. 7 sampled, without the factor. The paper prints both laws and does
not say which its simulations use, so the verdicts below try both (the eq. 11 runs use sigma beta(1-beta) =
{sigma * factor:g} in the force-unit law, which is exactly eq. 11 with sigma = 0.05).

{chr(10).join(rows)}

![Fig. 7 analogue: contact force of the six controllers over {P.FIG7_WINDOW_S[0]:g}-{P.FIG7_WINDOW_S[1]:g} s (IO solid, FO dashed with markers); the overshoot above the dashed 30 N line is largest for IO-AIC ({fmt(over['io-aic'], 3)} N) and smallest for FO-IC ({fmt(over['fo-ic'], 2)} N)]({fig7})

![Fig. 8 analogue: force error f_e - f_d over {ss_win[0]:g}-{ss_win[1]:g} s, one panel per controller on its own scale: IO-IC and FO-IC keep the offset eq. 4 predicts for k_d = {DEFAULT_K_D:g} N/m ({fmt(sse['io-ic'], 3)} N), the adaptive ones stay within {fmt(max(steady_gl[c]['peak_abs_N'] for c in ADAPTIVE), 2)} N of zero{limit_cycle_text}]({fig8})

The FO rows under each realisation the simulator offers (the IO rows do not depend on it), sigma = 0.05:

{chr(10).join(real_rows)}

The adaptive rows under both laws (GL operator for the FO ones):

{chr(10).join(law_rows)}

The adaptive controllers over the paper's range of update rates (GL operator, the simulated default laws):

{chr(10).join(sig_rows)}

How the -IC results move with k_d (the steady error follows eq. 4 with the mean stiffness of the steady window):

{chr(10).join(kd_rows)}

![Fig. 3 analogue: FO-AIC for alpha = 1.1 to 1.9 and IO-AIC under a constant, a slope and a sine desired force (left), and the first 0.1 s where the contact overshoot forms (right); the overshoot grows with the order (step: {fmt(f3_over['step']['a=1.1'], 2)} N at alpha = 1.1, {fmt(f3_over['step']['a=1.9'], 3)} N at alpha = 1.9, {fmt(f3_over['step']['IO-AIC (ZOH)'], 3)} N for IO-AIC)]({fig3})

![Fig. 9 analogue: IO-IC, Fuzzy-IO-AIC, FO-IC and Fuzzy-FO-AIC, one panel each, with a stiffness step at 4 s (left) and rising stiffness over 6-8 s (right); grey dotted: k_e (right axis); peak-to-peak force about its trend over 6-8 s: {', '.join(f'{c} {fmt(v, 2)} N' for c, v in p2p.items())}]({fig9})

![{sweep_cap}]({fig_sw})

![{sweep_cap_gl}]({fig_sw_gl})

The growth rate is the least-squares slope of the log of the envelope (maxima over 0.1 s blocks) of the
sample-to-sample change of the force deviation, over the later half of the blocks where it is above round-off and
below saturation (no contact loss, no stop): for the linear ideal-tracking loop {fit_text}. At
sigma = 0 the exact model keeps the (unexcited) integrator eigenvalue at z = 1, so its rate is 0 while the
simulated deviation decays. A run that lost contact at once has no measurable envelope and is drawn on the upper edge.

The IO rows use the exact zero-order-hold integer-order filter; the FO rows the Grunwald-Letnikov operator
(backward-difference based). The same GL scheme at alpha = 2 gives overshoots of
{fmt(over2['fo-aic'], 3)} N (FO-AIC), {fmt(over2['fo-ic'], 3)} N (FO-IC) and {fmt(over2['fuzzy-fo-aic'], 3)} N (Fuzzy-FO-AIC):
the gap between these and the alpha = 1.3 rows is the effect of the order, the rest of the gap to the IO rows that of
the discretisation. The slope profile of Fig. 3 adds 4 N/s to the 30 N step; its contact overshoots differ from the step's by at most
{fmt(max(abs(f3_over['slope'][k] - f3_over['step'][k]) for k in f3_over['step']), 2)} N.
"""
    numbers = {
        "controllers": met, "k_d": DEFAULT_K_D, "ranking": ours_rank, "fig3_overshoot_N": f3_over,
        "fig3_tracking_rms_N": f3_track,
        "fig9_settling_after_step_s": settle,
        "fig9_peak_to_peak_after_6s_N": p2p, "fig9_peak_to_peak_last_0.5s_N": resid,
        "k_d_sweep": [{"controller": c, "k_d": k, "overshoot_N": o, "steady_state_error_N": e}
                      for c, d in kd_rows_data.items() for k, o, e in zip(d["k_d"], d["overshoot_N"], d["steady_rms_N"])],
        # "beta": the deprecated key of "beta_mapped", kept beside it for readers of numbers.json
        "by_realisation": with_old_keys(
            {r: {"overshoot_N": real_over[r], "steady": real_steady[r], "adaptive_law": law_of("fo-aic", r)}
             for r in by_real}, REALISATION_ALIASES),
        "adaptive_law": {c: law_of(c, "gl") for c in names},
        "with_eq11_factor": {"sigma_force_units": sigma * factor, "overshoot_N": fac_over, "steady": fac_steady},
        "sigma_sweep_paper_range": {"sigma": list(SIGMAS), "overshoot_N": sig_over, "steady_rms_N": sig_err},
        "sigma_sweep": {m: {"first_unstable": d["first_unstable"], "last_stable": d["last_stable"]}
                        for m, d in sw.modes.items()},
        "sigma_sweep_growth_rate": {m: d["growth_rate"] for m, d in sw.modes.items()},
        "sigma_sweep_bounds": {k: float(np.asarray(sw.predicted[k])) for k in ("printed", "derived", "exact")},
        "sigma_sweep_gl": {m: {"last_stable": lo, "first_unstable": hi} for m, (lo, hi) in gl_on.items()},
        "sigma_sweep_facts": {"eq10": sweep_facts(sw), "gl": sweep_facts(sw_gl)},
        "overshoot_gl_alpha_2_N": over2,
        "k_e_mean_steady_window": k_ss,
        "windows_s": {"fig7": list(P.FIG7_WINDOW_S), "fig8": list(ss_win), "fig3_tracking": list(track_win),
                      "fig9_ramp": list(P.FIG9_RAMP_S)},
    }
    n_sw, n_gl = sw.values.size, sw_gl.values.size
    regenerate = [(f"foanalysis simulate --controller all --t-end {t_end:g} --out fig7.png --json",
                   "Fig. 7/8 analogues and the first table (six controllers, GL operator)"),
                  (f"foanalysis simulate --controller all --t-end {t_end:g} --realisation eq10 --out fig7_eq10.png --json",
                   "the FO rows under another realisation (gl, oustaloup, beta_mapped, eq10)"),
                  (f"foanalysis simulate --controller io-aic --t-end {t_end:g} --sigma {sigma * factor:g} --json",
                   "an adaptive row with the eq. 11 factor (sigma beta(1-beta) in the force-unit law)"),
                  (f"foanalysis simulate --controller io-ic --t-end {t_end:g} --k-d 100 --json", "one row of the k_d table"),
                  (f"foanalysis simulate --controller fo-aic --force sine --t-end {f3_end:g} --out fo_aic_sine.png",
                   "one Fig. 3 panel"),
                  ("foanalysis simulate --controller all --environment step --out fig9_step.png", "Fig. 9 (stiffness step)"),
                  (f"foanalysis simulate sweep --param sigma --range 0 0.4 --points {n_sw} --t-end {sweep_t:g}",
                   "the sigma sweep (eq. 10)"),
                  (f"foanalysis simulate sweep --param sigma --range 0 2 --points {n_gl} --t-end {sweep_t:g} "
                   "--realisation gl", "the sigma sweep (GL operator)")]
    return Section("simulation", TITLE, md, numbers, claims, regenerate)

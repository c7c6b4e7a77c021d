"""Report section: exact sampled-data stability, the region over (sigma, beta), simulated onsets on it."""
import numpy as np

from ..paper.params import PAPER_DEFAULT, PAPER_SCENARIO
from .section import Section

TITLE = "Exact stability: sampled-data loop, regions, simulated onsets"


def _fmt(v):
    return "none" if v is None else f"{v:.4g}"


def simulated_onsets(betas, sigma_values, t_end, mode="ideal"):
    """Simulated instability onset sigma for each beta: midpoint of the last stable / first unstable sweep value.

    Returns a list of ``(sigma_onset, beta)`` for the betas whose sweep found an onset, and the raw brackets.

    Parameters
    ----------
    betas : sequence of float
        The betas, one sweep each.
    sigma_values : sequence of float
        The sigma grid of each sweep.
    t_end : float
        Duration of each run, s.
    mode : {"ideal", "full"}
        Ideal tracking or the full plant.
    """
    from ..paper.simulation import sweep_stability

    onsets, brackets = [], []
    for beta in betas:
        res = sweep_stability("sigma", sigma_values, beta=float(beta), t_end=t_end, modes=(mode,))
        first, last = res.modes[mode]["first_unstable"], res.modes[mode]["last_stable"]
        brackets.append({"beta": float(beta), "first_unstable": first, "last_stable": last,
                         "exact": float(res.predicted["exact"]), "derived": float(res.predicted["derived"]),
                         "printed": float(res.predicted["printed"])})
        if first is not None and last is not None:
            onsets.append((0.5 * (first + last), float(beta)))
    return onsets, brackets


def build(ctx):
    """Build the stability section of the report.

    Parameters
    ----------
    ctx : ReportContext
        Output folder, quick flag and progress printer (:class:`~foanalysis.report.section.ReportContext`).
    """
    from ..paper.claims import (
        BOUND_REL_TOL,
        SIGMA_RANGE,
        fmt,
        make_claim,
        verdict_bound_accuracy,
        verdict_over_conditions,
    )
    from ..paper.measures import exact_bound_by_law, laurent_S, w_plane_explanation
    from ..plotting.stability import plot_region
    from ..paper.regions import s_domain_bounds, sigma_bounds, stability_region

    bounds = sigma_bounds()
    bd = bounds.as_dict()
    ctx.progress("  stability region grid")
    region = stability_region("sigma", "beta", x_range=(0.0, 1.0), y_range=(0.05, 0.95),
                              points=80 if ctx.quick else 200)
    ctx.progress("  simulated onsets (batched sigma sweeps, eq. 10 realisation, ideal tracking)")
    betas = [0.2, 0.5, 0.8] if ctx.quick else [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
    sig = np.linspace(0.0, 1.0, 51 if ctx.quick else 201)
    onsets, brackets = simulated_onsets(betas, sig, t_end=4.0 if ctx.quick else 8.0)
    sigma_op, beta_op = SIGMA_RANGE[1], PAPER_DEFAULT.beta  # the operating point of Sec. 4.1
    op_label = (f"operating point of Sec. 4.1 (sigma = {sigma_op:g}, beta = {beta_op:g}, "
                f"T = {PAPER_SCENARIO.dt * 1e3:g} ms)")
    fig = plot_region(region, onsets=onsets, operating_point=(sigma_op, beta_op), operating_label=op_label)
    fig_rel = ctx.figure(fig, "stability_region_sigma_beta", svg=True)
    ctx.progress("  region over (T, sigma)")
    region_T = stability_region("dt", "sigma", x_range=(0.0005, 0.02), y_range=(0.0, 1.0),
                                points=60 if ctx.quick else 150)
    fig_T = ctx.figure(plot_region(region_T, operating_point=(PAPER_SCENARIO.dt, sigma_op), operating_label=op_label),
                       "stability_region_T_sigma")

    exact = bd["sampled_exact"]
    # caption of the (T, sigma) figure, from its bounds (functions of T only: row 0)
    T_ex, T_pr, T_de = (np.asarray(region_T.bounds[k], dtype=float)[0] for k in ("sampled_exact", "printed_eq20",
                                                                              "derived"))
    ratio_T = T_ex / T_pr
    dev_T = np.abs(T_de / T_ex - 1.0)
    by_law = exact_bound_by_law()
    s_dom = s_domain_bounds(PAPER_DEFAULT.beta, PAPER_SCENARIO.dt, PAPER_DEFAULT.m_d, PAPER_DEFAULT.b_d)
    disc = bd["by_discretisation"]
    # Why the bound of the backward-Euler loop exceeds the Routh bound of the same substitution: a sigma between them
    mid = 0.5 * (bd["derived"] + disc["backward_euler"])
    wpl = w_plane_explanation(mid)
    ser = laurent_S()
    tustin_rel = "equals" if abs(disc["tustin"] - s_dom.tustin) <= 1e-6 * s_dom.tustin else "differs from"
    fe_rel = "is below" if disc["forward_euler"] < s_dom.forward_euler_continuous else "is not below"
    rows = [f"| model | sigma bound | contains {sigma_op:g} |", "|---|---|---|"]
    rows += [f"| {k} | {v:.4g} | {'yes' if v > sigma_op else 'no'} |" for k, v in
             [("printed eq. 20", bd["printed_eq20"]), ("derived (corrected eq. 17-20)", bd["derived"]),
              ("exact sampled-data (zoh, previous-sample update), law eq. 11", exact),
              ("exact sampled-data, law of eq. 7's gain (no beta(1-beta))", by_law["eq7_gain"])]
             + [(f"discretisation: {k}", v) for k, v in disc.items()]]
    brk = ["| beta | simulated: last stable .. first unstable sigma | exact | derived | printed |", "|---|---|---|---|---|"]
    for b in brackets:
        brk.append(f"| {b['beta']:g} | {_fmt(b['last_stable'])} .. {_fmt(b['first_unstable'])} | {b['exact']:.4g} | "
                   f"{b['derived']:.4g} | {b['printed']:.4g} |")
    step = float(sig[1] - sig[0])
    # Near the bound the growth per sample is ~0 and undetectable in a finite run: allow one sweep step.
    agree = [b for b in brackets if b["first_unstable"] is not None and b["last_stable"] is not None
             and b["last_stable"] - step - 1e-12 <= b["exact"] <= b["first_unstable"] + step + 1e-12]
    md = f"""
The eq. 10 filter with the law of eq. 11 runs at T = 4 ms: the reference model (`zoh`) discretises the filter exactly
with the force error and rho held over each period, ideal position tracking, a spring environment, and rho updated
from the previous sample (as eq. 11 prints it). Its spectral radius decides stability exactly. Other discretisations
show how the bound moves; the paper's S ~ (1 - Ts)/(Ts) is the backward-Euler map z^-1 = 1 - Ts.

{chr(10).join(rows)}

**Which law the bounds are for.** Eq. 11 carries the factor beta(1-beta) on sigma, eq. 7 (and the printed eq. 17)
does not. With eq. 7's gain, rho moves 1/(beta(1-beta)) = {1 / 0.21:.3g} times faster for the same sigma, so the exact
bound in sigma is the eq. 11 bound times beta(1-beta): {fmt(exact, 4)} x 0.21 = {fmt(by_law['eq7_gain'], 4)}. The
printed eq. 20 ({fmt(bd['printed_eq20'], 4)}) is therefore conservative for the law of eq. 11 and slightly optimistic
(+{100 * (bd['printed_eq20'] / by_law['eq7_gain'] - 1):.1f} %) for the law its own eq. 17 is built on, the way the
derived bound is for eq. 11 (+{100 * (bd['derived'] / exact - 1):.1f} %).

**Why other discretisations give other bounds.** A reader who computes the bound another way gets another number,
because two different things are called "discretising the loop":

- *Substituting an approximation of S = 1/(e^(Ts) - 1) into the transfer function and applying Routh* (the paper's
  route) keeps the filter continuous and asks for roots in the left half s-plane. With S ~ 1/(Ts) + kappa the bound is
  b_d T/((1-beta) m_d - kappa b_d T) (`foanalysis.regions.s_domain_bounds`): kappa = -1, the paper's
  (1 - Ts)/(Ts), gives {fmt(s_dom.backward_euler_paper, 4)}; kappa = -1/2, the true constant term of the Laurent
  series {' + '.join(f'({c}) x^{k}' for c, k in zip(ser['exact'], (-1, 0, 1)))} (x = Ts), gives
  {fmt(s_dom.tustin, 4)}; kappa = 0 (a continuous integral law) gives {fmt(s_dom.forward_euler_continuous, 4)}.
- *Discretising the filter as a sampled state-space system with the input held* (the `discretisation:` rows) asks for
  eigenvalues inside the unit circle. For the bilinear (Tustin) map the two questions coincide, because it maps the left
  half-plane onto the unit disc: tustin = {fmt(disc['tustin'], 4)} {tustin_rel} the kappa = -1/2 Routh bound. For backward
  Euler they do not: the corrected eq. 17 is the backward-Euler loop's polynomial in w = (z - 1)/(Tz), but |z| < 1 means
  |1 - wT| > 1, a region that contains the whole left half-plane and more. At sigma = {fmt(mid, 3)}, between the
  Routh bound {fmt(bd['derived'], 4)} and the backward-Euler bound {fmt(disc['backward_euler'], 4)}, a root of eq. 17
  has Re w = {fmt(wpl['max_real'], 3)} 1/s > 0 (Routh: unstable) while min |1 - wT| = {fmt(wpl['min_abs_1_minus_wT'], 4)} > 1
  (sampled loop: stable). Forward Euler (z = 1 + wT) makes the loop stable only inside the disc |1 + wT| < 1, which
  lies within the left half-plane, so its bound ({fmt(disc['forward_euler'], 4)}) {fe_rel} the Routh bound of its own
  substitution (kappa = 0, {fmt(s_dom.forward_euler_continuous, 4)}). The exact (zoh) loop, {fmt(exact, 4)}, is none of these; the
  `_current` rows update rho from the current sample instead of the previous one (eq. 11 prints the previous one).

![Stability region over (sigma, beta) at T = 4 ms, m_d = 1, b_d = 44, k_e = 8000: colour is the exact spectral radius (stable below 1); at beta = 0.3 the printed eq. 20 boundary (gold, black-cased) is at sigma = {fmt(bd['printed_eq20'], 3)}, the derived (dashed) at {fmt(bd['derived'], 3)} and the exact (solid) at {fmt(exact, 3)}; the star is the operating point sigma = {sigma_op:g}, beta = {beta_op:g}, {'outside' if bd['printed_eq20'] < sigma_op else 'inside'} the printed bound and {'inside' if exact > sigma_op else 'outside'} the exact one; circles are the simulated onsets of batched time-domain sweeps]({fig_rel})
{ctx.svg_link(fig_rel)}

Simulated onsets: batched sigma sweeps of the time-domain loop (eq. 10 realisation, ideal tracking, constant
k_e = 8000, sweep step {fmt(step)}), a run counted unstable when its force deviation grows.
In {len(agree)} of {len(brackets)} sweeps the simulated onset matches the exact sampled-data bound to within one
sweep step (near the bound the growth per sample tends to 0, so a finite run cannot resolve it more finely).

{chr(10).join(brk)}

![Stability region over (T, sigma) at beta = 0.3 with the operating point (star, T = 4 ms, sigma = 0.05): the exact bound is {fmt(ratio_T.min(), 2)}-{fmt(ratio_T.max(), 2)} times the printed eq. 20 bound (gold, black-cased) over T = {fmt(region_T.x[0])}-{fmt(region_T.x[-1])} s; the derived bound is within {100 * dev_T[0]:.1f} % of the exact one at the smallest T and {100 * dev_T[-1]:.0f} % off at the largest]({fig_T})
"""
    eq11_name, eq7_name = "eq. 11 (with beta(1-beta))", "eq. 7's gain (without)"
    s_verdict = verdict_bound_accuracy(bd["derived"], exact)
    v_cons, c_cons = verdict_over_conditions({eq11_name: bd["printed_eq20"] <= exact,
                                              eq7_name: bd["printed_eq20"] <= by_law["eq7_gain"]}, "the law")
    claims = [
        make_claim("The printed eq. 20 bound is the stability limit of the sampled adaptive law", fmt(bd["printed_eq20"], 4),
                   f"exact sampled-data {fmt(exact, 4)} (law eq. 11), {fmt(by_law['eq7_gain'], 4)} (law of eq. 7's gain)",
                   "does not hold",
                   f"Under the law of eq. 11 the exact limit is {exact / bd['printed_eq20']:.1f}x the printed one (the "
                   "printed bound is conservative: its eq. 17 lacks beta(1-beta) on sigma); under eq. 7's gain, the law "
                   f"the printed eq. 17 is built on, the exact limit is {fmt(by_law['eq7_gain'], 4)}, below the printed "
                   "bound, which is then optimistic.", source="eq. 20"),
        make_claim("The printed eq. 20 bound is conservative", "(implied: the simulations use sigma up to 0.05)",
                   f"printed {fmt(bd['printed_eq20'], 4)}; exact {fmt(exact, 4)} ({eq11_name}), "
                   f"{fmt(by_law['eq7_gain'], 4)} ({eq7_name})",
                   v_cons, "Conservative means below the exact limit of the sampled loop (eq. 10 filter, ZOH, ideal "
                   "tracking, k_e = 8000 N/m).", source="eq. 20", condition=c_cons),
        make_claim("The paper's S ~ (1-Ts)/(Ts) gives the stability limit (corrected derivation)", "(implied by eq. 17-20)",
                   f"derived {fmt(bd['derived'], 4)} vs exact {fmt(exact, 4)} ({100 * (bd['derived'] / exact - 1):+.1f} %)",
                   s_verdict, ("Close but optimistic: sigma between the two is predicted stable and is not; the "
                              if bd["derived"] > exact else "Close and conservative; the ") +
                   ("approximation is the backward-Euler map, which has -1 where the Laurent series of 1/(e^{Ts}-1) has "
                    "-1/2 (see the discretisation note)."), source="eq. 17-20",
                   tolerance=f"holds within {100 * BOUND_REL_TOL:g} % of the exact limit and on its safe side, partly "
                             "within it on the unsafe side (our reading: the paper states no accuracy)"),
    ]
    v, cond = verdict_over_conditions({eq11_name: exact > sigma_op, eq7_name: by_law["eq7_gain"] > sigma_op},
                                      "the law")
    claims.append(make_claim("Sigma range 0..0.05 of Sec. 4.1 is stable", "0..0.05",
                             f"exact bound {fmt(exact, 4)} ({eq11_name}), {fmt(by_law['eq7_gain'], 4)} ({eq7_name})",
                             v, "For the eq. 10 filter in the exact sampled loop at the Sec. 4.1 values; not by the paper's "
                             "own eq. 20 under either law.", source="Sec. 4.1", condition=cond))
    claims.append(make_claim(
        "Simulated runs lose stability where the exact analysis says", "(not in the paper)",
        f"{len(agree)}/{len(brackets)} sweeps match the exact bound within one step ({fmt(step)})",
        "holds" if len(agree) == len(brackets) else ("does not hold" if not agree else "partly"),
        "Time-domain sweeps with the eq. 10 realisation and ideal tracking against the ZOH spectral radius.",
        kind="toolkit"))
    claims.append(make_claim(
        "The backward-Euler sampled loop and the Routh test of the same substitution disagree only through the stability "
        "region (|1 - wT| > 1 against Re w < 0)", "(not in the paper)",
        f"at sigma = {fmt(mid, 3)}: max Re w = {fmt(wpl['max_real'], 3)} 1/s, min |1 - wT| = "
        f"{fmt(wpl['min_abs_1_minus_wT'], 4)}", "holds" if (not wpl["routh_stable"] and wpl["backward_euler_stable"])
        else "does not hold", "Roots of the corrected eq. 17 between the two bounds: unstable by Routh, stable as a "
        "sampled loop.", kind="toolkit"))
    numbers = {"sigma_bounds": bd, "exact_bound_by_law": by_law, "s_domain_bounds": s_dom.as_dict(),
               "w_plane_check": {k: v for k, v in wpl.items() if k != "roots"},
               "laurent_S": ser,
               "onsets": [{"sigma": s, "beta": b} for s, b in onsets], "brackets": brackets,
               "region": {"x": "sigma", "y": "beta", "points": int(region.x.size),
                          "stable_fraction": float(np.mean(region.stable))}}
    regenerate = [("foanalysis stability --json", "the sigma bounds"),
                  ("foanalysis stability region --x sigma --y beta --x-range 0 1 --y-range 0.05 0.95 --out region.png",
                   "the (sigma, beta) region"),
                  (f"foanalysis simulate sweep --param sigma --range 0 1 --points {sig.size} --t-end {4 if ctx.quick else 8} "
                   "--beta 0.3 --json", "one row of the simulated-onset table (ideal mode; other beta with --beta)")]
    return Section("stability", TITLE, md, numbers, claims, regenerate)

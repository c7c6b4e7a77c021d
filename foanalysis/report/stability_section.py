"""Report section: exact sampled-data stability, the region over (sigma, beta), simulated onsets on it."""
import numpy as np

from .build import Section, claim

TITLE = "Exact stability: sampled-data loop, regions, simulated onsets"


def _fmt(v):
    return "none" if v is None else f"{v:.4g}"


def simulated_onsets(betas, sigma_values, t_end, mode="ideal"):
    """Simulated instability onset sigma for each beta: midpoint of the last stable / first unstable sweep value.

    Returns a list of ``(sigma_onset, beta)`` for the betas whose sweep found an onset, and the raw brackets.
    """
    from ..simulation import sweep_stability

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
    from ..plotting.stability import plot_region
    from ..regions import sigma_bounds, stability_region

    bounds = sigma_bounds()
    bd = bounds.as_dict()
    ctx.progress("  stability region grid")
    region = stability_region("sigma", "beta", x_range=(0.0, 1.0), y_range=(0.05, 0.95),
                              points=80 if ctx.quick else 200)
    ctx.progress("  simulated onsets (batched sigma sweeps, eq. 10 realisation, ideal tracking)")
    betas = [0.2, 0.5, 0.8] if ctx.quick else [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
    sig = np.linspace(0.0, 1.0, 51 if ctx.quick else 201)
    onsets, brackets = simulated_onsets(betas, sig, t_end=4.0 if ctx.quick else 8.0)
    fig = plot_region(region, onsets=onsets)
    fig_rel = ctx.figure(fig, "stability_region_sigma_beta", svg=True)
    ctx.progress("  region over (T, sigma)")
    region_T = stability_region("T", "sigma", x_range=(0.0005, 0.02), y_range=(0.0, 1.0),
                                points=60 if ctx.quick else 150)
    fig_T = ctx.figure(plot_region(region_T), "stability_region_T_sigma")

    exact = bd["sampled_exact"]
    rows = ["| model | sigma bound | contains 0.05 |", "|---|---|---|"]
    rows += [f"| {k} | {v:.4g} | {'yes' if v > 0.05 else 'no'} |" for k, v in
             [("printed eq. 20", bd["printed_eq20"]), ("derived (corrected eq. 17-20)", bd["derived"]),
              ("exact sampled-data (zoh, previous-sample update)", exact)]
             + [(f"discretisation: {k}", v) for k, v in bd["by_discretisation"].items()]]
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

![Stability region over (sigma, beta) at T = 4 ms, m_d = 1, b_d = 44, k_e = 8000: colour is the exact spectral radius (stable below 1); compare the printed eq. 20 boundary (dotted) with the derived (dashed) and exact (solid) ones, and the simulated onsets (markers) found by batched time-domain sweeps]({fig_rel})
{ctx.svg_link(fig_rel)}

Simulated onsets: batched sigma sweeps of the time-domain loop (eq. 10 realisation, ideal tracking, constant
k_e = 8000, sweep step {sig[1] - sig[0]:.3g}), a run counted unstable when its force deviation grows.
In {len(agree)} of {len(brackets)} sweeps the simulated onset matches the exact sampled-data bound to within one
sweep step (near the bound the growth per sample tends to 0, so a finite run cannot resolve it more finely).

{chr(10).join(brk)}

![Stability region over (T, sigma) at beta = 0.3: the printed eq. 20 bound is far inside the exact region at every T; the derived bound tracks the exact one as T -> 0]({fig_T})
"""
    claims = [
        claim("The printed eq. 20 bound is the stability limit of the sampled adaptive law", f"{bd['printed_eq20']:.4g}",
              f"exact sampled-data {exact:.4g}", False,
              f"The exact limit is {exact / bd['printed_eq20']:.1f}x the printed one; the printed bound is conservative "
              "because its eq. 17 lacks beta(1-beta) in the sigma term."),
        claim("The paper's S ~ (1-Ts)/(Ts) gives the stability limit (corrected derivation)", "(implied by eq. 17-20)",
              f"derived {bd['derived']:.4g} vs exact {exact:.4g} ({100 * (bd['derived'] / exact - 1):+.1f} %)", None,
              "Close but optimistic: sigma between the two is predicted stable and is not; the approximation is the "
              "backward-Euler map, which drops the -1/2 of the Laurent series of 1/(e^{Ts}-1)."),
        claim("Sigma range 0..0.05 of Sec. 4.1 is stable", "0..0.05", f"exact bound {exact:.4g}", exact > 0.05,
              "Holds for the exact sampled-data loop at the Sec. 4.1 values, though not by the paper's own eq. 20."),
        claim("Simulated runs lose stability where the exact analysis says", "(not in the paper)",
              f"{len(agree)}/{len(brackets)} sweeps match the exact bound within one step ({step:.3g})", len(agree) == len(brackets),
              "Time-domain sweeps with the eq. 10 realisation and ideal tracking against the ZOH spectral radius."),
    ]
    numbers = {"sigma_bounds": bd, "onsets": [{"sigma": s, "beta": b} for s, b in onsets], "brackets": brackets,
               "region": {"x": "sigma", "y": "beta", "points": int(region.x.size),
                          "stable_fraction": float(np.mean(region.stable))}}
    regenerate = [("foanalysis stability --json", "the sigma bounds"),
                  ("foanalysis stability region --x sigma --y beta --x-range 0 1 --y-range 0.05 0.95 --out region.png",
                   "the (sigma, beta) region"),
                  ("foanalysis simulate sweep --param sigma --range 0 0.4 --points 41 --json", "a simulated sigma sweep")]
    return Section("stability", TITLE, md, numbers, claims, regenerate)

"""Report section: a design study of the paper's FO-AIC over the stiffness range with an uncertain
robot (a small version of ``studies/fo_aic_robustness.toml``, run serially in the report's worker)."""
import os
import shutil
import tempfile

from ..paper.params import PAPER_DEFAULT, PAPER_SCENARIO
from .section import Section

TITLE = "Design study: FO-AIC over k_e = 2e3..5e4 N/m with mass and friction known to 20 %"


def _description(quick):
    return {
        "name": "report-fo-aic-robustness", "analysis": "contact", "seed": 2026, "samples": 4 if quick else 8,
        "outputs": ["overshoot_N", "steady_state_error_N", "stable", "sigma_margin"],
        "fixed": {"controller": "fo-aic", "realisation": "gl", "environment": "paper", "t_end": 4.0},
        "grid": {"alpha": [1.1, 1.3, 1.7] if quick else {"linspace": [1.1, 1.9, 5]}, "sigma": [0.01, 0.05, 0.2, 0.5],
                 "k_e": {"logspace": [2e3, 5e4, 3 if quick else 4]}},
        "sample": {"m": {"dist": "uniform", "low": 0.64, "high": 0.96},
                   "c_v": {"dist": "uniform", "low": 0.8, "high": 1.2},
                   "F_c": {"dist": "uniform", "low": 2.4, "high": 3.6}},
    }


def map_caption(smap, fmt):
    """The stability map's caption, from the map it draws: where every run is stable and the least stable cell.

    Parameters
    ----------
    smap : StudyMap
        ``stable`` reduced by ``mean`` over the other dimensions.
    fmt : callable
        Number formatter.
    """
    import numpy as np

    v = np.asarray(smap.values, float)
    full = {}
    for j, a in enumerate(smap.y):
        s = [x for i, x in enumerate(smap.x) if v[j, i] == 1.0]
        if s:
            full[a] = s
    where = "; ".join(f"alpha = {fmt(a)} at sigma = {', '.join(fmt(x) for x in s)}" for a, s in full.items()) or "nowhere"
    j, i = np.unravel_index(np.nanargmin(v), v.shape)
    return (f"Stable share of the runs per (sigma, alpha), over the {' and '.join(smap.reduced_over)} of the study "
            f"(percentages in the cells): every run is stable at {where}; the least stable cell is alpha = "
            f"{fmt(smap.y[j])}, sigma = {fmt(smap.x[i])} ({v[j, i]:.0%})")


def build(ctx):
    """Build the study section of the report.

    Parameters
    ----------
    ctx : ReportContext
        Output folder, quick flag and progress printer (:class:`~foanalysis.report.section.ReportContext`).
    """
    import numpy as np

    from ..paper.claims import fmt

    from ..plotting.studies import plot_split_histogram, plot_study_map
    from ..studies import open_results, run_study, stability_map, summarize

    desc = _description(ctx.quick)
    tmp = tempfile.mkdtemp(prefix="foanalysis_study_")
    try:
        folder = os.path.join(tmp, "study")
        ctx.progress("  contact study (serial, one batched simulation per chunk)")
        run_study(desc, folder, scheduler="serial", progress=False)
        s = summarize(folder)
        smap = stability_map(folder, "sigma", "alpha", reduce="mean")
        fig_map = ctx.figure(plot_study_map(smap, labels={"sigma": "update rate sigma [-]", "alpha": "FO order alpha [-]"},
                                            annotate=True), "study_stability_map_sigma_alpha")
        map_cap = map_caption(smap, fmt)
        ds = open_results(folder)
        stable = np.asarray(ds["stable"].values)  # (alpha, sigma, k_e, sample)
        over = np.asarray(ds["overshoot_N"].values)
        # the runs that diverged or lost contact in a bar of their own: their "overshoot" is where they stopped
        good = (stable == 1) & np.isfinite(over)
        hist_counts, hist_edges = np.histogram(over[good], bins=30)
        n_apart = int(over.size - good.sum())
        fig_hist = ctx.figure(plot_split_histogram(hist_edges, hist_counts, n_apart, "overshoot above F_d (N)"),
                              "study_overshoot_histogram")
        alphas, sigmas, ds_k_e = ds.alpha.values, ds.sigma.values, ds.k_e.values
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    rows = ["| alpha \\ sigma | " + " | ".join(f"{v:g}" for v in sigmas) + " |",
            "|---|" + "---|" * len(sigmas)]
    for i, a in enumerate(alphas):
        cells = []
        for j in range(len(sigmas)):
            st = stable[i, j]
            ok = over[i, j][st == 1]
            worst = f", worst overshoot {ok.max():.3g} N" if ok.size else ""
            cells.append(f"{st.mean():.0%} stable{worst}")
        rows.append(f"| {a:g} | " + " | ".join(cells) + " |")
    alpha_p, sigma_p = PAPER_DEFAULT.alpha, PAPER_SCENARIO.sigma_max  # the paper's order and top of its sigma range
    i13 = int(np.argmin(np.abs(alphas - alpha_p))) if np.any(np.isclose(alphas, alpha_p)) else None
    paper_range = [j for j, v in enumerate(sigmas) if v <= sigma_p]
    frac = None if i13 is None else float(stable[i13][paper_range].mean())
    # Not a claim of the paper (it shows one k_e and the nominal robot): a finding beyond it, stated
    # in the text rather than in the claims table.
    claims = []
    finding = ""
    if frac is not None:
        kes = ds_k_e
        per_k = [float(stable[i13][paper_range][:, k].mean()) for k in range(len(kes))]
        finding = (f"At the paper's alpha = {alpha_p:g} and its range sigma <= {sigma_p:g}: {frac:.0%} of the runs are stable; "
                   "per k_e " + ", ".join(f"{k:.3g} N/m: {f:.0%}" for k, f in zip(kes, per_k)) + ".")
    m = s["metrics"]
    ms = s["metrics_stable"] or {}
    md = "\n".join([
        "The question an adopter asks: over the stiffness range the robot will meet, with mass and friction "
        "known only to 20 %, which (alpha, sigma) keep the loop stable and what overshoot follows? "
        f"A {' x '.join(f'{d} {n}' for d, n in zip(s['dims'], s['shape']))} study ({s['points']} contact runs of 4 s, "
        "the sample shared by every grid point) answers it with `foanalysis study`; the full-size version is "
        "`studies/fo_aic_robustness_full.toml` (about 1.3e6 runs, for a cluster).",
        "",
        f"Stable fraction over the study: **{s['stable_fraction']:.3g}**. Overshoot over all runs: "
        f"min {m['overshoot_N']['min']:.3g}, p95 {m['overshoot_N']['p95']:.3g}, max {m['overshoot_N']['max']:.3g} N; "
        f"over the stable runs only: p95 {ms.get('overshoot_N', {}).get('p95') or float('nan'):.3g}, "
        f"max {ms.get('overshoot_N', {}).get('max') or float('nan'):.3g} N.",
        "",
        "Stable share and worst overshoot among the stable runs, per (alpha, sigma), over every k_e and robot:",
        "",
        "\n".join(rows),
        "",
        "Stable share per stiffness (over alpha, sigma and the robots): "
        + ", ".join(f"k_e = {r['value']:.3g} N/m: {r['stable_fraction']:.0%}" for r in s["per_parameter"]["k_e"]) + ". "
        + finding + " (Stable = neither diverged nor lost contact; GL realisation, inner servo, friction, "
        "unilateral spring.)",
        "",
        f"![{map_cap}]({fig_map})",
        "",
        f"![Overshoot of the {int(hist_counts.sum())} stable runs (histogram, {fmt(hist_edges[0], 3)}-"
        f"{fmt(hist_edges[-1], 3)} N) and, in a bar of their own, the {n_apart} runs that diverged or lost contact]"
        f"({fig_hist})",
    ])
    numbers = {k: s[k] for k in ("points", "completed", "stable_fraction", "metrics", "metrics_stable")}
    numbers["per_alpha"] = s["per_parameter"]["alpha"]
    regenerate = [("foanalysis study run studies/fo_aic_robustness.toml --out out/fo_aic && "
                   "foanalysis study show out/fo_aic --map sigma,alpha --reduce min", "the design study (a larger grid)")]
    return Section("study", TITLE, md, numbers, claims, regenerate)

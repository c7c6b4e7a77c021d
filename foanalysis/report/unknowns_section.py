"""Report section: the claims that hang on what the paper does not state, judged over the declared space of
unknowns (:mod:`foanalysis.paper.unknowns`) on the study engine (issue 27 items 1-3).

Each judged claim keeps its place (and key) in the claims table of the section that states it; this section
gives its verdict over the space (``numbers["overrides"]``, applied by :func:`foanalysis.report.build.apply_overrides`),
and the single-setting verdict stays in the claim as ``default_setting_verdict``.  The same studies run in
``--quick`` and in the full report (cached: :mod:`.study_cache`), so both reach the same verdicts.
"""
import math

from . import space_claims as SC
from .section import Section

TITLE = "Verdicts over the unknowns the paper does not state"

ALPHAS = (1.1, 1.3, 1.5, 1.7, 1.9)
SIGMAS = (0.01, 0.02, 0.03, 0.04, 0.05)
WINDOWS = SC.WINDOWS
K_E_EXACT = tuple(round(1e3 * 10 ** (i / 10.0), 1) for i in range(28))  # 1e3 .. 5e5 N/m
MEMORY_WINDOWS = (0, 125, 250, 500)  # GL memory in samples (0: the full memory; 0.5, 1 and 2 s)
K_E_SIM = (1e4, 1.5e4, 2e4, 2.5e4, 3e4, 4e4, 5e4, 7e4, 1e5, 1.4e5)


def _records(ds):
    from .study_cache import study_records

    return study_records(ds)


def _contact_desc(fo, io, window, grid, defuzz="centroid", tag=""):
    return {"name": f"unknowns-contact-{tag}{fo}-{io}-{window}-{defuzz}", "analysis": "contact_unknowns",
            "fixed": {"fo_realisation": fo, "io_realisation": io, "t_end": WINDOWS[window], "defuzz": defuzz},
            "grid": grid}


def _contact(fo, io, window, grid, run, defuzz="centroid", tag=""):
    from .study_cache import cached_study

    desc = _contact_desc(fo, io, window, grid, defuzz, tag)
    return [dict(r, fo_realisation=fo, io_realisation=io, steady_window=window, defuzzification=defuzz)
            for r in _records(cached_study(desc, run))]


def _largest_stable(recs, var, flag="stable"):
    """Per alpha: the largest k_e below which every grid k_e is stable (inf when all are)."""
    out = {}
    for a in ALPHAS:
        rs = sorted((r for r in recs if abs(r["alpha"] - a) < 1e-9), key=lambda r: r["k_e"])
        lim = math.inf
        for i, r in enumerate(rs):
            if r[flag] < 0.5:
                lim = rs[i - 1]["k_e"] if i else 0.0
                break
        out[a] = lim
    return out


def _stability(P, run):
    """'A lower order gives a more stable contact' on the sampled loop: largest stable k_e against alpha."""
    from ..paper.measures import contact_phase_margin
    from ..paper.space import space_row
    from .study_cache import cached_study

    sigma = P.SIGMA_RANGE[1]
    exact = _records(cached_study({"name": "unknowns-stability-exact", "analysis": "stability",
                                   "fixed": {"sigma": sigma}, "grid": {"alpha": list(ALPHAS), "k_e": list(K_E_EXACT)}},
                                  run))
    sim = _records(cached_study({"name": "unknowns-stability-simulated", "analysis": "contact",
                                 "fixed": {"controller": "fo-aic", "realisation": "gl", "environment": "constant",
                                           "t_end": 4.0, "sigma": sigma},
                                 "outputs": ["stable"], "grid": {"alpha": list(ALPHAS), "k_e": list(K_E_SIM)}}, run))
    lims = {"exact_eq10": _largest_stable(exact, "k_e"), "simulated_gl": _largest_stable(sim, "k_e")}
    rows = []
    for model, lim in lims.items():
        seq = [lim[a] for a in ALPHAS]
        # "lower order, more stable": the stable range of k_e must not grow with the order
        rows.append(space_row({"sampled_loop": model}, all(b <= a for a, b in zip(seq, seq[1:]))))
    pm = contact_phase_margin(list(ALPHAS))
    key = SC.K_STABLE
    return key, SC.judge(key, rows), lims, {a: pm[a]["phase_margin_deg"] for a in ALPHAS}


def _fmt_lim(x):
    from ..paper.claims import fmt

    return f"> {fmt(max(K_E_SIM) / 1e3)}" if math.isinf(x) else fmt(x / 1e3)


def _contact_plan():
    """The contact studies over the unknowns, in the order :func:`_judge_all` reads them:
    ``(part, fo, io, window, grid, defuzzification, tag)``; ``part`` names the record list it joins."""
    from ..paper.unknowns import UNKNOWNS as U

    bw = list(U["inner_bandwidth"].values)
    grid4 = {"inner_bandwidth": bw, "k_d": list(U["k_d"].values), "eq11": [0.0, 1.0]}
    grid10 = {"inner_bandwidth": [600.0], "k_d": list(U["k_d"].values), "eq11": [0.0, 1.0]}
    # every FO realisation with the ZOH IO rows, and the GL IO rows once: the IO rows do not depend on the FO
    # realisation nor the FO rows on the IO one, so the ranking pairs them in post-processing
    # and eq. 21's weighted-average defuzzification for the fuzzy rows, at the GL realisation
    combos = [(fo, "zoh", "centroid") for fo in U["fo_realisation"].values] + [("gl", "gl", "centroid"),
                                                                             ("gl", "zoh", "weighted"),
                                                                             ("gl", "gl", "weighted")]
    plan = []
    for fo, io, dz in combos:
        plan += [("S4", fo, io, "2-4", grid4, dz, ""), ("S10", fo, io, "8-10", grid10, dz, "")]
    plan += [("SIG", "gl", "zoh", w, {"sigma": list(SIGMAS), "eq11": [0.0, 1.0]}, "centroid", "") for w in WINDOWS]
    # the overshoot over the paper's update rates at every setting of the Fig. 7 unknowns (4 s runs)
    grid_sig4 = {"inner_bandwidth": bw, "sigma": list(SIGMAS), "eq11": [0.0, 1.0]}
    plan += [("SIG4", fo, io, "2-4", grid_sig4, dz, "sigma-") for fo, io, dz in combos]
    # FO-AIC over the orders of Fig. 3 at every setting of its unknowns (the IO and fuzzy rows do not enter)
    grid_al = {"inner_bandwidth": bw, "alpha": list(ALPHAS), "eq11": [0.0, 1.0]}
    plan += [("AL", fo, "zoh", "2-4", grid_al, "centroid", "alpha-") for fo in U["fo_realisation"].values]
    return plan


def prefetch():
    """Compute the studies of :func:`_judge_all` into the cache in the reverse order (a helper process of a
    cold full report, :func:`_start_helper`): the section reads them from the start while this fills them
    from the end.  A study is computed once whichever reaches it first (:func:`.study_cache.cached_study`
    holds a lock while it computes one, and the other then reads it), so the report is the same."""
    from ..paper import claims as P
    from . import space_claims_more as M
    from .quadruped_studies import unknowns_walks

    M.landing_studies(True)
    M.bound_studies(True)
    M.fig3_studies(True)
    _stability(P, True)
    unknowns_walks(True)
    for part, fo, io, window, grid, dz, tag in reversed(_contact_plan()):
        _contact(fo, io, window, grid, True, dz, tag=tag)


def _start_helper():
    """Start :func:`prefetch` in a child process on the other core (it dies with this process), or None."""
    import os
    import subprocess
    import sys

    from .workers import die_with_parent, package_root

    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root(), env.get("PYTHONPATH")) if p)
    try:
        return subprocess.Popen([sys.executable, "-c", "from foanalysis.report.unknowns_section import prefetch; "
                                 "prefetch()"], env=env, cwd=package_root(), stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, preexec_fn=die_with_parent)
    except OSError:  # no helper: this process computes every study itself
        return None


def _stop_helper(proc):
    if proc is None:
        return
    try:
        proc.wait(timeout=30)  # every study it could reach is in the cache by now: it ends by reading them
    except Exception:
        proc.kill()
        proc.wait()


def _judge_all(ctx, run):
    """Every space verdict: ``(key -> SpaceVerdict, largest stable k_e, phase margins, contact points)``.

    Raises NotCached (from :func:`.study_cache.cached_study`) when ``run`` is False and a study is not cached.
    """
    from .study_cache import is_cached

    plan = _contact_plan()
    # a cold cache: a helper process fills it from the other end on the second core
    helper = _start_helper() if run and not all(is_cached(_contact_desc(*p[1:])) for p in plan) else None
    try:
        return _judge_all_studies(ctx, run, plan)
    finally:
        _stop_helper(helper)


def _judge_all_studies(ctx, run, plan):
    from ..paper import claims as P
    from ..paper.unknowns import UNKNOWNS as U
    from .quadruped_studies import unknowns_walks
    from .study_cache import cached_study

    ctx.progress("  contact studies over the unknowns (cached)")
    got = {"S4": [], "S10": [], "SIG": [], "SIG4": [], "AL": []}
    for part, fo, io, window, grid, dz, tag in plan:
        got[part] += _contact(fo, io, window, grid, run, dz, tag=tag)
    S4, S10, SIG, SIG4, AL = (got[k] for k in ("S4", "S10", "SIG", "SIG4", "AL"))
    # the ramp over three update rates too (the claim that a lower rate suppresses the instability a little),
    # and both defuzzifications (the Fig. 9 claims compare the fuzzy rows)
    # and the paper's single run (the fig9 profile: the step, then the rise from the stepped stiffness), which
    # carries both events: its records serve the step claims and the ramp claims
    F9 = ([], [])
    rates = [0.01, 0.025, 0.05]
    for dz in U["defuzzification"].values:
        for env, sig, parts, run9 in (("step", [0.05], (0,), "split"), ("ramp", rates, (1,), "split"),
                                      ("fig9", rates, (0, 1), "single")):
            fixed = {"environment": env, "t_end": 10.0, **({"defuzz": dz} if dz != "centroid" else {})}
            recs = [dict(r, defuzzification=dz, fig9_run=run9) for r in _records(cached_study(
                {"name": f"unknowns-fig9-{env}" + ("" if dz == "centroid" else f"-{dz}"), "analysis": "contact_unknowns",
                 "fixed": fixed, "grid": {"k_high": list(U["k_high"].values), "sigma": sig}}, run))]
            for i in parts:
                F9[i].extend(r for r in recs if i == 1 or r["sigma"] == 0.05)
    ramp_by_sigma = {}
    for r in F9[1]:
        ramp_by_sigma.setdefault((r["k_high"], r["defuzzification"], r["fig9_run"]), []).append(r)
    F9 = (F9[0], [r for r in F9[1] if r["sigma"] == 0.05])
    memory = {L: _records(cached_study({"name": f"unknowns-memory-{L}", "analysis": "contact",
                                        "fixed": {"controller": "fo-aic", "t_end": 10.0, "memory": L or None},
                                        "outputs": ["overshoot_N", "steady_state_error_N"],
                                        "grid": {"sigma": [0.05]}}, run))[0] for L in MEMORY_WINDOWS}
    ctx.progress("  quadruped studies over model, contact softness, gait (cached)")
    quad = unknowns_walks(run)
    ctx.progress("  sampled-loop stability against the order (cached)")
    skey, sv, lims, pm = _stability(P, run)
    ctx.progress("  Fig. 3 tracking, the sigma bound on the simulated loop, the landing (cached)")
    more = _more(run)
    verdicts = SC.contact_claims(S4, S10, SIG, F9)
    verdicts[SC.K_ORDER] = SC.order_claim(S4)
    verdicts[SC.K_RATE_OVER] = SC.rate_overshoot_claim(SIG4)
    verdicts[SC.K_FIG3_ORDER] = SC.fig3_order_claim(AL)
    verdicts.update(SC.quadruped_claims(quad))
    verdicts[skey] = sv
    verdicts.update({k: v for k, (v, _) in more["verdicts"].items()})
    n_contact = len(S4) + len(S10) + len(SIG) + len(SIG4) + len(AL) + sum(len(f) for f in F9)
    return verdicts, lims, pm, n_contact, _further(S4, quad, ramp_by_sigma, memory), more


def _more(run):
    """The Fig. 3 tracking, sigma-bound and landing claims (:mod:`.space_claims_more`): their verdicts with
    the text each adds, and the study sizes."""
    from ..paper.claims import LANDING_SAME_PEAK_REL, fmt
    from ..paper.params import PAPER_DEFAULT as PD, PAPER_SCENARIO as PS
    from ..paper.sampled_data import critical_sigma
    from ..paper.space_analysis import EQ11_FACTOR
    from . import space_claims_more as M

    F3, SB, walks = M.fig3_studies(run), M.bound_studies(run), M.landing_studies(run)
    bound = float(critical_sigma(PD.alpha - 1.0, PS.dt, PD.m_d, PD.b_d, PS.k_e))
    vb, edges = M.bounds_gl_claim(SB, bound)
    vl, counts = M.landing_claim(walks)
    firsts = [e[0] for e in edges.values() if e[0] is not None]
    if firsts:
        lo_e = min(firsts)
        bw_lo = min(w for (_, w, law), e in edges.items() if law == "eq7" and e[0] == lo_e)
        edge_text = f"first unstable at sigma = {fmt(lo_e)} at the least ({fmt(bw_lo)} rad/s, eq. 7's gain; under "
    else:  # no setting went unstable on the grid: say so rather than fail on an empty minimum
        edge_text = (f"stable at every setting up to the grid's top sigma = {fmt(max(float(r['sigma']) for r in SB))} "
                     "(eq. 7's gain; under ")
    v3 = M.fig3_tracking_claim(F3)
    gains = {c: [r["value"] for r in v3.rows if r["setting"]["fig3_comparison"] == c] for c in ("orders", "io_aic")}
    verdicts = {
        M.K_FIG3_TRACK: (v3, "the smallest gain of the three force profiles in the RMS force error over 1-"
                         f"{M.FIG3_T_END:g} s: alpha = 1.1 against 1.9 {fmt(min(gains['orders']))} to "
                         f"{fmt(max(gains['orders']))} %, FO-AIC against IO-AIC {fmt(min(gains['io_aic']))} to "
                         f"{fmt(max(gains['io_aic']))} %; margins in percentage points to the 'slight' band"),
        M.K_BOUNDS_GL: (vb, "the FO operator realised by GL or Oustaloup's filter, on the full plant at constant k_e: "
                        + edge_text
                        + f"eq. 11 the simulated rate is sigma beta(1-beta), so its edge is eq. 7's / {fmt(EQ11_FACTOR)}), "
                        f"against the eq. 10 filter's exact bound {fmt(bound)}; margin: 10 % - |bound / edge - 1|"),
        M.K_LANDING: (vl, f"peaks within {100 * LANDING_SAME_PEAK_REL:g} % of each other in {counts['same_peak']} of "
                      f"{counts['n']} settings, an oscillation lasting into the walk in {counts['persists']} of {counts['n']}"
                      + (f"; the landings that settle do so within {fmt(counts['longest_settle_s'], 2)} s of touch-down"
                         if counts["longest_settle_s"] is not None else "")),
    }
    return {"verdicts": verdicts, "n_fig3": len(F3), "n_bound": len(SB), "n_landing": len(walks), "bound": bound}


def _further(S4, quad, ramp_by_sigma, memory):
    """The claims judged first here (issue 27 item 4): list of (claim, SpaceVerdict or None)."""
    from ..approx.defaults import DEFAULT_ORDER
    from ..paper import claims as P
    from ..paper.simulation.fuzzy import FuzzyScheduler
    from . import further_claims as F
    import numpy as np

    e, de = np.meshgrid(np.linspace(-30.0, 30.0, 61), np.linspace(-300.0, 300.0, 61))
    sig = {d: np.asarray(FuzzyScheduler(P.SIGMA_RANGE[1], defuzz=d)(e, de), dtype=float)
           for d in ("centroid", "weighted")}
    mem = {(None if L == 0 else L): {"overshoot_N": r["overshoot_N"], "steady_rms_N": r["steady_state_error_N"]}
           for L, r in memory.items()}
    return [F.ablation(S4, SC.value), F.smoother_joints(quad), F.update_rate_suppression(ramp_by_sigma, SC.value),
            F.short_memory(mem, P.FIG7_OVERSHOOT_N["fo-aic"].tol, P.FIG8_AIC.tol),
            F.eq21_defuzzification(float(np.max(np.abs(sig["centroid"] - sig["weighted"]))), P.SIGMA_RANGE[1]),
            F.mapping_efficiency(DEFAULT_ORDER, int(round(10.0 / 0.004))),
            F.conclusion_vs_sec42(P.LANDING_SAME_PEAK_REL)]


def _not_reached():
    """The quick report's section when the studies are not cached: every judged claim marked."""
    from ..paper.unknowns import CLAIM_UNKNOWNS, unknowns_table

    md = f"""
**Quick mode: not reached.** The studies over the unknowns are not in the cache, and `--quick` does not compute
them; the claims that depend on an unknown keep their single-setting verdicts in the claims table, marked *not
judged over the unknowns*. `foanalysis report` (the full report) computes and caches them; a `--quick` run after it
reads them and reaches the same verdicts.

{unknowns_table()}
"""
    from .further_claims import KEYS, placeholder

    overrides = {k: {"reached": False} for k in CLAIM_UNKNOWNS if k not in KEYS.values()}
    return Section("unknowns", TITLE, md, {"overrides": overrides, "reached": False},
                   [placeholder(name) for name in KEYS], [])


def build(ctx):
    """Build the section (the same studies in ``--quick`` and the full report).

    Parameters
    ----------
    ctx : ReportContext
        Output folder, quick flag and progress printer (:class:`~foanalysis.report.section.ReportContext`).
    """
    from ..paper.claims import fmt
    from ..paper.unknowns import CLAIM_UNKNOWNS, UNKNOWNS as U, label_of, unknowns_table
    from .study_cache import NotCached

    try:
        verdicts, lims, pm, n_contact, further, more = _judge_all(ctx, not ctx.quick)
    except NotCached:  # --quick reads the studies only when the cache holds them
        return _not_reached()
    overrides = {}
    for key, v in verdicts.items():
        names = ", ".join(label_of(n) for n in CLAIM_UNKNOWNS.get(key, ()))
        overrides[key] = {"reached": True, "verdict": v.verdict, "condition": v.condition,
                          "ours": f"over {names}: {v.text()}",
                          "reason": f"Judged over the declared unknowns ({names}; section 'Verdicts over the unknowns'): "
                                    "holds only if it holds at every plausible setting.",
                          "space": {k: x for k, x in v.as_dict().items() if k != "rows" or v.n_settings <= 64}}
        if key in more["verdicts"]:
            overrides[key]["ours"] += f" ({more['verdicts'][key][1]})"
    skey = SC.K_STABLE
    sv_over = overrides[skey]
    sv_over["ours"] = ("largest stable k_e (kN/m) at sigma = 0.05 for alpha = " + ", ".join(f"{a:g}" for a in ALPHAS)
                       + ": exact sampled eq. 10 loop " + ", ".join(_fmt_lim(lims['exact_eq10'][a]) for a in ALPHAS)
                       + "; simulated GL loop " + ", ".join(_fmt_lim(lims['simulated_gl'][a]) for a in ALPHAS)
                       + "; continuous phase margin (not the verdict) " + ", ".join(f"{fmt(pm[a])} deg" for a in ALPHAS))
    sv_over["reason"] = ("Judged on the sampled loop the controller runs in (T = 4 ms): 'more stable' as a larger range "
                         "of stable k_e. The continuous phase margin of k_e Y(jw) falls with alpha by construction "
                         "(the phase of (jw)^alpha is -90 alpha deg), so it cannot fail and is shown only beside it.")
    rows = ["| # | claim (key) | unknowns | settings | holds in | verdict | region / worst margin |", "|---|---|---|---|---|---|---|"]
    for i, (key, v) in enumerate(verdicts.items(), 1):
        names = ", ".join(label_of(n) for n in CLAIM_UNKNOWNS.get(key, ()))
        extra = v.region or (f"margin {fmt(v.margin)} {v.unit}".strip() if v.margin is not None else "")
        if v.near_edge:
            extra += " (within 10 % of the tolerance of its edge)"
        rows.append(f"| {i} | `{key}` | {names} | {v.n_settings} | {v.n_holds} | **{v.verdict}** | {extra} |")
    claims = []
    for c, v in further:  # the claims judged first here: their own rows of the claims table
        if v is not None:
            c["space"] = {k: x for k, x in v.as_dict().items() if k != "rows" or v.n_settings <= 64}
            rows.append(f"| {len(rows) - 1} | `{c['key']}` | {', '.join(label_of(n) for n in CLAIM_UNKNOWNS[c['key']])} | "
                        f"{v.n_settings} | {v.n_holds} | **{v.verdict}** | {v.region or ''} |")
            c["judged_over_unknowns"] = True
        claims.append(c)
    stab = ["| alpha | " + " | ".join(f"{a:g}" for a in ALPHAS) + " |", "|---|" + "---|" * len(ALPHAS),
            "| exact sampled loop, eq. 10 filter (kN/m) | " + " | ".join(_fmt_lim(lims["exact_eq10"][a]) for a in ALPHAS) + " |",
            "| simulated loop, GL operator (kN/m) | " + " | ".join(_fmt_lim(lims["simulated_gl"][a]) for a in ALPHAS) + " |",
            "| continuous phase margin of k_e Y at 8 kN/m (deg) | " + " | ".join(fmt(pm[a]) for a in ALPHAS) + " |"]
    md = f"""
The paper leaves modelling choices open that can change a verdict. Each is declared below with its plausible range
and why (`foanalysis.paper.unknowns`); each claim that depends on one is judged at every plausible setting (unique
settings only) and *holds* only if it holds at all of them, *does not hold* only if it fails at all of them, and is
otherwise *inconclusive* with the region where it holds. The margin is the worst signed distance to the tolerance edge;
a verdict within 10 % of the tolerance of its edge says so. The verdicts replace the single-setting verdicts in the
claims table (the latter stay in numbers.json as `default_setting_verdict`). Studies: {n_contact} contact points (six
controllers each) on the `contact_unknowns` analysis, {len(K_E_EXACT) * len(ALPHAS)} exact sampled-loop points, 
{len(K_E_SIM) * len(ALPHAS)} simulated stability runs, {more['n_fig3']} Fig. 3 points and {more['n_bound']} sigma-bound points
(`aic_unknowns`: FO-AIC and its IO-AIC twin), {more['n_landing']} landings and the quadruped walks, run by `foanalysis.studies` and cached
(a rerun reads them). The last rows of the table are claims the report did not judge before (issue 27); they are
listed at the end of the claims table.

{unknowns_table()}

{chr(10).join(rows)}

**A lower order gives a more stable contact, on the sampled loop.** The largest stable environment stiffness at
sigma = 0.05 (grid: exact {fmt(K_E_EXACT[0] / 1e3)}-{fmt(K_E_EXACT[-1] / 1e3)} kN/m, simulated
{fmt(K_E_SIM[0] / 1e3)}-{fmt(K_E_SIM[-1] / 1e3)} kN/m) against the order, beside the continuous-time phase margin the
paper's argument rests on (monotone by construction: shown, not judged):

{chr(10).join(stab)}
"""
    numbers = {"unknowns": {u.name: {"values": list(u.values), "default": u.default, "why": u.why,
                                     "source": u.source} for u in U.values()},
               "claim_unknowns": {k: list(v) for k, v in CLAIM_UNKNOWNS.items()},
               "overrides": overrides,
               "stability_largest_stable_k_e": {m: {str(a): x for a, x in d.items()} for m, d in lims.items()},
               "contact_phase_margin_deg": {str(a): x for a, x in pm.items()}, "reached": True}
    regenerate = [("python -c \"from foanalysis.paper.unknowns import unknowns_table; print(unknowns_table())\"",
                   "the table of unknowns")]
    return Section("unknowns", TITLE, md, numbers, claims, regenerate)

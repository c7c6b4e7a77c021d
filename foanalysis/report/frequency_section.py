"""Report section: the FO impedance against its approximations (Fig. 2 analogue, error atlas, eq. 8-10)."""
import numpy as np

from ..deprecation import MODEL_ALIASES, with_old_keys
from ..paper.params import DEFAULT_BAND, DEFAULT_ORDER
from .section import Section

TITLE = "FO impedance against its approximations (eq. 6-10, Fig. 2)"
ALPHAS = [1.1, 1.3, 1.5, 1.7, 1.9]
BAND = DEFAULT_BAND  # the toolkit's default Oustaloup filter (band, order N = DEFAULT_ORDER)
ERROR_BAND = (1e-1, 1e2)
OMEGA_RANGE = (1e-2, 1e4)  # the plotted grid (full report: POINTS log-spaced points)
POINTS = 400


def _table(comp):
    from ..paper.claims import fmt

    mx, rms, tol = comp.max_error(), comp.rms_error(), comp.within_tolerance()
    rows = ["| model | max mag error (dB) | max phase error (deg) | RMS mag (dB) | RMS phase (deg) | "
            f"within {comp.tol_db:g} dB / {comp.tol_deg:g} deg |", "|---|---|---|---|---|---|"]
    for name in mx:
        rng = tol[name]
        rows.append(f"| {name} | {fmt(mx[name]['mag_db'])} | {fmt(mx[name]['phase_deg'])} | {fmt(rms[name]['mag_db'])} | "
                    f"{fmt(rms[name]['phase_deg'])} | {f'{fmt(rng[0])} to {fmt(rng[1])} rad/s' if rng else 'nowhere'} |")
    return "\n".join(rows)


def _reference_io(omega):
    """The integer-order admittance (alpha = 2, eq. 5) the paper's Fig. 2 compares against."""
    from ..paper.impedance import fo_admittance
    from ..paper.params import ImpedanceParams

    y = fo_admittance(omega, ImpedanceParams(alpha=2.0))
    return {"omega": omega, "mag_db": 20 * np.log10(np.abs(y)), "phase_deg": np.degrees(np.angle(y)),
            "label": "integer order alpha = 2 (IO-AIC, eq. 5)"}


def build(ctx):
    """Build the frequency section of the report.

    Parameters
    ----------
    ctx : ReportContext
        Output folder, quick flag and progress printer (:class:`~foanalysis.report.section.ReportContext`).
    """
    from ..paper.comparison import compare_bode, error_atlas, frequency_grid
    from ..paper.impedance import effective_damping, effective_mass, paper_effective_mass
    from ..paper.claims import fmt, make_claim, verdict_all, verdict_band_coverage, verdict_monotonic
    from ..paper.measures import contact_phase_margin, eq8_identity_error, ordering_ranges, phase_approach
    from ..paper.params import ImpedanceParams
    from ..plotting.bode import plot_bode_comparison, plot_effective_parameters, plot_error_atlas

    points = 120 if ctx.quick else POINTS
    omega = frequency_grid(OMEGA_RANGE[0], OMEGA_RANGE[1], points)
    default = compare_bode(ImpedanceParams(), omega, band=BAND, order=DEFAULT_ORDER, error_band=ERROR_BAND)
    fig_default = ctx.figure(plot_bode_comparison(default), "bode_alpha_1.3", svg=True)
    comps = [compare_bode(ImpedanceParams(alpha=a), omega, band=BAND, order=DEFAULT_ORDER, error_band=ERROR_BAND) for a in ALPHAS]
    io_ref = _reference_io(omega)
    fig_orders = ctx.figure(plot_bode_comparison(comps, models=("exact", "beta_mapped"), reference=io_ref,
                                                 title="Fig. 2 analogue: exact FO admittance, beta-mapped model (eq. 9) "
                                                       "and the integer order, m_d = 1, b_d = 44"),
                            "bode_orders_fig2")

    alphas = np.linspace(1.05, 1.95, 7 if ctx.quick else 19)
    orders = [1, 2, 3, 5, 8] if ctx.quick else list(range(1, 13))
    atlas = error_atlas(alphas, orders, band=BAND, error_band=ERROR_BAND, points=100 if ctx.quick else 300)
    fig_atlas = ctx.figure(plot_error_atlas(atlas), "error_atlas")

    w_eff = frequency_grid(1e-1, 1e3, 60 if ctx.quick else 200)
    eff = {
        "omega": w_eff, "alpha": ALPHAS,
        "mass": [effective_mass(w_eff, ImpedanceParams(alpha=a)) for a in ALPHAS],
        "damping": [effective_damping(w_eff, ImpedanceParams(alpha=a)) for a in ALPHAS],
        "paper_mass": [paper_effective_mass(w_eff, ImpedanceParams(alpha=a)) for a in ALPHAS],
    }
    fig_eff = ctx.figure(plot_effective_parameters(eff), "effective_mass_damping")
    # Where the plotted curves are ordered by alpha: the captions and claims 3-4 are generated from this.
    mass_ord = ordering_ranges(w_eff, ALPHAS, eff["mass"])
    damp_ord = ordering_ranges(w_eff, ALPHAS, eff["damping"])

    # Numbers at the contact frequency scale (w = 50 rad/s, about sqrt(k_e beta / m_d) at the defaults).
    w0 = 50.0
    m50 = {a: float(effective_mass([w0], ImpedanceParams(alpha=a))[0]) for a in ALPHAS}
    b50 = {a: float(effective_damping([w0], ImpedanceParams(alpha=a))[0]) for a in ALPHAS}
    loss = {a: abs(np.tan(a * np.pi / 2)) for a in ALPHAS}
    # frequency where the FO damping terms of a = 1.1 and a = 1.9 are equal: w^0.8 = sin(0.55 pi)/sin(0.95 pi)
    w_cross = float((np.sin(0.55 * np.pi) / np.sin(0.95 * np.pi)) ** (1 / 0.8))
    beta_err = {a: c.max_error()["beta_mapped"] for a, c in zip(ALPHAS, comps)}
    worst_beta = max(beta_err.values(), key=lambda e: e["mag_db"])
    # "approximates": judged with the table's 1 dB / 5 deg over the error band (the paper states no accuracy)
    beta_ok = default.within_tolerance()["beta_mapped"]
    beta_verdict = verdict_band_coverage(beta_ok, ERROR_BAND)
    eq10_err = default.max_error()["eq10"]
    y9_low = abs(default.models["beta_mapped"].response[0])
    y10_low = abs(default.models["eq10"].response[0])
    # Fig. 2: how near the exact phase comes to -90 alpha at the top of the plotted range
    w_top = float(np.max(omega))
    approach = {a: phase_approach(a, w_top) for a in ALPHAS}
    flat = [a for a in ALPHAS if approach[a]["within_at_top"]]
    not_flat = [a for a in ALPHAS if not approach[a]["within_at_top"]]
    # "lower order is more stable": phase margin of the contact loop k_e Y(jw), alpha = 2 included
    pm = contact_phase_margin(ALPHAS + [2.0])  # k_e of the scenario (8000 N/m)
    pm_seq = [pm[a]["phase_margin_deg"] for a in ALPHAS + [2.0]]
    pm_verdict, _ = verdict_monotonic({"phase margin": pm_seq}, increasing=False)

    inc_from = mass_ord["increasing_from_rad_s"]
    mass_all = bool(np.all(mass_ord["increasing_in_alpha"]))
    damp_dec_to = damp_ord["decreasing_up_to_rad_s"]
    damp_inc_from = damp_ord["increasing_from_rad_s"]
    mass_text = ("the effective mass falls as alpha decreases at every plotted frequency" if mass_all else
                 f"the effective mass falls as alpha decreases above {fmt(inc_from, 2)} rad/s; below, the curves "
                 "cross (m_eff ~ w^(alpha-2) rises towards low frequency faster for low alpha)" if inc_from else
                 "the effective mass is not ordered by alpha over the plotted range")
    damp_text = (f"the effective damping rises as alpha decreases only below {fmt(damp_dec_to, 2)} rad/s"
                 if damp_dec_to else "the effective damping does not rise as alpha decreases at low frequency")
    if damp_inc_from:
        damp_text += f" and falls as alpha decreases above {fmt(damp_inc_from, 2)} rad/s"
    phase_text = (f"at the top of the plotted range ({fmt(w_top, 2)} rad/s) the exact phase is within 5 deg of its "
                  f"high-frequency limit -90 alpha deg for alpha = {', '.join(f'{a:g}' for a in flat) or 'none'}; for "
                  f"alpha = {', '.join(f'{a:g}' for a in not_flat)} it is not yet (alpha = 1.3 gets there only above "
                  f"{fmt(approach[1.3]['reached_at_rad_s'], 2)} rad/s, where m_d w^alpha outgrows b_d w)"
                  if not_flat else f"the exact phase is within 5 deg of -90 alpha deg at {fmt(w_top, 2)} rad/s for every order")

    numbers = {
        "band": list(BAND), "error_band": list(ERROR_BAND), "order": DEFAULT_ORDER,
        "grid": {"omega_min": OMEGA_RANGE[0], "omega_max": OMEGA_RANGE[1], "points": points},
        # "eq10_implied": the deprecated key of "eq10", kept beside it for readers of numbers.json
        "default_alpha_1.3": {"max_error": with_old_keys(default.max_error(), MODEL_ALIASES),
                              "rms_error": with_old_keys(default.rms_error(), MODEL_ALIASES),
                              "within_tolerance": with_old_keys(default.within_tolerance(), MODEL_ALIASES)},
        "beta_mapped_max_error_by_alpha": {str(a): e for a, e in beta_err.items()},
        "effective_mass_kg_at_50rad_s": {str(a): v for a, v in m50.items()},
        "effective_damping_Ns_per_m_at_50rad_s": {str(a): v for a, v in b50.items()},
        "effective_mass_ordered_by_alpha_from_rad_s": inc_from,
        "effective_damping_rises_as_alpha_falls_below_rad_s": damp_dec_to,
        "effective_damping_falls_as_alpha_falls_above_rad_s": damp_inc_from,
        "loss_factor_of_fo_term": {str(a): v for a, v in loss.items()},
        "damping_crossover_rad_s_alpha_1.1_vs_1.9": w_cross,
        "eq10_over_eq9_gain_at_low_frequency": y10_low / y9_low,
        "fig2_phase_approach": {str(a): v for a, v in approach.items()},
        "contact_phase_margin_deg": {str(a): v for a, v in pm.items()},
        "error_atlas": atlas.as_dict(),
    }
    src8 = "eq. 8, Sec. 3.1"
    eq8_err = max(eq8_identity_error(omega, alpha=a) for a in ALPHAS)
    claims = [
        make_claim("Eq. 8: Z(jw) = m_d w^a cos(a pi/2) + b_d (jw + rho) + j m_d w^a sin(a pi/2)",
                   "expansion of eq. 6", f"identity: max relative difference {fmt(eq8_err, 2)} over the {points} "
                   f"grid frequencies, alpha = {', '.join(f'{a:g}' for a in ALPHAS)}",
                   "holds" if eq8_err < 1e-12 else "does not hold",
                   "Euler's formula on the principal branch (j w)^a = w^a e^{j a pi/2}; the printed form against numpy's "
                   "complex power (round-off level: below 1e-12).", source=src8, tolerance="round-off, 1e-12",
                   category="erratum"),
        make_claim("Eq. 8 reading: effective mass m_d w^a sin(a pi/2), effective damping m_d w^a cos(a pi/2) + "
                   "b_d (jw + rho)", "as printed",
                   "mass = -m_d w^(a-2) cos(a pi/2) [kg], damping = b_d + m_d w^(a-1) sin(a pi/2) [N s/m]",
                   "does not hold", "Z maps position to force, so Re Z = k - m w^2 holds inertia and Im Z = b w holds "
                   "damping; the print swaps them (its 'mass' has units N/m and is 0 at a = 2, where the mass must be "
                   "m_d).", source=src8, category="erratum"),
        make_claim("Lowering the order lowers the inertia the FO term stores (Sec. 3.1)", "qualitative",
                   f"effective mass at 50 rad/s: {fmt(m50[1.9])} kg (a=1.9) -> {fmt(m50[1.1])} kg (a=1.1); ordered by "
                   f"alpha from {fmt(inc_from, 2)} rad/s up" if inc_from else "not ordered",
                   "holds" if mass_all else ("partly" if inc_from else "does not hold"),
                   f"Corrected effective mass -m_d w^(a-2) cos(a pi/2) on the plotted grid 0.1-1000 rad/s: {mass_text}.",
                   source="Sec. 3.1"),
        make_claim("Lowering the order shifts the FO term towards energy dissipation (Sec. 3.1)", "qualitative",
                   f"loss factor |tan(a pi/2)| of m_d (jw)^a: {fmt(loss[1.9])} (a=1.9) -> {fmt(loss[1.1])} (a=1.1); "
                   f"absolute damping at 50 rad/s: {fmt(b50[1.9])} -> {fmt(b50[1.1])} N s/m",
                   verdict_all([all(loss[a] > loss[b] for a, b in zip(ALPHAS, ALPHAS[1:])),
                                all(b50[a] > b50[b] for a, b in zip(ALPHAS, ALPHAS[1:]))]),
                   f"The dissipative share of the FO term grows as a decreases, but on the plotted grid {damp_text}; "
                   "'more dissipation' holds in relative terms, not in absolute damping at contact frequencies.",
                   source="Sec. 3.1"),
        make_claim("Lowering the order makes the contact more stable (Sec. 3.1, Fig. 2)", "qualitative",
                   "phase margin of k_e Y(jw), k_e = 8000 N/m: " + ", ".join(
                       f"a={a:g} {fmt(pm[a]['phase_margin_deg'])} deg" for a in ALPHAS + [2.0]),
                   pm_verdict, "Under ideal tracking the spring closes the loop around the admittance: m_d s^a + b_d s "
                   "+ k_e = 0; its phase margin falls monotonically with the order (alpha = 2 is IO-AIC), so a lower "
                   "order is more robust to delay and stiffness in this sense.", source="Sec. 3.1, Fig. 2",
                   tolerance="monotone ordering, no tolerance"),
        make_claim("Eq. 9 (beta-mapped) approximates the FO impedance (Sec. 3.2)", "an approximation, no error given",
                   f"max error over {ERROR_BAND[0]:g}-{ERROR_BAND[1]:g} rad/s: {fmt(beta_err[1.3]['mag_db'])} dB / "
                   f"{fmt(beta_err[1.3]['phase_deg'])} deg at a = 1.3; worst over a in {ALPHAS}: "
                   f"{fmt(worst_beta['mag_db'])} dB; within {default.tol_db:g} dB / {default.tol_deg:g} deg over "
                   + (f"{fmt(beta_ok[0])}-{fmt(beta_ok[1])} rad/s" if beta_ok else "no frequency"), beta_verdict,
                   f"A fair magnitude fit ({fmt(beta_err[1.3]['mag_db'], 2)} dB at a = 1.3), but the phase misses the "
                   "constant-phase character of s^a in the contact band; Oustaloup with N = 5 is "
                   f"{beta_err[1.3]['mag_db'] / default.max_error()['oustaloup']['mag_db']:.0f} times closer in magnitude "
                   "(table).", source="eq. 9",
                   tolerance=f"{default.tol_db:g} dB / {default.tol_deg:g} deg over the error band (ours: the paper "
                             "states no accuracy)"),
        make_claim("Eq. 10 is the time-domain form of eq. 9", "stated in Sec. 3.3",
                   f"eq. 10 admittance / eq. 9 admittance at low frequency = {y10_low / y9_low:.3f} (= beta(1-beta)); "
                   f"max error against exact {fmt(eq10_err['mag_db'])} dB / {fmt(eq10_err['phase_deg'])} deg",
                   "does not hold", "Eq. 9 is a parallel sum of two admittances; eq. 10 is one second-order filter with "
                   "mass m_d/beta and damping b_d/(beta(1-beta)): Y_10 = beta(1-beta)/((1-beta) m_d s^2 + b_d (s + "
                   "rho)), not Y_9.", source="eq. 9, 10", category="erratum"),
    ]
    cap_default = ("Bode of the exact FO admittance against every approximation at alpha = 1.3, one colour and line "
                   "style per model: in the error panels (error band shaded, Oustaloup filter band dashed) the eq. 10 "
                   f"filter departs by up to {fmt(eq10_err['mag_db'], 2)} dB and the beta-mapped model by "
                   f"{fmt(beta_err[1.3]['mag_db'], 2)} dB / {fmt(beta_err[1.3]['phase_deg'], 2)} deg, while both "
                   "Oustaloup filters stay below "
                   f"{fmt(max(default.max_error()[k]['mag_db'] for k in ('oustaloup', 'refined_oustaloup')), 1)} dB "
                   f"inside the error band {ERROR_BAND[0]:g}-{ERROR_BAND[1]:g} rad/s (outside it they depart towards "
                   "the ends of their filter band)")
    cap_orders = ("Analogue of the paper's Fig. 2: exact FO admittance (solid) and the beta-mapped model (dash-dot) for "
                  "alpha = 1.1 to 1.9 beside the integer-order admittance (alpha = 2, grey dashed); " + phase_text)
    cap_eff = ("Effective mass and damping of the FO impedance against frequency for alpha = 1.1 to 1.9 (left, centre), "
               f"and the quantity the paper calls effective mass (right, a stiffness): {mass_text}; {damp_text}")
    md = f"""
The exact admittance `Y = 1/(m_d s^alpha + b_d (s + rho))` (eq. 6, principal branch) against Oustaloup's filter
and the refined Oustaloup filter (band {BAND[0]:g}-{BAND[1]:g} rad/s, N = {DEFAULT_ORDER}, i.e. {2 * DEFAULT_ORDER + 1} zero/pole pairs; refined with
b = 10, d = 9 in the published form, which leaves a mid-band gain bias of 20 r log10(d/b) dB), the paper's
beta-mapped model (eq. 9) and the filter that eq. 10 implies, at the default parameters (m_d = 1, b_d = 44, rho = 0),
on {points} log-spaced frequencies from {OMEGA_RANGE[0]:g} to {OMEGA_RANGE[1]:g} rad/s.
Errors are over {ERROR_BAND[0]:g}-{ERROR_BAND[1]:g} rad/s.

![{cap_default}]({fig_default})
{ctx.svg_link(fig_default)}

{_table(default)}

![{cap_orders}]({fig_orders})

![Error atlas: max magnitude and phase error against alpha and N for each approximation over {ERROR_BAND[0]:g}-{ERROR_BAND[1]:g} rad/s (log colour scale); the beta-mapped model does not depend on N]({fig_atlas})

**Eq. 8 read correctly.** The impedance maps position to force, so the real part of `Z(jw)` holds stiffness and
inertia (`k - m w^2`) and the imaginary part holds damping (`b w`). The effective mass is
`-m_d w^(alpha-2) cos(alpha pi/2)` (kg) and the effective damping `b_d + m_d w^(alpha-1) sin(alpha pi/2)` (N s/m);
the paper's labels are swapped (its "effective mass" has units N/m and vanishes at alpha = 2).

![{cap_eff}]({fig_eff})

**Lower order, more stable contact.** With the spring environment closing the loop around the admittance, the
phase margin of `k_e Y(jw)` (k_e = 8000 N/m) is
{', '.join(f"{fmt(pm[a]['phase_margin_deg'])} deg at alpha = {a:g}" for a in ALPHAS + [2.0])}: it falls
with the order, the integer-order impedance having the least. This is the paper's continuous-time argument and it is
monotone by construction (the phase of (jw)^alpha is -90 alpha deg), so it cannot fail: the claim is judged instead on
the sampled loop the controller runs in (T = 4 ms), in the section "Verdicts over the unknowns".
"""
    regenerate = [
        (f"foanalysis bode --alpha 1.3 --band {BAND[0]:g} {BAND[1]:g} --order {DEFAULT_ORDER} --error-band {ERROR_BAND[0]:g} "
         f"{ERROR_BAND[1]:g} --omega-min {OMEGA_RANGE[0]:g} --omega-max {OMEGA_RANGE[1]:g} --points {points} "
         "--out bode.png", "Bode and error table at alpha = 1.3 (add --json for the numbers)"),
        (f"foanalysis bode --alpha 1.1,1.3,1.5,1.7,1.9 --error-band {ERROR_BAND[0]:g} {ERROR_BAND[1]:g} --out fig2.png",
         "Fig. 2 analogue (several orders; without the alpha = 2 curve, which `bode` does not draw)"),
    ]
    return Section("frequency", TITLE, md, numbers, claims, regenerate)

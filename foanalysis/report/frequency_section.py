"""Report section: the FO impedance against its approximations (Fig. 2 analogue, error atlas, eq. 8-10)."""
import numpy as np

from .build import Section, claim

TITLE = "FO impedance against its approximations (eq. 6-10, Fig. 2)"
ALPHAS = [1.1, 1.3, 1.5, 1.7, 1.9]
BAND = (1e-2, 1e3)
ERROR_BAND = (1e-1, 1e2)


def _table(comp):
    mx, rms, tol = comp.max_error(), comp.rms_error(), comp.within_tolerance()
    rows = ["| model | max mag error (dB) | max phase error (deg) | RMS mag (dB) | RMS phase (deg) | "
            f"within {comp.tol_db:g} dB / {comp.tol_deg:g} deg |", "|---|---|---|---|---|---|"]
    for name in mx:
        rng = tol[name]
        rows.append(f"| {name} | {mx[name]['mag_db']:.3g} | {mx[name]['phase_deg']:.3g} | {rms[name]['mag_db']:.3g} | "
                    f"{rms[name]['phase_deg']:.3g} | {f'{rng[0]:.3g} to {rng[1]:.3g} rad/s' if rng else 'nowhere'} |")
    return "\n".join(rows)


def build(ctx):
    from ..frequency import compare_bode, error_atlas, frequency_grid
    from ..impedance import effective_damping, effective_mass, paper_effective_mass
    from ..params import ImpedanceParams
    from ..plotting.bode import plot_bode_comparison, plot_effective_parameters, plot_error_atlas

    points = 120 if ctx.quick else 400
    omega = frequency_grid(1e-2, 1e4, points)
    default = compare_bode(ImpedanceParams(), omega, band=BAND, order=5, error_band=ERROR_BAND)
    fig_default = ctx.figure(plot_bode_comparison(default), "bode_alpha_1.3", svg=True)
    comps = [compare_bode(ImpedanceParams(alpha=a), omega, band=BAND, order=5, error_band=ERROR_BAND) for a in ALPHAS]
    fig_orders = ctx.figure(plot_bode_comparison(comps, models=("exact", "beta_mapped")), "bode_orders_fig2")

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

    # Numbers at the contact frequency scale (w = 50 rad/s, about sqrt(k_e beta / m_d) at the defaults).
    w0 = 50.0
    m50 = {a: float(effective_mass([w0], ImpedanceParams(alpha=a))[0]) for a in ALPHAS}
    b50 = {a: float(effective_damping([w0], ImpedanceParams(alpha=a))[0]) for a in ALPHAS}
    loss = {a: abs(np.tan(a * np.pi / 2)) for a in ALPHAS}
    # frequency where the FO damping terms of a = 1.1 and a = 1.9 are equal: w^0.8 = sin(0.55 pi)/sin(0.95 pi)
    w_cross = float((np.sin(0.55 * np.pi) / np.sin(0.95 * np.pi)) ** (1 / 0.8))
    beta_err = {a: c.max_error()["beta_mapped"] for a, c in zip(ALPHAS, comps)}
    worst_beta = max(beta_err.values(), key=lambda e: e["mag_db"])
    eq10_err = default.max_error()["eq10_implied"]
    y9_low = abs(default.models["beta_mapped"].response[0])
    y10_low = abs(default.models["eq10_implied"].response[0])

    numbers = {
        "band": list(BAND), "error_band": list(ERROR_BAND), "order": 5,
        "default_alpha_1.3": {"max_error": default.max_error(), "rms_error": default.rms_error(),
                              "within_tolerance": default.within_tolerance()},
        "beta_mapped_max_error_by_alpha": {str(a): e for a, e in beta_err.items()},
        "effective_mass_kg_at_50rad_s": {str(a): v for a, v in m50.items()},
        "effective_damping_Ns_per_m_at_50rad_s": {str(a): v for a, v in b50.items()},
        "loss_factor_of_fo_term": {str(a): v for a, v in loss.items()},
        "damping_crossover_rad_s_alpha_1.1_vs_1.9": w_cross,
        "eq10_over_eq9_gain_at_low_frequency": y10_low / y9_low,
        "error_atlas": atlas,
    }
    claims = [
        claim("Eq. 8: Z(jw) = m_d w^a cos(a pi/2) + b_d (jw + rho) + j m_d w^a sin(a pi/2)",
              "expansion of eq. 6", "identity, max relative difference < 1e-13 on the grid", True,
              "Euler's formula on the principal branch (j w)^a = w^a e^{j a pi/2}; tested term by term."),
        claim("Eq. 8 reading: effective mass m_d w^a sin(a pi/2), effective damping m_d w^a cos(a pi/2) + b_d (jw + rho)",
              "as printed", "mass = -m_d w^(a-2) cos(a pi/2) [kg], damping = b_d + m_d w^(a-1) sin(a pi/2) [N s/m]",
              False, "Z maps position to force, so Re Z = k - m w^2 holds inertia and Im Z = b w holds damping; the print "
              "swaps them (its 'mass' has units N/m and is 0 at a = 2, where the mass must be m_d)."),
        claim("Lowering the order lowers the inertia the FO term stores (Sec. 3.1)",
              "qualitative", f"effective mass at 50 rad/s: {m50[1.9]:.3g} kg (a=1.9) -> {m50[1.1]:.3g} kg (a=1.1)",
              m50[1.1] < m50[1.9], "Corrected effective mass -m_d w^(a-2) cos(a pi/2) falls with a at every w > 0 "
              "(figure above)."),
        claim("Lowering the order shifts the FO term towards energy dissipation (Sec. 3.1)", "qualitative",
              f"loss factor |tan(a pi/2)| of m_d (jw)^a: {loss[1.9]:.3g} (a=1.9) -> {loss[1.1]:.3g} (a=1.1); but the "
              f"absolute damping at 50 rad/s falls: {b50[1.9]:.3g} -> {b50[1.1]:.3g} N s/m", None,
              "The dissipative share of the FO term grows as a decreases; its damping b_d + m_d w^(a-1) sin(a pi/2) "
              f"grows only below about {w_cross:.3g} rad/s (a = 1.1 against 1.9), so 'more dissipation' holds in "
              "relative terms, not in absolute damping at contact frequencies."),
        claim("Eq. 9 (beta-mapped) approximates the FO impedance (Sec. 3.2)", "an approximation, no error given",
              f"max error over {ERROR_BAND[0]:g}-{ERROR_BAND[1]:g} rad/s: {beta_err[1.3]['mag_db']:.2f} dB / "
              f"{beta_err[1.3]['phase_deg']:.1f} deg at a = 1.3; worst over a in {ALPHAS}: {worst_beta['mag_db']:.2f} dB",
              None, "A fair magnitude fit (a few dB), but the phase misses the constant-phase character of s^a in "
              "the contact band; Oustaloup with N = 5 is an order of magnitude closer (table)."),
        claim("Eq. 10 is the time-domain form of eq. 9", "stated in Sec. 3.3",
              f"eq. 10 admittance / eq. 9 admittance at low frequency = {y10_low / y9_low:.3f} (= beta(1-beta)); "
              f"max error against exact {eq10_err['mag_db']:.1f} dB / {eq10_err['phase_deg']:.1f} deg", False,
              "Eq. 9 is a parallel sum of two admittances; eq. 10 is one second-order filter with mass m_d/beta and "
              "damping b_d/(beta(1-beta)): Y_10 = beta(1-beta)/((1-beta) m_d s^2 + b_d (s + rho)), not Y_9."),
    ]
    md = f"""
The exact admittance `Y = 1/(m_d s^alpha + b_d (s + rho))` (eq. 6, principal branch) against Oustaloup's filter
and the refined Oustaloup filter (band {BAND[0]:g}-{BAND[1]:g} rad/s, N = 5, i.e. 11 zero/pole pairs; refined with
b = 10, d = 9 in the published form, which leaves a mid-band gain bias of 20 r log10(d/b) dB), the paper's
beta-mapped model (eq. 9) and the filter that eq. 10 implies, at the default parameters (m_d = 1, b_d = 44, rho = 0).
Errors are over {ERROR_BAND[0]:g}-{ERROR_BAND[1]:g} rad/s.

![Bode of the exact FO admittance against every approximation at alpha = 1.3: look at the two error panels, where the eq. 10 filter departs by tens of dB and the beta-mapped model by a few dB and degrees while both Oustaloup filters stay near 0 inside the dashed band edges]({fig_default})
{ctx.svg_link(fig_default)}

{_table(default)}

![Analogue of the paper's Fig. 2: exact FO admittance (solid) and the beta-mapped model (dotted) for alpha = 1.1 to 1.9: the phase of the exact response is flat at -90 alpha deg at high frequency, the beta-mapped one is not]({fig_orders})

![Error atlas: max magnitude and phase error against alpha and N for each approximation over {ERROR_BAND[0]:g}-{ERROR_BAND[1]:g} rad/s (log colour scale); the beta-mapped model does not depend on N]({fig_atlas})

**Eq. 8 read correctly.** The impedance maps position to force, so the real part of `Z(jw)` holds stiffness and
inertia (`k - m w^2`) and the imaginary part holds damping (`b w`). The effective mass is
`-m_d w^(alpha-2) cos(alpha pi/2)` (kg) and the effective damping `b_d + m_d w^(alpha-1) sin(alpha pi/2)` (N s/m);
the paper's labels are swapped (its "effective mass" has units N/m and vanishes at alpha = 2).

![Effective mass and damping of the FO impedance against frequency for alpha = 1.1 to 1.9 (left, centre), and the quantity the paper calls effective mass (right, a stiffness): note the mass falls and the damping rises as alpha decreases]({fig_eff})
"""
    regenerate = [
        ("foanalysis bode --alpha 1.3 --band 0.01 1000 --order 5 --out bode.png", "Bode and error table at alpha = 1.3"),
        ("foanalysis bode --alpha 1.1,1.3,1.5,1.7,1.9 --out fig2.png", "Fig. 2 analogue (several orders)"),
    ]
    return Section("frequency", TITLE, md, numbers, claims, regenerate)

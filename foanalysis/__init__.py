"""foanalysis: fractional-order impedance control analysis.

The public API is re-exported lazily: ``import foanalysis`` imports none of numpy, scipy,
sympy, control or matplotlib; the first use of a name imports its module.
"""
from .lazy import lazy_exports

__version__ = "0.1.0"

# public name -> module that defines it (each module keeps an __all__)
_LAZY = {
    # errors / parameters
    "FOAnalysisError": "errors",
    "ParameterError": "errors",
    "ParseError": "errors",
    "StabilityWarning": "errors",
    "ImpedanceParams": "params",
    "ContactScenario": "params",
    "PAPER_DEFAULT": "params",
    "PAPER_SCENARIO": "params",
    # fractional operators
    "fractional_power": "fractional",
    "gl_weights": "fractional",
    "gl_derivative": "fractional",
    "oustaloup": "fractional",
    "refined_oustaloup": "fractional",
    "oustaloup_zpk": "fractional",
    "refined_oustaloup_zpk": "fractional",
    "zpk_response": "fractional",
    # impedance and frequency responses (eq. 6-10)
    "fo_impedance": "impedance",
    "fo_admittance": "impedance",
    "fo_impedance_response": "impedance",
    "fo_admittance_response": "impedance",
    "effective_mass": "impedance",
    "effective_damping": "impedance",
    "beta_mapped_admittance": "impedance",
    "eq10_admittance": "impedance",
    "io_admittance": "impedance",
    "approximate_admittance": "impedance",
    "compare_bode": "frequency",
    "error_atlas": "frequency",
    "ErrorAtlas": "frequency",
    "frequency_grid": "frequency",
    "BodeComparison": "frequency",
    "build_report": "report",
    # symbolic derivation (eq. 1-20), Routh-Hurwitz tables, closed-form sigma bounds
    "routh_table": "symbolic",
    "routh_conditions": "symbolic",
    "RouthResult": "symbolic",
    "derivation_result": "derivation",
    "derivation_markdown": "derivation",
    "derivation_steps": "derivation",
    "sigma_bound_printed": "bounds",
    "sigma_bound_derived": "bounds",
    "sigma_bound_laurent": "bounds",
    "sigma_bound_integral_law": "bounds",
    "sigma_bound_eq19_as_printed": "bounds",
    "exact_s_root_shift": "bounds",
    # contact simulation (Sec. 4.1)
    "simulate_contact": "simulation",
    "compare_controllers": "simulation",
    "CONTROLLERS": "simulation",
    "sweep_stability": "simulation",
    "fig3_scenario": "simulation",
    "fig9_scenario": "simulation",
    "kd_sweep": "simulation",
    "FuzzyScheduler": "simulation",
    # exact sampled-data stability, sigma bounds, stability regions
    "spectral_radius": "stability",
    "critical_sigma": "stability",
    "state_matrix": "stability",
    "characteristic_polynomial": "stability",
    "sigma_bounds": "regions",
    "SigmaBounds": "regions",
    "s_domain_bounds": "regions",
    "SDomainBounds": "regions",
    "stability_region": "regions",
    "StabilityRegion": "regions",
    "plot_region": "plotting.stability",
    # FO pseudo-polynomials, FO stability test, FO time responses
    "parse_fo_poly": "fopoly",
    "FOPoly": "fopoly",
    "fo_stability": "fostability",
    "FOStabilityResult": "fostability",
    "MatignonResult": "fostability",
    "ArgumentPrincipleResult": "fostability",
    "step_response": "fotime",
    "forced_response": "fotime",
    "FOTimeResponse": "fotime",
    "mittag_leffler": "mittag_leffler",
    # FO systems as objects, their margins and norms
    "FOTF": "systems",
    "fotf": "systems",
    "feedback": "systems",
    "series": "systems",
    "parallel": "systems",
    "parse_system": "systems",
    "approximate": "systems.approx",
    "Approximation": "systems.approx",
    "stability_margins": "analysis",
    "MarginsResult": "analysis",
    "hinf_norm": "analysis",
    "h2_norm": "analysis",
    "system_norms": "analysis",
    # design studies on Dask
    "Study": "studies",
    "load_study": "studies",
    "run_study": "studies",
    "summarize": "studies",
    "open_results": "studies",
    # quadruped walking on MuJoCo (Sec. 4.2)
    "run_quadruped": "quadruped.run",
    "QuadrupedResult": "quadruped.run",
    "contact_sensitivity": "quadruped.run",
    "plot_quadruped_forces": "plotting.quadruped",
    "render_quadruped_frames": "plotting.quadruped",
}

__all__ = sorted(_LAZY) + ["__version__"]


__getattr__, __dir__ = lazy_exports(globals(), _LAZY)

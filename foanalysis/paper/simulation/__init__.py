"""Time-domain contact simulator of Sec. 4.1: environments, impedance filters (IO, GL, Oustaloup,
beta-mapped, eq. 10), the fuzzy scheduler of Table 1, the batched contact loop, metrics and sweeps.

Sign convention (shared with :mod:`foanalysis.paper.bounds` and the stability analysis): ``e_f = f_e - f_d``
(measured minus desired, forces positive in compression), position command ``x_c = x_r - e``, so
``f_e = -k_e e`` under ideal tracking with the reference on the surface; eq. 11 as printed is then
a negative feedback.
"""
from ...lazy import lazy_exports

# public name -> submodule that defines it; re-exported lazily (as the root package does), so that the
# light modules (controllers: names, labels, the paper's numbers) load without numpy, e.g. for the CLI parser
_LAZY = {
    **dict.fromkeys(("compare_controllers", "fig3_scenario", "fig9_scenario", "kd_sweep", "paper_numbers",
                     "simulate_contact"), "api"),
    **dict.fromkeys(("CONTROLLER_NAMES", "CONTROLLERS", "DEFAULT_K_D", "PAPER_NUMBERS"), "controllers"),
    "FuzzyScheduler": "fuzzy",
    **dict.fromkeys(("REALISATIONS", "make_filter"), "impedance_filters"),
    **dict.fromkeys(("Approach", "ContactResult", "InnerLoop", "simulate_batch"), "loop"),
    "force_metrics": "metrics",
    **dict.fromkeys(("SweepResult", "sweep_stability"), "sweep"),
}
_SUBMODULES = ("api", "controllers", "environment", "fuzzy", "impedance_filters", "loop", "metrics", "sweep")

__all__ = [
    "simulate_contact", "compare_controllers", "fig3_scenario", "fig9_scenario", "kd_sweep", "paper_numbers",
    "CONTROLLERS", "CONTROLLER_NAMES", "DEFAULT_K_D", "PAPER_NUMBERS", "FuzzyScheduler", "REALISATIONS",
    "make_filter", "Approach", "ContactResult", "InnerLoop", "simulate_batch", "force_metrics",
    "SweepResult", "sweep_stability",
]


__getattr__, __dir__ = lazy_exports(globals(), _LAZY, _SUBMODULES)

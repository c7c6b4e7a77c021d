"""Time-domain contact simulator of Sec. 4.1: environments, impedance filters (IO, GL, Oustaloup,
beta-mapped, eq. 10), the fuzzy scheduler of Table 1, the batched contact loop, metrics and sweeps.

Sign convention (shared with :mod:`foanalysis.bounds` and the stability analysis): ``e_f = f_e - f_d``
(measured minus desired, forces positive in compression), position command ``x_c = x_r - e``, so
``f_e = -k_e e`` under ideal tracking with the reference on the surface; eq. 11 as printed is then
a negative feedback.
"""
from .api import compare_controllers, fig3_scenario, fig9_scenario, kd_sweep, paper_numbers, simulate_contact
from .controllers import CONTROLLER_NAMES, CONTROLLERS, DEFAULT_K_D, PAPER_NUMBERS
from .fuzzy import FuzzyScheduler
from .impedance_filters import REALISATIONS, make_filter
from .loop import Approach, ContactResult, InnerLoop, simulate_batch
from .metrics import force_metrics
from .sweep import SweepResult, sweep_stability

__all__ = [
    "simulate_contact", "compare_controllers", "fig3_scenario", "fig9_scenario", "kd_sweep", "paper_numbers",
    "CONTROLLERS", "CONTROLLER_NAMES", "DEFAULT_K_D", "PAPER_NUMBERS", "FuzzyScheduler", "REALISATIONS",
    "make_filter", "Approach", "ContactResult", "InnerLoop", "simulate_batch", "force_metrics",
    "SweepResult", "sweep_stability",
]

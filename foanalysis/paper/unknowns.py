"""The space of unknowns: every modelling choice the paper does not state that can change a verdict.

A verdict of the report is judged over the plausible values of each unknown its claim depends on
(:func:`foanalysis.paper.space.verdict_over_space`), never at one self-chosen setting.  This module
declares those unknowns (:data:`UNKNOWNS`), each with its plausible range, the default the toolkit
uses elsewhere, why the range is plausible and where the paper leaves it open; and, per claim key
(the ``key`` of :func:`foanalysis.paper.claims.make_claim`), which unknowns the claim is judged over
(:data:`CLAIM_UNKNOWNS`).

A declared range is a statement that a reviewer can dispute: the report prints the table
(:func:`unknowns_table`) beside the verdicts.

This module imports nothing heavy (no numpy).
"""
from dataclasses import dataclass

from ..errors import ParameterError

__all__ = ["Unknown", "UNKNOWNS", "CLAIM_UNKNOWNS", "unknowns_for", "unknowns_table", "label_of"]


@dataclass(frozen=True)
class Unknown:
    """One modelling choice the paper does not state.

    Attributes
    ----------
    name : str
        Identifier (the column of a space table).
    label : str
        In words, for region texts (``"inner-loop bandwidth"``).
    unit : str
        Unit of a numeric unknown ("" for a choice between models).
    values : tuple
        The plausible values examined, in order (numbers ascending, or labels).
    default : object
        The value the toolkit uses where it must pick one (one of ``values``).
    why : str
        Why this range is plausible (and why not wider).
    source : str
        Where the paper leaves it open (section, figure).
    """

    name: str
    label: str
    unit: str
    values: tuple
    default: object
    why: str
    source: str

    def __post_init__(self):
        if not self.values:
            raise ParameterError(f"values of unknown {self.name!r} must not be empty")
        if self.default not in self.values:
            raise ParameterError(f"default of unknown {self.name!r} must be one of {self.values}, got {self.default!r}")
        if self.ordered and list(self.values) != sorted(self.values):
            raise ParameterError(f"values of unknown {self.name!r} must be ascending, got {self.values}")

    @property
    def ordered(self):
        """True for a numeric unknown (a region along it can be an interval)."""
        return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in self.values)

    def text(self, value):
        """``value`` with its unit (``"200 rad/s"``, ``"3d"``).

        Parameters
        ----------
        value : object
            One value of the unknown.
        """
        if isinstance(value, float):
            value = f"{value:g}"
        return f"{value} {self.unit}".strip()


_NYQ = "pi/T = 785 rad/s at T = 4 ms"

UNKNOWNS = {u.name: u for u in (
    Unknown("inner_bandwidth", "inner-loop bandwidth", "rad/s", (150.0, 200.0, 300.0, 450.0, 600.0, 800.0), 600.0,
            "the inner position servo of the position-based scheme (kp = w^2, kv = 2 w, critically damped) must be "
            "several times faster than the impedance (b_d/m_d = 44 rad/s) for the outer design to mean anything, so "
            "from about 3x that (150 rad/s) up to the order of the sampling's Nyquist rate " + _NYQ,
            "Sec. 3.3 and 4.1: 'position-based impedance' with an inner position controller, no gains given"),
    Unknown("io_realisation", "IO impedance realisation", "", ("zoh", "gl"), "zoh",
            "an integer-order impedance is either discretised exactly (zero-order hold) or run through the same "
            "Grunwald-Letnikov scheme as the FO rows (the GL operator at alpha = 2, a backward difference)",
            "Sec. 4.1: the simulation method is not described"),
    Unknown("fo_realisation", "FO realisation", "", ("gl", "oustaloup", "beta_mapped", "eq10"), "gl",
            "the FO impedance is realised either by its definition (GL, eq. 1-2), by Oustaloup's filter, by the "
            "beta-mapped integer model of eq. 9 or by the filter eq. 10 implies; the paper derives its bounds for "
            "eq. 10 and its Fig. 2 for eq. 9",
            "Sec. 3.2-3.3, 4.1: the simulated realisation is not named"),
    Unknown("adaptive_law", "adaptive law", "", ("eq7", "eq11"), "eq7",
            "eq. 7 gives rho = -(sigma/b) e_f (no beta(1-beta)), eq. 11 the sampled law with the factor "
            "beta(1-beta) = 0.21 at beta = 0.3: the factor scales the effective rate by almost five",
            "Sec. 3.3: both laws are printed; Sec. 4.1 does not say which one is simulated"),
    Unknown("k_d", "k_d", "N/m", (25.0, 50.0, 100.0, 250.0, 484.0, 1000.0, 2000.0), 484.0,
            "the elastic term of IO-IC and FO-IC: from a soft spring (25 N/m, eq. 4's error 0.09 N) to a quarter "
            "of k_e (2000 N/m); 484 = b_d^2/(4 m_d) is the critically damped IO impedance",
            "Sec. 4.1: no k_d is given for the -IC controllers"),
    Unknown("steady_window", "steady-state window", "s", ("2-4", "8-10"), "8-10",
            "Fig. 8 shows 'the steady state' without a time axis; the last 2 s of a 4 s run (after the transient "
            "of Fig. 7) and of a 10 s run (five periods of the stiffness ripple) bracket the readings",
            "Fig. 8, Sec. 4.1: the window is not stated"),
    Unknown("k_high", "high stiffness of Fig. 9", "N/m", (12000.0, 20000.0, 40000.0), 20000.0,
            "Fig. 9's 'sudden increase in environmental stiffness' has no printed value; from 1.5x to 5x the "
            "mean 8000 N/m of Sec. 4.1 (beyond 5x the GL controllers leave the range the paper studies)",
            "Fig. 9, Sec. 4.1: the stiffness after the step is not printed"),
    Unknown("fig9_run", "Fig. 9 run", "", ("split", "single"), "split",
            "the paper shows one run with a step at 4 s and a rise over 6-8 s and prints neither stiffness; the "
            "toolkit's Fig. 9 runs the two events apart (each from 8000 N/m: 'split'); 'single' is the one run "
            "(environment 'fig9': the step to k_high, then the rise by the same increase again, to 2 k_high - "
            "8000 N/m), in which the rise starts while the step's oscillation may still last",
            "Fig. 9: one run, profile not printed"),
    Unknown("quadruped_model", "quadruped model", "", ("planar", "3d"), "planar",
            "the paper's robot is a quadruped with the stated masses; the toolkit ships a planar (sagittal) model "
            "and a 3d one with the same legs and masses",
            "Sec. 4.2: no model, geometry or simulator settings are given"),
    Unknown("contact_softness", "contact time constant", "s", (0.004, 0.005, 0.01, 0.02), 0.005,
            "MuJoCo's contact time constant: from 2 physics steps (the stiffest it resolves) to its default 0.02 s "
            "(a soft floor)",
            "Sec. 4.2: the ground is not described"),
    Unknown("gait_period", "trot period", "s", (0.4, 0.5, 0.6), 0.5,
            "trot cycles of small quadrupeds (MIT Mini Cheetah's legs) at walking speed",
            "Sec. 4.2: the gait timing is not given"),
    Unknown("quadruped_damping", "PD damping against FO damping", "N s/m", (50.0, 100.0), 100.0,
            "the paper's PD has kd = 100 N s/m and its FO impedance b_d = 50 N s/m; comparing at equal damping "
            "(PD kd = 50, i.e. gains x 0.5) separates the order from the damping",
            "Sec. 4.2: the two controllers are not tuned to each other"),
    Unknown("drop_height", "drop height", "m", (0.05, 0.1, 0.2), 0.1,
            "Fig. 11's robot 'descends from a specified height' that is not printed; from half to twice the "
            "toolkit's 0.1 m (0.2 m is half the leg's length: a drop, not a fall)",
            "Sec. 4.2: the height is not given"),
    Unknown("fig3_comparison", "Fig. 3 tracking comparison", "", ("orders", "io_aic"), "orders",
            "'a slight enhancement in force tracking' follows 'as the order decreases' in the text and sits beside "
            "FO against IO-AIC in the figure: the lower order against the higher (alpha = 1.1 against 1.9) or "
            "FO-AIC (alpha = 1.1) against IO-AIC",
            "Fig. 3 text, Sec. 3.2: what the enhancement is measured against is not said"),
    Unknown("defuzzification", "defuzzification", "", ("centroid", "weighted"), "centroid",
            "the text names the centre of gravity, eq. 21 prints a weighted average of the output centres: both are "
            "the paper's; judged for every claim that reads a fuzzy row (Fig. 7/8, the ranking, the ablation, the "
            "order and update-rate claims, Fig. 9; the weighted average at the GL realisation)",
            "Sec. 3.4, eq. 21"),
    Unknown("sampled_loop", "stability model", "", ("exact_eq10", "simulated_gl"), "exact_eq10",
            "the loop the paper's controller runs in is sampled at T = 4 ms: the exact sampled-data model of the "
            "eq. 10 filter (ZOH, eq. 11) and the simulated GL-operator loop with the full plant",
            "Sec. 3.1: 'more stable' is argued in continuous time, Sec. 3.3 and 4.1 sample at T = 4 ms"),
)}


def label_of(name):
    """The label of an unknown, or ``name`` itself when it is not declared.

    Parameters
    ----------
    name : str
        An unknown's name.
    """
    u = UNKNOWNS.get(name)
    return u.label if u else name


# Claim key -> the unknowns it is judged over (keys of foanalysis.report's claims).
_FIG7 = ("inner_bandwidth",)
CLAIM_UNKNOWNS = {
    "fig__7_overshoot_ranking_io_aic___fuzzy_io_aic___io_ic___fo_": ("inner_bandwidth", "io_realisation", "fo_realisation",
                                                           "adaptive_law", "k_d", "defuzzification"),
    "fig__7_overshoot_of_io_ic": _FIG7 + ("io_realisation", "k_d"),
    "fig__7_overshoot_of_io_aic": _FIG7 + ("io_realisation", "adaptive_law"),
    "fig__7_overshoot_of_fuzzy_io_aic": _FIG7 + ("io_realisation", "adaptive_law", "defuzzification"),
    "fig__7_overshoot_of_fo_ic": _FIG7 + ("fo_realisation", "k_d"),
    "fig__7_overshoot_of_fo_aic": _FIG7 + ("fo_realisation", "adaptive_law"),
    "fig__7_overshoot_of_fuzzy_fo_aic": _FIG7 + ("fo_realisation", "adaptive_law", "defuzzification"),
    "one_k_d_gives_both_the_fig__7_overshoot_and_the_fig__8_error": ("io_realisation", "inner_bandwidth", "steady_window"),
    "fig__8_steady_state_error_of_io_ic": ("k_d", "io_realisation", "steady_window"),
    "fig__8_steady_state_error_of_fo_ic": ("k_d", "fo_realisation", "steady_window"),
    "fig__8_steady_state_error_of_io_aic": ("adaptive_law", "io_realisation", "steady_window"),
    "fig__8_steady_state_error_of_fuzzy_io_aic": ("adaptive_law", "io_realisation", "steady_window", "defuzzification"),
    "fig__8_steady_state_error_of_fo_aic": ("fo_realisation", "adaptive_law", "steady_window"),
    "fig__8_steady_state_error_of_fuzzy_fo_aic": ("fo_realisation", "adaptive_law", "steady_window", "defuzzification"),
    "a_higher_update_rate_gives_a_smaller_steady_state_error__fig": ("adaptive_law", "steady_window"),
    "the_steady_accuracy_is_set_by_sigma_max__whatever_the_impeda": ("adaptive_law", "steady_window"),
    "fig__9__after_the_stiffness_step_at_4_s_fo_converges_faster_": ("k_high", "defuzzification", "fig9_run"),
    "fig__9__under_rising_stiffness__6_8_s__fuzzy_io_aic_oscillat": ("k_high", "defuzzification", "fig9_run"),
    "fig__9__io_ic_shows_only_minor_fluctuations__6_8_s__that_do_": ("k_high", "fig9_run"),
    "fo_lowers_the_overshoot_because_of_its_order__not_its_discre": ("inner_bandwidth", "adaptive_law", "defuzzification"),
    "lower_update_rates_give_lower_overshoot__fig__7__longitudina": ("inner_bandwidth", "adaptive_law", "io_realisation",
                                                                     "fo_realisation", "defuzzification"),
    "fig__3__lowering_the_order_lowers_the_contact_overshoot__fo_": ("inner_bandwidth", "adaptive_law", "fo_realisation"),
    "lowering_the_order_makes_the_contact_more_stable__sec__3_1__": ("sampled_loop",),
    "fig__3__a_lower_order_tracks_slightly_better_in_the_tracking": ("fig3_comparison", "inner_bandwidth",
                                                                     "adaptive_law", "fo_realisation",
                                                                     "io_realisation"),
    "the_sigma_bounds__eq__17_20__describe_the_fo_aic_controller_": ("inner_bandwidth", "adaptive_law",
                                                                     "fo_realisation"),
    "fig__11__under_pd_the_walking_contact_peaks_reach_about_70_n": ("quadruped_model", "contact_softness", "gait_period"),
    "fig__11__fo_impedance_keeps_all_walking_peaks_below_50_n": ("quadruped_model", "contact_softness", "gait_period"),
    "fo_impedance_lowers_the_walking_peaks_below_pd_s": ("quadruped_model", "contact_softness", "gait_period",
                                                         "quadruped_damping"),
    "neither_controller_damps_the_landing_oscillation": ("quadruped_model", "contact_softness", "drop_height",
                                                         "quadruped_damping"),
    # claims judged first in issue 27 (foanalysis.report.further_claims)
    "each_of_fo_order__adaptation_and_fuzzy_scheduling_is_needed": ("inner_bandwidth", "fo_realisation",
                                                                    "adaptive_law", "k_d", "defuzzification"),
    "fo_impedance_gives_smoother_joint_output_while_walking": ("quadruped_model", "contact_softness", "gait_period",
                                                               "quadruped_damping"),
    "a_lower_update_rate_suppresses_the_instability_only_a_little": ("k_high", "defuzzification", "fig9_run"),
}


def unknowns_for(key):
    """The :class:`Unknown` objects a claim is judged over (empty for a claim that depends on none).

    Parameters
    ----------
    key : str
        The claim's key.
    """
    return [UNKNOWNS[n] for n in CLAIM_UNKNOWNS.get(key, ())]


def unknowns_table():
    """Markdown table of every declared unknown: range, default, why, where the paper leaves it open."""
    rows = ["| unknown | plausible values | toolkit default | why this range | left open in |", "|---|---|---|---|---|"]
    for u in UNKNOWNS.values():
        vals = ", ".join(u.text(v) for v in u.values)
        rows.append(f"| {u.label} | {vals} | {u.text(u.default)} | {u.why} | {u.source} |")
    return "\n".join(rows)

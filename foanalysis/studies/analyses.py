"""The analyses a study can run: their parameters (with ranges), options, outputs, cost model and
the kernel that computes one chunk.

An analysis maps *columns* (one 1-D array per parameter, all of the chunk's length B) to one 1-D
array per output.  ``stability`` and ``contact`` make **one batched call** of an existing kernel
per chunk; ``margins``, ``system`` and ``quadruped`` have no batched kernel (FO margins are found
per system, a MuJoCo walk runs one robot) and loop over the chunk's points, as their cost models
say:

``stability``  exact sampled-data loop of eq. 10-11 (:func:`foanalysis.stability.spectral_radius`,
               :func:`foanalysis.stability.critical_sigma`) and the printed / corrected eq. 20
               bounds (:mod:`foanalysis.bounds`).  A few microseconds per point.
``contact``    the contact simulator of Sec. 4.1 (:func:`foanalysis.simulation.loop.simulate_batch`,
               per-run ``m_d, b_d, m, m_hat, c_v, F_c, k_e``) and its force metrics
               (:mod:`foanalysis.simulation.metrics`).  Milliseconds per point.
``margins``    margins, peaks and the closed-loop H2 norm of the contact open loop ``k_e Y(s)``,
               ``Y = 1/(m_d s^alpha + b_d s)`` (:func:`foanalysis.analysis.margins.stability_margins`).
               About 10-20 ms per point.
``system``     your own FO system: ``system = "{k}*exp(-{L}s)/({m}s^{a} + 1)"`` in ``[fixed]``, its
               ``{name}`` placeholders the parameters (:func:`system_analysis`); margins and peaks
               of it as an open loop, its H-infinity and H2 norms as written.  10-50 ms per point.
``quadruped``  the quadruped of Sec. 4.2 (:func:`foanalysis.quadruped.run.run_quadruped`): contact
               softness, gait period, PD gain scale or the FO impedance's parameters against the
               stance peaks, balance, tracking and falls.  About t_end / 12 s per point.

Every output is stored as float64; booleans (``stable``, ...) as 1.0 / 0.0; NaN means "not
defined for this point" (a settling time that never comes) -- not "not computed" (that is the
study's chunk record, see :mod:`.store`).
"""
import math
import re
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import ParameterError, ParseError, check_array, check_int, check_positive
from ..online import SCHEMES
from ..params import PAPER_DEFAULT as _P, PAPER_SCENARIO as _S, QUADRUPED_IMPEDANCE
from ..simulation.controllers import CONTROLLER_NAMES

__all__ = ["Param", "Output", "Analysis", "ANALYSES", "get_analysis", "register_analysis", "system_analysis",
           "system_parameters"]


@dataclass(frozen=True)
class Param:
    """A numeric parameter of an analysis: default and allowed interval.

    Attributes
    ----------
    name : str
        As written in a study description.
    default : float
        Value when the study neither fixes, sweeps nor samples it.
    lo, hi : float
        The allowed interval's ends.
    lo_open, hi_open : bool
        Open (default) or closed ends.
    doc : str
        One line for ``foanalysis study`` help and the errors.
    """

    name: str
    default: float
    lo: float
    hi: float = math.inf
    lo_open: bool = True
    hi_open: bool = True
    doc: str = ""

    def check(self, values, where):
        """Raise ParameterError naming the parameter, the first bad value and the range.

        Parameters
        ----------
        values : array_like
            Values of the parameter.
        where : str
            Where they come from, for the message (e.g. ``"[grid]"``).
        """
        try:
            return check_array(self.name, values, self.lo, self.hi, self.lo_open, self.hi_open)
        except ParameterError as exc:
            raise ParameterError(f"{exc} ({where})") from None


@dataclass(frozen=True)
class Output:
    """An output of an analysis; ``worse`` says which direction is the worst case.

    Attributes
    ----------
    name : str
        Variable name in the dataset.
    worse : {"max", "min", ""}
        Direction of the worst case ("" for none, e.g. a flag).
    doc : str
        One line of description.
    flag : bool
        A 0/1 output (summarised as a fraction).
    """

    name: str
    worse: str = "max"  # "max", "min" or "" (no worst case, e.g. a flag)
    doc: str = ""
    flag: bool = False


@dataclass(frozen=True)
class Analysis:
    """One analysis (module docstring).

    ``compute(options, columns) -> {output: ndarray (B,)}``; ``cost(options) -> (s_per_point,
    s_per_chunk, bytes_per_point)`` is the estimate checked before a study starts (a rough
    model of this machine, not a promise); ``chunk_points`` the batch size that amortises the
    kernel's fixed cost.

    Attributes
    ----------
    name : str
        The ``analysis = ...`` of a study description.
    doc : str
        One line of description.
    params : dict
        ``{name: Param}``: the numeric parameters that may be fixed, swept or sampled.
    options : dict
        ``{name: (default, check)}``: non-numeric options and their validators (or None).
    outputs : dict
        ``{name: Output}``.
    compute : callable
        The batched kernel ``compute(options, columns)``.
    cost : callable
        The cost model ``cost(options)``.
    chunk_points : int
        Default points per chunk.
    batched : bool
        The kernel takes a whole chunk at once (else one point per call).
    default_outputs : tuple of str
        Outputs kept when the study lists none (empty: all).
    specialise : callable, optional
        ``specialise(options) -> Analysis`` when the parameters depend on the options (:meth:`for_options`).
    check_values : callable, optional
        ``check_values(options, values)``, ``values = {parameter: every value it takes}``: raises
        ParameterError for a combination of parameters and options no single range can refuse.
    takes_outputs : bool
        ``compute(options, columns, outputs)`` is called with the outputs kept, so that it can skip
        the costly ones nobody asked for.
    """

    name: str
    doc: str
    params: dict
    options: dict
    outputs: dict
    compute: object
    cost: object
    chunk_points: int
    batched: bool = True
    default_outputs: tuple = field(default=())
    specialise: object = None
    check_values: object = None
    takes_outputs: bool = False

    def for_options(self, options):
        """The analysis for these options: itself, or (when its parameters depend on an option,
        as the ``system`` analysis' placeholders do) the one ``specialise(options)`` builds.

        Parameters
        ----------
        options : dict
            The study's options.

        Returns
        -------
        Analysis
        """
        return self if self.specialise is None else self.specialise(options)

    def check_option(self, name, value):
        """The checked value of option ``name`` (ParameterError listing the options when unknown).

        Parameters
        ----------
        name : str
            An option of the analysis.
        value : object
            Its value.
        """
        if name not in self.options:
            raise ParameterError(f"{name} is not an option of the {self.name} analysis; options: "
                                 f"{', '.join(self.options) or 'none'}")
        default, check = self.options[name]
        return check(value) if check else value


def _choice(name, allowed):
    def check(value):
        if value not in allowed:
            raise ParameterError(f"{name} must be one of {', '.join(map(str, allowed))}, got {value!r}")
        return value
    return check


def _positive(name, allow_none=False, integer=False):
    def check(value):
        if value is None and allow_none:
            return None
        return check_int(name, value, lo=1) if integer else check_positive(name, value)
    return check


def _flag(x):
    return np.asarray(x, dtype=float)


# --------------------------------------------------------------------------- stability
def _stability_compute(options, c):
    from ..bounds import sigma_bound_derived, sigma_bound_printed
    from ..stability import critical_sigma, spectral_radius

    beta = c["alpha"] - 1.0
    method, update = options["method"], options["update"]
    rho = np.asarray(spectral_radius(c["sigma"], beta, c["T"], c["m_d"], c["b_d"], c["k_e"],
                                     method=method, update=update), dtype=float)
    crit = np.asarray(critical_sigma(beta, c["T"], c["m_d"], c["b_d"], c["k_e"], method=method, update=update),
                      dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        margin = np.where(c["sigma"] > 0, crit / c["sigma"], np.inf)
    return {
        "spectral_radius": rho,
        "stable": _flag(rho < 1.0),
        "critical_sigma": crit,
        "sigma_margin": margin,
        "printed_bound": np.asarray(sigma_bound_printed(beta, c["T"], c["m_d"], c["b_d"]), dtype=float),
        "derived_bound": np.asarray(sigma_bound_derived(beta, c["T"], c["m_d"], c["b_d"]), dtype=float),
    }


def _stability_cost(options):
    return 6e-6, 2e-3, 2_000


_STABILITY = Analysis(
    name="stability",
    doc="exact sampled-data stability of eq. 10-11 and the sigma bounds",
    params={p.name: p for p in (
        Param("sigma", _S.sigma_max, -1e6, 1e6, lo_open=False, hi_open=False, doc="update rate of eq. 11"),
        Param("alpha", _P.alpha, 1.0, 2.0, doc="FO order, beta = alpha - 1 in (0, 1)"),
        Param("T", _S.dt, 0.0, doc="sample period, s"),
        Param("m_d", _P.m_d, 0.0, doc="desired mass"),
        Param("b_d", _P.b_d, 0.0, doc="desired damping, N s/m"),
        Param("k_e", _S.k_e, 0.0, doc="environment stiffness, N/m"),
    )},
    options={"method": ("zoh", _choice("method", ("zoh", "tustin", "backward_euler", "forward_euler"))),
             "update": ("previous", _choice("update", ("previous", "current")))},
    outputs={o.name: o for o in (
        Output("spectral_radius", "max", "max |z| of the closed loop (< 1 stable)"),
        Output("stable", "", "spectral radius < 1", flag=True),
        Output("critical_sigma", "min", "exact critical sigma (stable for 0 < sigma < it)"),
        Output("sigma_margin", "min", "critical_sigma / sigma (> 1 stable)"),
        Output("printed_bound", "", "eq. 20 as printed"),
        Output("derived_bound", "", "eq. 20 corrected"),
    )},
    compute=_stability_compute,
    cost=_stability_cost,
    chunk_points=200_000,
)


# --------------------------------------------------------------------------- contact
_CONTACT_PER_RUN = ("m_d", "b_d", "m", "m_hat", "c_v", "F_c", "k_e")
_METRICS = ("peak_N", "overshoot_N", "settling_time_s", "steady_state_error_N", "stable", "diverged",
            "contact_lost", "oscillating", "growth_rate")


def _contact_compute(options, c):
    from ..params import ContactScenario
    from ..simulation.api import run_group
    from ..simulation.loop import simulate_batch

    scenario = ContactScenario(dt=options["T"])
    groups = [run_group(options["controller"], c["sigma"], c["alpha"], c["k_d"], options["realisation"])]
    # Every per-run value is passed as a column, swept or not, so a point's result does not depend
    # on which of its parameters happened to be swept.
    res = simulate_batch(groups, scenario=scenario, environment=options["environment"], force=options["force"],
                         t_end=options["t_end"], memory=options["memory"],
                         per_run={k: c[k] for k in _CONTACT_PER_RUN})
    out = {k: np.asarray(res.metrics[k], dtype=float) for k in _METRICS}
    out["sigma_margin"] = _sigma_margin(c, options["T"])
    return out


def _sigma_margin(c, T):
    """Exact sampled-data critical sigma of eq. 10-11 at the run's mean k_e over its sigma (NaN
    where the model does not apply: alpha = 2, the IO controllers)."""
    from ..stability import critical_sigma

    ok = (c["alpha"] > 1.0) & (c["alpha"] < 2.0)
    beta = np.where(ok, c["alpha"] - 1.0, 0.5)
    crit = np.asarray(critical_sigma(beta, T, c["m_d"], c["b_d"], c["k_e"]), dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(ok, np.where(c["sigma"] > 0, crit / c["sigma"], np.inf), np.nan)


def _contact_cost(options):
    n = options["t_end"] / options["T"]
    hist = n * 2e-9 if options["realisation"] in ("gl", "lubich2", "lubich3") and options["memory"] is None else 0.0
    # python loop over time (fixed per chunk) + numpy work per point and step; traces, history
    # and weights of B runs: ~8 arrays of n float64 per point
    return n * (4e-6 + hist), n * 1.2e-3, int(64 * n) + 4096


_CONTACT = Analysis(
    name="contact",
    doc="contact simulation of Sec. 4.1 and its force metrics",
    params={p.name: p for p in (
        Param("sigma", _S.sigma_max, 0.0, lo_open=False, doc="update rate of eq. 11 (sigma_max for fuzzy)"),
        Param("alpha", _P.alpha, 1.0, 2.0, hi_open=False, doc="FO order"),
        Param("k_d", _P.k_d, 0.0, lo_open=False, doc="elastic term of the -ic controllers, N/m"),
        Param("m_d", _P.m_d, 0.0, doc="desired mass"),
        Param("b_d", _P.b_d, 0.0, doc="desired damping, N s/m"),
        Param("k_e", _S.k_e, 0.0, doc="mean environment stiffness, N/m (scales the profile)"),
        Param("m", _S.m, 0.0, doc="true robot mass, kg"),
        Param("m_hat", _S.m_hat, 0.0, doc="model mass of the inner servo, kg"),
        Param("c_v", _S.c_v, 0.0, lo_open=False, doc="viscous friction, N s/m"),
        Param("F_c", _S.F_c, 0.0, lo_open=False, doc="Coulomb friction, N"),
    )},
    options={
        "controller": ("fo-aic", _choice("controller", CONTROLLER_NAMES)),
        # "beta": the deprecated name of "beta_mapped" (accepted, with a DeprecationWarning from the simulator)
        "realisation": ("gl", _choice("realisation", ("gl", "oustaloup", "beta_mapped", "eq10", "lubich2", "lubich3",
                                                      "beta"))),
        "environment": ("paper", _choice("environment", ("paper", "step", "ramp", "constant"))),
        "force": ("step", _choice("force", ("step", "slope", "sine"))),
        "t_end": (4.0, _positive("t_end")),
        "T": (_S.dt, _positive("T")),
        "memory": (None, _positive("memory", allow_none=True, integer=True)),
    },
    outputs={o.name: o for o in (
        Output("peak_N", "max", "maximum contact force"),
        Output("overshoot_N", "max", "overshoot above f_d in the first 2 s"),
        Output("settling_time_s", "max", "2 % settling time (NaN: never)"),
        Output("steady_state_error_N", "max", "RMS force error over the last 2 s"),
        Output("stable", "", "neither diverged nor lost contact", flag=True),
        Output("diverged", "", "stopped: state left the physical range", flag=True),
        Output("contact_lost", "", "force fell to zero after contact", flag=True),
        Output("oscillating", "", "sustained oscillation in the steady window", flag=True),
        Output("growth_rate", "max", "log growth of the deviation, 1/s"),
        Output("sigma_margin", "min", "exact sampled-data critical sigma (eq. 10-11, mean k_e) / sigma"),
    )},
    compute=_contact_compute,
    cost=_contact_cost,
    chunk_points=256,
    default_outputs=("peak_N", "overshoot_N", "settling_time_s", "steady_state_error_N", "stable"),
)


# --------------------------------------------------------------------------- margins
# (output, worst direction, doc, MarginsResult attribute); flags marked below
_MARGIN_FIELDS = (
    ("stable", "", "closed loop G / (1 + G) stable (unit negative feedback)", "stable"),
    ("phase_margin_deg", "min", "phase margin, deg (inf: stable, no gain crossover)", "phase_margin_deg"),
    ("gain_margin", "min", "gain margin (inf: stable, no phase crossover)", "gain_margin"),
    ("delay_margin_s", "min", "delay margin, s (inf: stable, no gain crossover; NaN: unstable)", "delay_margin"),
    ("peak_sensitivity", "max", "Ms = max |1/(1+G)|", "peak_sensitivity"),
    ("peak_complementary_sensitivity", "max", "Mt = max |G/(1+G)|, the H-infinity norm of the closed loop",
     "peak_complementary_sensitivity"),
    ("bandwidth", "min", "closed-loop bandwidth, rad/s", "bandwidth"),
)


def _margin_outputs(extra=()):
    return {o.name: o for o in (
        *(Output(n, worse, doc, flag=(n == "stable")) for n, worse, doc, _ in _MARGIN_FIELDS), *extra)}


def _margin_numbers(L):
    """``{output: float}`` of :func:`~foanalysis.analysis.margins.stability_margins` of ``L``: a margin
    the result leaves None is inf for a stable loop (no crossover), NaN otherwise (undefined)."""
    from ..analysis.margins import stability_margins

    r = stability_margins(L)
    out = {}
    for name, _, _, attr in _MARGIN_FIELDS:
        v = getattr(r, attr)
        out[name] = math.nan if v is None else float(v)
    if r.stable:
        # a stable loop's missing margin is an infinite one (no crossover: python-control's inf),
        # not an undefined one, so the worst-case summaries see it as the best case it is
        for name in ("phase_margin_deg", "gain_margin", "delay_margin_s"):
            if math.isnan(out[name]):
                out[name] = math.inf
    return out, r


def _margins_compute(options, c, outputs=None):
    from ..analysis.norms import h2_norm
    from ..impedance import fo_admittance_system
    from ..params import ImpedanceParams

    names = [n for n, *_ in _MARGIN_FIELDS] + ["h2_closed_loop"]
    want_h2 = outputs is None or "h2_closed_loop" in outputs  # ~20 % of a point's time: only when asked
    out = {k: np.full(c["alpha"].size, np.nan) for k in names}
    # No batched kernel exists for FO margins: one system per point (see the module docstring).
    for i in range(c["alpha"].size):
        p = ImpedanceParams(m_d=float(c["m_d"][i]), b_d=float(c["b_d"][i]), alpha=float(c["alpha"][i]))
        L = float(c["k_e"][i]) * fo_admittance_system(p)
        nums, _ = _margin_numbers(L)
        if want_h2:
            nums["h2_closed_loop"] = h2_norm(L.feedback()) if nums["stable"] == 1.0 else math.inf
        else:
            nums["h2_closed_loop"] = math.nan
        for k in names:
            out[k][i] = nums[k]
    return out


_MARGINS = Analysis(
    name="margins",
    doc="margins, sensitivity peaks and closed-loop norms of the contact open loop k_e / (m_d s^alpha + b_d s)",
    params={p.name: p for p in (
        Param("alpha", _P.alpha, 0.0, 2.0, hi_open=False, doc="FO order"),
        Param("m_d", _P.m_d, 0.0, doc="desired mass"),
        Param("b_d", _P.b_d, 0.0, doc="desired damping, N s/m"),
        Param("k_e", _S.k_e, 0.0, doc="environment stiffness, N/m"),
    )},
    options={},
    outputs=_margin_outputs((Output("h2_closed_loop", "max", "H2 norm of the contact loop k_e Y / (1 + k_e Y) "
                                                          "(inf when unstable)"),)),
    compute=_margins_compute,
    # measured: ~10-20 ms per point after the first (imports); the per-chunk cost is the loop's
    cost=lambda options: (0.03, 0.01, 200_000),
    chunk_points=64,
    batched=False,
    # the outputs it had before delay_margin_s and h2_closed_loop: a stored study that lists none
    # keeps its fingerprint, so it resumes
    default_outputs=("stable", "phase_margin_deg", "gain_margin", "peak_sensitivity",
                     "peak_complementary_sensitivity", "bandwidth"),
    takes_outputs=True,
)


# --------------------------------------------------------------------------- your own FO system
_PLACEHOLDER = re.compile(r"\{([A-Za-z_][A-Za-z0-9_]*)\}")
# names a placeholder may not take: the dataset's own dimensions and variables, the option itself
_RESERVED = frozenset({"sample", "chunk", "chunk_done", "system", "hinf_norm", "h2_norm", "invalid"}
                      | {n for n, *_ in _MARGIN_FIELDS})


def _check_system(value):
    """The ``system`` option: a template in the grammar of :mod:`foanalysis.systems.parse` with
    ``{name}`` placeholders; parsed once with every placeholder set to 1 to report a syntax error
    before any work starts."""
    from ..systems.parse import parse_system

    if value is None:
        raise ParameterError("the system analysis needs system = \"...\" in [fixed], a template such as "
                             "\"{k}/({m}s^{a} + {b}s)\" whose {name} placeholders are the parameters")
    if not isinstance(value, str) or not value.strip():
        raise ParameterError(f"system must be a non-empty string such as \"{{k}}/({{m}}s^{{a}} + {{b}}s)\", "
                             f"got {value!r}")
    names = system_parameters(value)
    if not names:
        raise ParameterError(f"system {value!r} has no {{name}} placeholder: nothing to sweep "
                             "(use 'foanalysis margins' for one system)")
    taken = sorted(set(names) & _RESERVED)
    if taken:
        raise ParameterError(f"system placeholder {{{taken[0]}}} is a name the study's dataset uses; rename it "
                             f"(reserved: {', '.join(sorted(_RESERVED))})")
    # syntax only: a template legal at some values (1/(s^{a} - s) is not at a = 1) is not refused
    # here; a point where it is not legal is flagged invalid when it runs
    errors = []
    for trial in (1.0, 0.5, 1.7):
        try:
            parse_system(_fill(value, {n: trial for n in names}))
            return value
        except (ParameterError, ParseError) as exc:
            errors.append(exc)
    raise ParameterError(f"system template {value!r} with every placeholder = 1: {errors[0]}") from None


def system_parameters(template):
    """The placeholder names of a system template, in order of first appearance.

    Parameters
    ----------
    template : str
        E.g. ``"{k}*exp(-{L}s)/({m}s^{a} + 1)"``.

    Returns
    -------
    list of str

    Examples
    --------
    >>> system_parameters("{k}*exp(-{L}s)/({m}s^{a} + {k})")
    ['k', 'L', 'm', 'a']
    """
    return list(dict.fromkeys(_PLACEHOLDER.findall(template)))


def _fill(template, values):
    # every value in parentheses: a negative coefficient or order stays one atom of the grammar
    return _PLACEHOLDER.sub(lambda m: f"({float(values[m.group(1)])!r})", template)


def system_analysis(template):
    """The ``system`` analysis for one template: margins, peaks and norms of your own FO system.

    The parameters are the template's placeholders (any real value; the grammar and the system
    decide what is legal, and a point whose system is not legal gets NaN outputs and a count in
    ``invalid``); the outputs are those of the ``margins`` analysis for the system as an open loop
    under unit negative feedback, and the H-infinity and H2 norms of the system as written.

    Parameters
    ----------
    template : str
        The system with ``{name}`` placeholders (:func:`system_parameters`).

    Returns
    -------
    Analysis
        The ``system`` analysis with one parameter per placeholder.
    """
    _check_system(template)
    params = {n: Param(n, math.nan, -math.inf, math.inf, doc=f"placeholder {{{n}}} of the system")
              for n in system_parameters(template)}
    return replace(_SYSTEM, params=params, specialise=None)


def _system_compute(options, c):
    from ..systems.parse import parse_system

    template = options["system"]
    names = system_parameters(template)
    n = next(iter(c.values())).size
    keys = [k for k, *_ in _MARGIN_FIELDS] + ["hinf_norm", "h2_norm", "invalid"]
    out = {k: np.full(n, np.nan) for k in keys}
    out["invalid"][:] = 0.0
    for i in range(n):  # one system per point: no batched kernel for arbitrary FO systems
        try:
            G = parse_system(_fill(template, {k: c[k][i] for k in names}))
            nums, r = _margin_numbers(G)
        except (ParameterError, ArithmeticError, ValueError):  # a zero divisor, a negative delay, an overflow
            out["invalid"][i] = 1.0
            continue
        nums["hinf_norm"], nums["h2_norm"] = float(r.hinf_norm), float(r.h2_norm)
        for k in keys[:-1]:
            out[k][i] = nums[k]
    return out



_SYSTEM = Analysis(
    name="system",
    doc="margins, sensitivity peaks and norms of your own FO system, a template with {name} placeholders",
    params={},
    options={"system": (None, _check_system)},
    outputs=_margin_outputs((
        Output("hinf_norm", "max", "H-infinity norm of the system as written (inf: unstable or improper)"),
        Output("h2_norm", "max", "H2 norm of the system as written (inf: unstable or too little roll-off)"),
        Output("invalid", "", "the template gave no legal system at this point (all outputs NaN)", flag=True),
    )),
    compute=_system_compute,
    cost=lambda options: (0.05, 0.01, 200_000),
    chunk_points=32,
    batched=False,
    specialise=lambda options: system_analysis(options.get("system")),
)


# --------------------------------------------------------------------------- quadruped
# (output, worst direction, doc, flag): the walk metrics of foanalysis.quadruped.run
_QUADRUPED_FIELDS = (
    ("mean_stance_peak", "max", "mean of the stance force peaks while trotting, N (Sec. 4.2: 'below 50')", False),
    ("peak_force", "max", "largest foot force while trotting, N", False),
    ("landing_peak_N", "max", "largest foot force of the drop, N", False),
    ("weight_balance", "", "mean vertical contact force / weight while trotting (1 = carried)", False),
    ("contacts_per_stance", "max", "mean contact episodes per stance (1 = no bounce)", False),
    ("tracking_rms", "max", "free-air foot tracking RMS, m", False),
    ("walk_distance_m", "min", "distance walked, m", False),
    ("pitch_max_abs_rad", "max", "largest |pitch| while trotting, rad", False),
    ("fell", "", "the robot fell (trunk height or attitude out of range)", True),
    ("trunk_contact", "", "the trunk touched the ground", True),
)


def _quadruped_compute(options, c):
    from ..quadruped.controllers import PD_KD, PD_KP
    from ..quadruped.gait import TrotGait
    from ..quadruped.run import DEFAULT_SOLREF, run_quadruped

    n = c["period"].size
    out = {k: np.full(n, np.nan) for k, *_ in _QUADRUPED_FIELDS}
    fo = options["controller"] == "fo"
    for i in range(n):  # one MuJoCo walk per point: a walk has no batched form
        kw = {"solref": (float(c["solref_timeconst"][i]), DEFAULT_SOLREF[1]),
              "gait": TrotGait(period=float(c["period"][i])),
              "drop_height": float(c["drop_height"][i])}
        if fo:
            kw["fo_params"] = {k: float(c[k][i]) for k in ("alpha", "m_d", "b_d", "k_d")}
        else:
            scale = float(c["pd_gain_scale"][i])
            kw["pd_gains"] = (PD_KP * scale, PD_KD * scale)
        m = run_quadruped(options["controller"], t_end=options["t_end"], model=options["model"],
                          fo_scheme=options["fo_scheme"], **kw).metrics
        for k, *_ in _QUADRUPED_FIELDS:
            v = m.get(k)
            out[k][i] = np.nan if v is None else float(v)
    return out


def _quadruped_cost(options):
    # measured: a planar walk runs at ~13-19x real time, the 3d one at ~9-10x (benchmarks/bench_quadruped.py)
    rtf = 9.0 if options["model"] == "3d" else 12.0
    return options["t_end"] / rtf, 0.05, 400_000


def _t_end_walk(value):
    from ..errors import check_range

    return check_range("t_end", value, 2.0, 60.0, lo_open=False, hi_open=False,
                       why="s: the drop, 1 s of settling and at least one trot cycle")


# the parameters each controller reads: a study that sweeps one the controller ignores is refused
_QUADRUPED_COMMON = ("solref_timeconst", "period", "drop_height")
_QUADRUPED_OWN = {"pd": ("pd_gain_scale",), "fo": ("alpha", "m_d", "b_d", "k_d")}


def _quadruped_for(options):
    keep = _QUADRUPED_COMMON + _QUADRUPED_OWN[options["controller"]]
    return replace(_QUADRUPED, params={n: p for n, p in _QUADRUPED.params.items() if n in keep}, specialise=None)


def _quadruped_check(options, values):
    # the trot is at full stride from t_walk + one ramp cycle = 1 + period; the walk metrics need
    # at least one full cycle after that
    period = float(np.max(values["period"]))
    need = 1.0 + 2.0 * period
    if options["t_end"] < need:
        raise ParameterError(f"t_end must be at least 1 + 2 period = {need:g} s for period = {period:g} s "
                             f"(the ramp to full stride and one full trot cycle), got {options['t_end']:g}")


_QUADRUPED = Analysis(
    name="quadruped",
    doc="the quadruped of Sec. 4.2 on MuJoCo (drop, settle, trot): contact peaks, balance, tracking, falls",
    params={p.name: p for p in (
        Param("solref_timeconst", 0.005, 0.002, 1.0, lo_open=False, hi_open=False,
              doc="MuJoCo contact time constant, s (>= 2 physics steps)"),
        Param("period", 0.5, 0.2, 5.0, lo_open=False, hi_open=False, doc="trot period, s"),
        Param("drop_height", 0.1, 0.0, 0.5, lo_open=False, hi_open=False, doc="gap at release, m"),
        Param("pd_gain_scale", 1.0, 0.0, doc="both PD gains scaled (controller = pd)"),
        Param("alpha", QUADRUPED_IMPEDANCE.alpha, 1.0, 2.0, hi_open=False, doc="FO order (controller = fo)"),
        Param("m_d", QUADRUPED_IMPEDANCE.m_d, 0.0, doc="desired mass (controller = fo)"),
        Param("b_d", QUADRUPED_IMPEDANCE.b_d, 0.0, lo_open=False, doc="desired damping, N s/m (controller = fo)"),
        Param("k_d", QUADRUPED_IMPEDANCE.k_d, 0.0, lo_open=False, doc="desired stiffness, N/m (controller = fo)"),
    )},
    options={"controller": ("fo", _choice("controller", ("pd", "fo"))),
             "model": ("planar", _choice("model", ("planar", "3d"))),
             "t_end": (3.0, _t_end_walk),
             "fo_scheme": ("gl", _choice("fo_scheme", tuple(SCHEMES)))},
    outputs={o.name: o for o in (Output(n, worse, doc, flag=flag) for n, worse, doc, flag in _QUADRUPED_FIELDS)},
    compute=_quadruped_compute,
    cost=_quadruped_cost,
    chunk_points=4,
    batched=False,
    default_outputs=("mean_stance_peak", "peak_force", "weight_balance", "tracking_rms", "fell"),
    specialise=_quadruped_for,
    check_values=_quadruped_check,
)

ANALYSES = {a.name: a for a in (_STABILITY, _CONTACT, _MARGINS, _SYSTEM, _QUADRUPED)}


def get_analysis(name):
    """The :class:`Analysis` called ``name``; ParameterError listing the known ones otherwise.

    Parameters
    ----------
    name : str
        ``"stability"``, ``"contact"``, ``"margins"``, ``"system"``, ``"quadruped"`` or a registered one.
    """
    if name not in ANALYSES:
        raise ParameterError(f"analysis must be one of {', '.join(ANALYSES)}, got {name!r}")
    return ANALYSES[name]


def register_analysis(analysis):
    """Add (or replace) an analysis; returns it.  Workers of a distributed cluster must import
    the module that registers it (built-ins are always there).

    Parameters
    ----------
    analysis : Analysis
        The analysis, registered under its ``name``.
    """
    ANALYSES[analysis.name] = analysis
    return analysis

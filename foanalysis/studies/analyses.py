"""The analyses a study can run: their parameters (with ranges), options, outputs, cost model and
the kernel that computes one chunk; the registry that names them.

An analysis maps *columns* (one 1-D array per parameter, all of the chunk's length B) to one 1-D
array per output.  A batched one (``stability``, ``contact``) makes **one call** of an existing
kernel per chunk; the others (``margins``, ``system``, ``quadruped``) have no batched kernel (FO
margins are found per system, a MuJoCo walk runs one robot) and loop over the chunk's points, as
their cost models say.

The engine itself holds one analysis, ``system`` (your own FO system, below).  The others come from
packages that register theirs with :func:`register_analysis` when imported; the engine imports each
module named by a ``foanalysis.analyses`` entry point before it looks a name up.  The paper's
(:mod:`foanalysis.paper.studies`) are registered that way:

``stability``  exact sampled-data loop of eq. 10-11 (:func:`foanalysis.paper.sampled_data.spectral_radius`,
               :func:`foanalysis.paper.sampled_data.critical_sigma`) and the printed / corrected eq. 20
               bounds (:mod:`foanalysis.paper.bounds`).  A few microseconds per point.
``contact``    the contact simulator of Sec. 4.1 (:func:`foanalysis.paper.simulation.loop.simulate_batch`,
               per-run ``m_d, b_d, m, m_hat, c_v, F_c, k_e``) and its force metrics
               (:mod:`foanalysis.paper.simulation.metrics`).  Milliseconds per point.
``margins``    margins, peaks and the closed-loop H2 norm of the contact open loop ``k_e Y(s)``,
               ``Y = 1/(m_d s^alpha + b_d s)`` (:func:`foanalysis.analysis.margins.stability_margins`).
               About 10-20 ms per point.
``system``     your own FO system: ``system = "{k}*exp(-{L}s)/({m}s^{a} + 1)"`` in ``[fixed]``, its
               ``{name}`` placeholders the parameters (:func:`system_analysis`); margins and peaks
               of it as an open loop, its H-infinity and H2 norms as written.  10-50 ms per point.
``quadruped``  the quadruped of Sec. 4.2 (:func:`foanalysis.paper.quadruped.run.run_quadruped`): contact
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

__all__ = ["Param", "Output", "Analysis", "ANALYSES", "get_analysis", "register_analysis", "system_analysis",
           "system_parameters", "analysis_names", "load_registered", "choice", "positive", "as_flag", "MARGIN_FIELDS",
           "margin_outputs", "margin_numbers", "ENTRY_POINT_GROUP"]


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


def choice(name, allowed):
    """A :class:`Param` check accepting only the listed values.

    Parameters
    ----------
    name : str
        The parameter's name, used in the error message.
    allowed : sequence
        The allowed values.
    """
    def check(value):
        if value not in allowed:
            raise ParameterError(f"{name} must be one of {', '.join(map(str, allowed))}, got {value!r}")
        return value
    return check


def positive(name, allow_none=False, integer=False):
    """A :class:`Param` check accepting a positive number (or integer >= 1).

    Parameters
    ----------
    name : str
        The parameter's name, used in the error message.
    allow_none : bool
        Also accept None (an option left unset).
    integer : bool
        Require an integer >= 1.
    """
    def check(value):
        if value is None and allow_none:
            return None
        return check_int(name, value, lo=1) if integer else check_positive(name, value)
    return check


def as_flag(x):
    """A boolean output as floats (1.0 / 0.0), the store's one dtype for outputs.

    Parameters
    ----------
    x : array_like of bool
        The flags.
    """
    return np.asarray(x, dtype=float)


# --------------------------------------------------------------------------- margins
# (output, worst direction, doc, MarginsResult attribute); flags marked below
MARGIN_FIELDS = (
    ("stable", "", "closed loop G / (1 + G) stable (unit negative feedback)", "stable"),
    ("phase_margin_deg", "min", "phase margin, deg (inf: stable, no gain crossover)", "phase_margin_deg"),
    ("gain_margin", "min", "gain margin (inf: stable, no phase crossover)", "gain_margin"),
    ("delay_margin_s", "min", "delay margin, s (inf: stable, no gain crossover; NaN: unstable)", "delay_margin"),
    ("peak_sensitivity", "max", "Ms = max |1/(1+G)|", "peak_sensitivity"),
    ("peak_complementary_sensitivity", "max", "Mt = max |G/(1+G)|, the H-infinity norm of the closed loop",
     "peak_complementary_sensitivity"),
    ("bandwidth", "min", "closed-loop bandwidth, rad/s", "bandwidth"),
)


def margin_outputs(extra=()):
    """``{name: Output}`` of the margins of :data:`MARGIN_FIELDS`, then ``extra``.

    Parameters
    ----------
    extra : sequence of Output
        Further outputs of an analysis that reports margins.
    """
    return {o.name: o for o in (
        *(Output(n, worse, doc, flag=(n == "stable")) for n, worse, doc, _ in MARGIN_FIELDS), *extra)}


def margin_numbers(L):
    """``{output: float}`` of :func:`~foanalysis.analysis.margins.stability_margins` of ``L``.

    A margin the result leaves None is inf for a stable loop (no crossover), NaN otherwise
    (undefined).

    Parameters
    ----------
    L : FOTF
        The loop transfer function (unit negative feedback).
    """
    from ..analysis.margins import stability_margins

    r = stability_margins(L)
    out = {}
    for name, _, _, attr in MARGIN_FIELDS:
        v = getattr(r, attr)
        out[name] = math.nan if v is None else float(v)
    if r.stable:
        # a stable loop's missing margin is an infinite one (no crossover: python-control's inf),
        # not an undefined one, so the worst-case summaries see it as the best case it is
        for name in ("phase_margin_deg", "gain_margin", "delay_margin_s"):
            if math.isnan(out[name]):
                out[name] = math.inf
    return out, r


# --------------------------------------------------------------------------- your own FO system
_PLACEHOLDER = re.compile(r"\{([A-Za-z_][A-Za-z0-9_]*)\}")
# names a placeholder may not take: the dataset's own dimensions and variables, the option itself
_RESERVED = frozenset({"sample", "chunk", "chunk_done", "system", "hinf_norm", "h2_norm", "invalid"}
                      | {n for n, *_ in MARGIN_FIELDS})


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
    keys = [k for k, *_ in MARGIN_FIELDS] + ["hinf_norm", "h2_norm", "invalid"]
    out = {k: np.full(n, np.nan) for k in keys}
    out["invalid"][:] = 0.0
    for i in range(n):  # one system per point: no batched kernel for arbitrary FO systems
        try:
            G = parse_system(_fill(template, {k: c[k][i] for k in names}))
            nums, r = margin_numbers(G)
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
    outputs=margin_outputs((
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


# name -> Analysis; the engine's own, then the registered ones (see load_registered)
ANALYSES = {_SYSTEM.name: _SYSTEM}
ENTRY_POINT_GROUP = "foanalysis.analyses"
_LOADED = []  # the entry-point modules imported so far (filled once)


def load_registered():
    """Import every module named by a ``foanalysis.analyses`` entry point (once), so that their
    :func:`register_analysis` calls have run; returns :data:`ANALYSES`.

    A module that fails to import is reported as a RuntimeWarning and skipped: one broken plug-in
    does not take the engine's other analyses with it.
    """
    if not _LOADED:
        import importlib
        import warnings
        from importlib.metadata import entry_points

        _LOADED.append(True)
        for ep in sorted(entry_points(group=ENTRY_POINT_GROUP), key=lambda e: e.name):
            try:
                importlib.import_module(ep.value.split(":")[0])
            except ImportError as exc:
                warnings.warn(f"analyses of entry point {ep.name!r} ({ep.value}) not loaded: {exc}", RuntimeWarning,
                              stacklevel=2)
    return ANALYSES


# the engine's own and the paper's analyses first, in this order; any other by name after them
_FIRST = ("system", "stability", "contact", "margins", "quadruped")


def analysis_names():
    """The names of every analysis, registered ones included (tuple of str).

    The built-in ones come first in a fixed order (``system``, ``stability``, ``contact``,
    ``margins``, ``quadruped``), the others after them by name: the list, and the error message
    that shows it, do not depend on which module happened to register first.
    """
    names = load_registered()
    return tuple(sorted(names, key=lambda n: (_FIRST.index(n) if n in _FIRST else len(_FIRST), n)))


def get_analysis(name):
    """The :class:`Analysis` called ``name``; ParameterError listing the known ones otherwise.

    Parameters
    ----------
    name : str
        ``"system"``, one of the paper's (``"stability"``, ``"contact"``, ``"margins"``,
        ``"quadruped"``) or another registered one.
    """
    if name not in ANALYSES:
        load_registered()
    if name not in ANALYSES:
        raise ParameterError(f"analysis must be one of {', '.join(analysis_names())}, got {name!r}")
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

"""The paper's printed numbers, the tolerance each is judged with (and why), and the verdict functions.

Every verdict of ``foanalysis report`` comes from this module.  A verdict is one of
:data:`VERDICTS`:

* ``"holds"``: the measurement is inside the tolerance of the printed value (or the stated
  qualitative relation holds for every case examined);
* ``"does not hold"``: outside it (or the relation fails in every case);
* ``"partly"``: a claim with several parts or cases, some of which hold;
* ``"inconclusive"``: the outcome flips with something the paper does not state (``k_d`` of the
  -IC controllers, the realisation of the FO filter, the adaptive law, the contact model); the
  claim then carries a ``condition`` naming where it would hold (for example
  ``"consistent for k_d in [43, 100] N/m"``) and the sweep that shows it is in the report.

Claims are of two kinds (:data:`KINDS`): ``"paper"`` (a statement the paper makes) and
``"toolkit"`` (a check of our own models, e.g. that simulated runs lose stability where the exact
analysis says); the report counts them separately.

Tolerances follow from how precisely the paper states a number (its rounding and, for values read
off a figure, how precisely a plotted line can be read); each :class:`PrintedValue` says why.

This module imports nothing heavy (no numpy), so ``import foanalysis`` stays fast.
"""
import math
from dataclasses import dataclass

from ..errors import ParameterError
from .params import PAPER_SCENARIO

__all__ = [
    "VERDICTS", "KINDS", "HOLDS", "PrintedValue", "PRINTED", "FIG7_OVERSHOOT_N", "FIG7_RANKING", "FIG7_WINDOW_S",
    "FIG8_WINDOW_S", "FIG3_CONTACT_S", "FIG3_TRACKING_S", "FIG9_STEP_S", "FIG9_SETTLE_UNTIL_S", "FIG9_RAMP_S",
    "FIG9_SETTLE_BAND_N", "FIG9_DWELL_S", "FIG9_MINOR_P2P_N", "FIG9_RESIDUAL_P2P_N", "SIGMA_RANGE", "F_D_N",
    "TEXT_ERRATA", "OVERSHOOT_NOISE_N", "OVERSHOOT_RISE_N", "STEADY_NOISE_N", "SLIGHT_GAIN", "BOUND_REL_TOL",
    "LANDING_SAME_PEAK_REL", "LANDING_SETTLE_S", "verdict_bound_accuracy", "verdict_band_coverage", "verdict_slight_gain", "make_claim", "verdict_value", "verdict_all", "verdict_fraction", "verdict_over_conditions",
    "verdict_param_interval", "verdict_ranking", "verdict_monotonic", "count_verdicts", "CATEGORIES", "count_by_category", "QUICK_UNREACHED", "eq4_steady_error",
    "eq4_k_d_for_error", "fig11_pd_peak_verdict", "fig11_fo_peak_verdict", "fmt",
]

VERDICTS = ("holds", "partly", "does not hold", "inconclusive")
KINDS = ("paper", "toolkit")
# A claim of the paper is either a printing error to check (a typo, an erratum of an equation: is the print
# right?) or a substantive result (does the method do what the paper says?); the headline counts them apart.
CATEGORIES = ("result", "erratum")
# Claims whose verdict --quick cannot reach with its shorter runs (claim key -> why); the quick report marks
# them and keeps the full report's reading out of its counts' promise (issue 27 item 7).  Found by comparing
# the verdicts of `foanalysis report --quick` with the committed full report (tests/report/test_report.py).
QUICK_UNREACHED = {}
# numbers.json keeps its boolean "holds" key: True / False, None for partly and inconclusive
HOLDS = {"holds": True, "does not hold": False, "partly": None, "inconclusive": None}


@dataclass(frozen=True)
class PrintedValue:
    """A number the paper prints, with the tolerance it is judged with.

    Attributes
    ----------
    key : str
    source : str
        Where it is printed (figure, section, equation).
    value : float or (float, float)
        The printed value, or the printed range ``(lo, hi)``.
    unit : str
    tol : float
        Absolute tolerance added on both sides of the value (or range).
    reason : str
        Why this tolerance: the paper's rounding and reading precision.
    """

    key: str
    source: str
    value: object
    unit: str
    tol: float
    reason: str

    @property
    def interval(self):
        """The accepted interval ``(lo, hi)``: the printed value or range widened by ``tol``."""
        lo, hi = (self.value, self.value) if not isinstance(self.value, tuple) else self.value
        return (lo - self.tol, hi + self.tol)

    def accepts(self, measured):
        """True when ``measured`` lies in :attr:`interval` (False for NaN or None).

        Parameters
        ----------
        measured : float
            Our number, in the printed value's unit.
        """
        if measured is None or not math.isfinite(float(measured)):
            return False
        lo, hi = self.interval
        return lo <= float(measured) <= hi

    @property
    def printed(self):
        """The printed value as text (``"~30 N"``, ``"0.2-0.3 N"``)."""
        if isinstance(self.value, tuple):
            return f"{self.value[0]:g}-{self.value[1]:g} {self.unit}"
        return f"~{self.value:g} {self.unit}"

    @property
    def tolerance_text(self):
        lo, hi = self.interval
        return f"accepted {fmt(max(lo, 0.0))}-{fmt(hi)} {self.unit}: {self.reason}"


# ---------------------------------------------------------------------- reading precision
_ROUND5 = ("the text rounds overshoots of 10 N and more to multiples of 5 N (half a step: 2.5 N), and a line "
           "read off a figure with a 0-60 N axis is good to about 0.5 N")
_ROUND1 = ("the text gives the small overshoots to the nearest 1 N (half a step: 0.5 N), and a line read off "
           "the figure is good to about 0.5 N")

F_D_N = PAPER_SCENARIO.F_d  # Sec. 4.1: desired force step, 30 N
SIGMA_RANGE = (PAPER_SCENARIO.sigma_min, PAPER_SCENARIO.sigma_max)  # Sec. 4.1: 0 <= sigma <= 0.05

FIG7_OVERSHOOT_N = {
    "io-aic": PrintedValue("fig7_io-aic", "Fig. 7, Sec. 4.1", 30.0, "N", 3.0, _ROUND5),
    "fuzzy-io-aic": PrintedValue("fig7_fuzzy-io-aic", "Fig. 7, Sec. 4.1", 15.0, "N", 3.0, _ROUND5),
    "io-ic": PrintedValue("fig7_io-ic", "Fig. 7, Sec. 4.1", 15.0, "N", 3.0, _ROUND5),
    "fo-aic": PrintedValue("fig7_fo-aic", "Fig. 7, Sec. 4.1", 10.0, "N", 3.0, _ROUND5),
    "fuzzy-fo-aic": PrintedValue("fig7_fuzzy-fo-aic", "Fig. 7, Sec. 4.1", 2.0, "N", 1.0, _ROUND1),
    "fo-ic": PrintedValue("fig7_fo-ic", "Fig. 7, Sec. 4.1", 2.0, "N", 1.0, _ROUND1),
}
# "Fuzzy-IO-AIC (15 N), IO-IC (15 N), FO-AIC (10 N), Fuzzy-FO-AIC (2 N), and FO-IC (2 N)": groups of ties
FIG7_RANKING = (("io-aic",), ("fuzzy-io-aic", "io-ic"), ("fo-aic",), ("fuzzy-fo-aic", "fo-ic"))

FIG8_IC = PrintedValue("fig8_ic", "Fig. 8, Sec. 4.1", (0.2, 0.3), "N", 0.05,
                       "a printed range with one decimal: half a step of its last digit (0.05 N) on each side")
FIG8_AIC = PrintedValue("fig8_aic", "Fig. 8, Sec. 4.1", 0.04, "N", 0.005,
                        "'approximately 0.04 N' has one significant digit: the values that round to it. The paper "
                        "does not say whether it means an RMS or a peak error, so either of ours may match")
FIG11_PD = PrintedValue("fig11_pd", "Fig. 11, Sec. 4.2", 70.0, "N", 5.0,
                        "'approximately 70 N' is rounded to tens of newtons (half a step: 5 N)")
FIG11_FO_LIMIT_N = 50.0  # "all peak forces remain below 50 N": a bound, judged without tolerance

PRINTED = {pv.key: pv for pv in (*FIG7_OVERSHOOT_N.values(), FIG8_IC, FIG8_AIC, FIG11_PD)}

# Windows of the figures (s): where each claim is measured.
FIG7_WINDOW_S = (0.0, 1.5)  # contact transient shown in the Fig. 7 analogue
FIG8_WINDOW_S = (8.0, 10.0)  # steady state: the last 2 s of a 10 s run
FIG3_CONTACT_S = (0.0, 1.0)  # "0 to 1 second represent the initial contact phase"
FIG3_TRACKING_S = (1.0, 5.0)  # "from 1 to 5 seconds corresponds to the tracking phase"
FIG9_STEP_S = 4.0  # "At t = 4 seconds, a sudden increase in environmental stiffness"
FIG9_SETTLE_UNTIL_S = 6.0
FIG9_RAMP_S = (6.0, 8.0)  # "During the interval from t = 6 to 8 seconds"
FIG9_SETTLE_BAND_N = 0.05 * F_D_N  # settled: within 5 % of F_d ...
FIG9_DWELL_S = 0.2  # ... for at least 0.2 s
# "the IO-IC exhibited only minor fluctuations that did not entirely dissipate": the paper gives no
# number; we read "minor" as a peak-to-peak force below 10 % of F_d (the scale of Fig. 9's axis is
# tens of newtons), and "did not dissipate" as a peak-to-peak above 0.2 N over the last 0.5 s.
FIG9_MINOR_P2P_N = 0.1 * F_D_N
FIG9_RESIDUAL_P2P_N = 0.2


# Readings of qualitative words (the paper gives no number; each is our reading, stated in the report).
OVERSHOOT_NOISE_N = 0.05  # "lower sigma, lower overshoot": a fall of less than this is numerical noise ...
OVERSHOOT_RISE_N = 0.5  # ... and the rise over the range must exceed the line-reading precision of Fig. 7
STEADY_NOISE_N = 1e-4  # "higher rate, better accuracy": steady errors equal to within this count as not growing
SLIGHT_GAIN = (0.01, 0.5)  # "a slight enhancement ... not substantial": a relative gain of 1 % to 50 %
BOUND_REL_TOL = 0.10  # an approximate stability bound "gives the limit" within 10 % of the exact one
LANDING_SAME_PEAK_REL = 0.10  # "neither reduces" the landing peak: the two peaks within 10 % of each other
LANDING_SETTLE_S = 1.0  # "not damped": not settled within the 1 s between landing and walking


def verdict_bound_accuracy(approx, exact, rel_tol=BOUND_REL_TOL):
    """An approximate sigma bound against the exact one: ``"holds"`` within ``rel_tol`` and on the safe side
    (not above it), ``"partly"`` within ``rel_tol`` above it (optimistic), ``"does not hold"`` farther off.

    Parameters
    ----------
    approx : float
        The approximate bound.
    exact : float
        The exact bound.
    rel_tol : float
        Relative tolerance of a match.
    """
    rel = approx / exact - 1.0
    # compared to 12 decimals: the quotient carries float noise (1.1 / 1.0 - 1 = 0.10000000000000009), and a
    # bound exactly 10 % off is within 10 %
    if round(abs(rel), 12) > rel_tol:
        return "does not hold"
    return "holds" if rel <= 0 else "partly"


def verdict_band_coverage(ok_range, band):
    """An approximation judged over a frequency band: ``"holds"`` when the range ``(lo, hi)`` where it is
    within tolerance covers ``band``, ``"partly"`` when it overlaps it, ``"does not hold"`` when it misses it
    (or is None: nowhere within tolerance).

    Parameters
    ----------
    ok_range : (float, float) or None
        Where the approximation is within tolerance, rad/s.
    band : (float, float)
        The band it should cover, rad/s.
    """
    if not ok_range or ok_range[1] < band[0] or ok_range[0] > band[1]:
        return "does not hold"
    return "holds" if ok_range[0] <= band[0] and ok_range[1] >= band[1] else "partly"


def verdict_slight_gain(gains, band=SLIGHT_GAIN):
    """``"holds"`` when every relative gain lies in ``band`` (slight but present), else ``"does not hold"``.

    Parameters
    ----------
    gains : sequence of float
        Relative improvements measured.
    band : (float, float)
        What counts as "slight".
    """
    return "holds" if all(band[0] <= g <= band[1] for g in gains) else "does not hold"


# ---------------------------------------------------------------------- errata outside the chain
TEXT_ERRATA = [
    {"equation": "1", "printed": "a is the window length",
     "correct": "a is the lower terminal of the operator (where memory starts); the window is t - a",
     "evidence": "the sum of eq. 1 runs over i = 0..(t-a)/h, i.e. over the samples between a and t"},
    {"equation": "17 (S)", "printed": "sum_{n>=1} e^{-nTs} ~ (1 - Ts)/(Ts) = 1/(Ts) - 1",
     "correct": "sum_{n>=1} e^{-nTs} = 1/(e^{Ts} - 1) = 1/(Ts) - 1/2 + Ts/12 - ...",
     "evidence": "Laurent series of 1/(e^x - 1) at x = 0 (sympy); the printed constant term is -1, the true one -1/2 "
                 "(Tustin's map keeps -1/2, backward Euler gives -1)"},
    {"equation": "Sec. 4.2 (k_d)", "printed": "k_d = 1000 Ns/m",
     "correct": "k_d = 1000 N/m",
     "evidence": "k_d multiplies a position in eq. 3 (m_d s^2 + b_d s + k_d maps metres to newtons): a stiffness"},
    {"equation": "6 (m_d)", "printed": "m_d = 1 N s^2/m (Sec. 4.1, 4.2) for the order-alpha term",
     "correct": "m_d in N s^alpha/m (kg s^(alpha-2)); N s^1.3/m at alpha = 1.3",
     "evidence": "m_d s^alpha must map metres to newtons like b_d s; s^alpha has units s^-alpha"},
    {"equation": "Sec. 4.2 (order)", "printed": "the order beta is selected as 1.7",
     "correct": "the order alpha = 1.7 (beta = alpha - 1 = 0.7)",
     "evidence": "Sec. 3.2 defines beta = alpha - 1 with 0 < beta < 1, so beta = 1.7 is outside its range"},
    {"equation": "Sec. 4.1 (Fig. 8 text)", "printed": "the integer-order impedance controllers (IO-IC and FO-IC)",
     "correct": "the non-adaptive (elastic, k_d) controllers IO-IC and FO-IC",
     "evidence": "FO-IC is fractional-order; what the two share is the elastic term k_d that eq. 4 says sets the error"},
]


# ---------------------------------------------------------------------- formatting
def fmt(x, digits=3):
    """A number rounded to its meaning: ``digits`` significant digits, no float noise (0.95, not
    0.9500000000000001); ``"n/a"`` for None/NaN.

    Parameters
    ----------
    x : float or None
        The number (None and NaN print as ``n/a``).
    digits : int
        Significant digits.
    """
    if x is None:
        return "n/a"
    if isinstance(x, bool):
        return str(x)
    x = float(x)
    if not math.isfinite(x):
        return "n/a" if math.isnan(x) else ("inf" if x > 0 else "-inf")
    text = f"{x:.{digits}g}"
    if "e" in text:  # 3.9e+07 -> 3.9e7, 1e-05 -> 1e-5
        mant, exp = text.split("e")
        text = f"{mant}e{int(exp)}"
    return text


# ---------------------------------------------------------------------- claims and verdicts
def make_claim(claim, paper, ours, verdict, reason, *, kind="paper", source="", tolerance="", condition=None,
               key=None, category="result"):
    """One row of the claims table.

    Parameters
    ----------
    claim, paper, ours, reason : str
        The claim in words, what the paper says, what we measure, why the verdict.
    verdict : str
        One of :data:`VERDICTS`.
    kind : {"paper", "toolkit"}
    source : str
        Figure, equation or section of the paper.
    tolerance : str
        The tolerance and its reason (empty for exact or qualitative claims).
    condition : str, optional
        For an inconclusive verdict: where the claim would hold.
    key : str, optional
        Stable identifier (default: derived from the claim text).
    category : {"result", "erratum"}
        A substantive result, or a printing error of the paper (typo, erratum of an equation);
        :data:`CATEGORIES`.

    Returns
    -------
    dict
        ``claim, paper, ours, holds, verdict, reason`` (the keys of earlier reports) and
        ``key, kind, source, tolerance, condition, category``.

    Raises
    ------
    ParameterError
        Unknown verdict, kind or category (a ``ValueError``).
    """
    if verdict not in VERDICTS:
        raise ParameterError(f"verdict must be one of {', '.join(VERDICTS)}, got {verdict!r}")
    if kind not in KINDS:
        raise ParameterError(f"kind must be one of {', '.join(KINDS)}, got {kind!r}")
    if category not in CATEGORIES:
        raise ParameterError(f"category must be one of {', '.join(CATEGORIES)}, got {category!r}")
    if key is None:
        key = "".join(ch if ch.isalnum() else "_" for ch in claim.lower()).strip("_")[:60]
    return {"claim": claim, "paper": paper, "ours": ours, "holds": HOLDS[verdict], "verdict": verdict,
            "reason": reason, "key": key, "kind": kind, "source": source, "tolerance": tolerance,
            "condition": condition, "category": category}


def verdict_value(measured, printed):
    """``"holds"`` if ``measured`` is inside the tolerance of ``printed`` (a :class:`PrintedValue`),
    ``"inconclusive"`` if it is None/NaN (no measurement), else ``"does not hold"``.

    Parameters
    ----------
    measured : float
        Our number.
    printed : PrintedValue
        The paper's number with its tolerance.
    """
    if measured is None or not math.isfinite(float(measured)):
        return "inconclusive"
    return "holds" if printed.accepts(measured) else "does not hold"


def verdict_all(flags):
    """``"holds"`` if every flag is true, ``"does not hold"`` if none is, ``"partly"`` otherwise.

    Parameters
    ----------
    flags : iterable of bool
        One per condition.
    """
    flags = [bool(f) for f in flags]
    if not flags:
        raise ParameterError("flags must not be empty")
    return "holds" if all(flags) else ("does not hold" if not any(flags) else "partly")


def verdict_fraction(n_ok, n):
    """``"holds"`` for ``n_ok == n``, ``"does not hold"`` for 0, ``"partly"`` in between.

    Parameters
    ----------
    n_ok : int
        Cases where the claim holds.
    n : int
        Cases checked.
    """
    if n <= 0 or not 0 <= n_ok <= n:
        raise ParameterError(f"need 0 <= n_ok <= n and n > 0, got n_ok={n_ok}, n={n}")
    return "holds" if n_ok == n else ("does not hold" if n_ok == 0 else "partly")


def verdict_over_conditions(outcomes, what):
    """Verdict of a claim measured under several settings the paper does not fix.

    Parameters
    ----------
    outcomes : dict
        ``setting label -> bool`` (does the claim hold under that setting), in a stable order.
    what : str
        What the settings are (``"FO realisation"``, ``"adaptive law"``).

    Returns
    -------
    (str, str or None)
        ``("holds", None)`` if it holds under every setting, ``("does not hold", None)`` under none,
        else ``("inconclusive", "holds for <what> a, b; not for c")``.
    """
    if not outcomes:
        raise ParameterError("outcomes must not be empty")
    yes = [k for k, v in outcomes.items() if v]
    no = [k for k, v in outcomes.items() if not v]
    if not no:
        return "holds", None
    if not yes:
        return "does not hold", None
    return "inconclusive", f"holds for {what} {', '.join(yes)}; not for {', '.join(no)}"


def verdict_param_interval(values, measured, printed, name, unit):
    """Where along an unstated parameter a measured quantity meets a printed value.

    ``measured`` is sampled at increasing ``values`` of the parameter; the accepted interval of
    ``printed`` is crossed by linear interpolation between the samples.

    Parameters
    ----------
    values : sequence of float
        The parameter values tried.
    measured : sequence of float
        Our number at each value.
    printed : PrintedValue
        The paper's number.
    name, unit : str
        The parameter's name and unit (for the reason).

    Returns
    -------
    (str, str or None, tuple or None)
        ``(verdict, condition, (lo, hi))``: ``"holds"`` if every sample is accepted,
        ``"does not hold"`` if none is and no interpolated segment enters the interval,
        ``"inconclusive"`` with ``"consistent for <name> in [lo, hi] <unit>"`` otherwise (``lo, hi``
        the parameter range, interpolated, where the measurement is inside the tolerance).
    """
    pts = sorted(zip(values, measured))
    if not pts:
        raise ParameterError("values must not be empty")
    lo_acc, hi_acc = printed.interval
    inside = []
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        for x, y in ((x0, y0), (x1, y1)):
            if lo_acc <= y <= hi_acc:
                inside.append(x)
        for level in (lo_acc, hi_acc):
            if (y0 - level) * (y1 - level) < 0:
                inside.append(x0 + (level - y0) * (x1 - x0) / (y1 - y0))
    if len(pts) == 1 and lo_acc <= pts[0][1] <= hi_acc:
        inside.append(pts[0][0])
    if all(lo_acc <= y <= hi_acc for _, y in pts):
        return "holds", None, (pts[0][0], pts[-1][0])
    if not inside:
        return "does not hold", None, None
    lo, hi = min(inside), max(inside)
    return "inconclusive", f"consistent for {name} in [{fmt(lo)}, {fmt(hi)}] {unit}", (lo, hi)


def verdict_ranking(groups, values):
    """Ordering of groups of tied entries, highest first (e.g. :data:`FIG7_RANKING`).

    Each adjacent pair of groups is in order when the smallest value of the higher group exceeds
    the largest of the lower one.  Returns ``(verdict, n_ordered, n_pairs)``:
    holds / partly / does not hold by :func:`verdict_fraction`.

    Parameters
    ----------
    groups : sequence of sequence of str
        The printed ranking, ties grouped.
    values : dict
        ``{name: our number}``.
    """
    pairs = list(zip(groups, groups[1:]))
    ok = sum(min(values[a] for a in g1) > max(values[b] for b in g2) for g1, g2 in pairs)
    return verdict_fraction(ok, len(pairs)), ok, len(pairs)


def verdict_monotonic(sequences, increasing=True, tol=0.0):
    """Is every sequence monotonic (non-strictly within ``tol``)?

    ``sequences`` is ``label -> list of values`` ordered along the parameter.  Returns
    ``(verdict, failing_labels)`` with the verdict of :func:`verdict_all` over the sequences.

    Parameters
    ----------
    sequences : iterable of sequence of float
        Each one should be monotonic.
    increasing : bool
        Increasing (default) or decreasing.
    tol : float
        Step against the direction still accepted.
    """
    bad = []
    for label, seq in sequences.items():
        steps = [b - a for a, b in zip(seq, seq[1:])]
        if not all((s > -tol) if increasing else (s < tol) for s in steps):
            bad.append(label)
    return verdict_all([k not in bad for k in sequences]), bad


def count_verdicts(claims):
    """``{kind: {verdict: n}}`` over the claims, every kind and verdict present (stable order).

    Parameters
    ----------
    claims : list of dict
        Claims from :func:`make_claim`.
    """
    out = {k: {v: 0 for v in VERDICTS} for k in KINDS}
    for c in claims:
        out[c.get("kind", "paper")][c["verdict"]] += 1
    return out


def count_by_category(claims):
    """``{category: {verdict: n}}`` over the claims of the paper (kind ``"paper"``), every category and
    verdict present: printing errors apart from substantive results.

    Parameters
    ----------
    claims : list of dict
        Claims from :func:`make_claim` (a claim without ``category`` counts as a result).
    """
    out = {k: {v: 0 for v in VERDICTS} for k in CATEGORIES}
    for c in claims:
        if c.get("kind", "paper") == "paper":
            out[c.get("category", "result")][c["verdict"]] += 1
    return out


# ---------------------------------------------------------------------- the paper's own predictions
def eq4_steady_error(k_d, k_e, f_d=F_D_N):
    """Magnitude of the steady force error of the elastic (-IC) controllers, eq. 4.

    With the reference on the surface (``x = x_e``, ideal tracking), eq. 4 gives
    ``|e_fss| = k_d f_d / (k_d + k_e)`` (N).

    Paper: eq. 4

    Parameters
    ----------
    k_d : float
        Desired stiffness in N/m, >= 0.
    k_e : float
        Environment stiffness in N/m, > 0.
    f_d : float
        Desired force in N.
    """
    return k_d * f_d / (k_d + k_e)


def eq4_k_d_for_error(error, k_e, f_d=F_D_N):
    """The ``k_d`` (N/m) for which eq. 4 gives the steady error ``error`` (N): ``e k_e / (f_d - e)``.

    Paper: eq. 4

    Parameters
    ----------
    error : float
        The steady error in N.
    k_e : float
        Environment stiffness in N/m, > 0.
    f_d : float
        Desired force in N.
    """
    return error * k_e / (f_d - error)


def fig11_pd_peak_verdict(walking_step_peak_mean_N):
    """Fig. 11: "peak overshoot forces reaching approximately 70 N" under PD, judged on the mean
    stance peak (one per stance and leg) with the tolerance of :data:`FIG11_PD`.

    Paper: Fig. 11

    Parameters
    ----------
    walking_step_peak_mean_N : float
        Mean of the per-step walking peak forces under joint PD, N.
    """
    return verdict_value(walking_step_peak_mean_N, FIG11_PD)


def fig11_fo_peak_verdict(walking_peak_N):
    """Fig. 11: "all peak forces remain below 50 N" under FO impedance (the largest walking peak).

    Paper: Fig. 11

    Parameters
    ----------
    walking_peak_N : float
        Largest walking peak force under FO impedance, N.
    """
    if walking_peak_N is None or not math.isfinite(float(walking_peak_N)):
        return "inconclusive"
    return "holds" if float(walking_peak_N) < FIG11_FO_LIMIT_N else "does not hold"

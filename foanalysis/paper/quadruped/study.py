"""Sensitivity study of the Sec. 4.2 claim over what the paper leaves open (issue 16 item 4).

The paper states the PD gains and the FO parameters, not the contact softness, the gait or the
robot's geometry.  :func:`sensitivity_study` varies one setting at a time around the default
scenario -- MuJoCo's contact time constant (``solref``), the gait period, the PD gains and the FO
order, ``m_d`` and ``b_d`` -- runs both controllers at each setting (in parallel worker processes)
and compares their stance peaks.  The verdict on "FO impedance lowers the walking contact peaks
below PD's" comes from the fraction of settings in which FO's mean stance peak is below PD's:
at least :data:`HOLDS_FRACTION` "holds", at most :data:`NOT_HOLDS_FRACTION` "does not hold", otherwise
"inconclusive" (the ordering then depends on a setting the paper does not state).
"""
from dataclasses import dataclass, field

from ...errors import ParameterError, check_int, check_range

__all__ = ["DEFAULT_SETTINGS", "SETTING_DEFAULTS", "HOLDS_FRACTION", "NOT_HOLDS_FRACTION", "QuadrupedStudy", "sensitivity_study", "study_verdict",
           "matched_tuning"]

HOLDS_FRACTION = 0.8
NOT_HOLDS_FRACTION = 0.2  # written out: 1 - 0.8 is 0.19999999999999996 in floating point

# (group, parameter, values): one-at-a-time variations around the default scenario
DEFAULT_SETTINGS = (
    ("contact softness", "solref_timeconst", (0.004, 0.005, 0.01, 0.02)),
    ("gait period", "period", (0.4, 0.5, 0.6)),
    ("PD gains", "pd_gain_scale", (0.5, 1.0, 2.0)),
    ("FO order", "alpha", (1.5, 1.7, 1.9)),
    ("FO m_d", "m_d", (0.5, 1.0, 2.0)),
    ("FO b_d", "b_d", (25.0, 50.0, 100.0)),
)


# the default scenario's value of each varied setting (run.DEFAULT_SOLREF, TrotGait, the paper's gains and FO)
SETTING_DEFAULTS = {"solref_timeconst": 0.005, "period": 0.5, "pd_gain_scale": 1.0, "alpha": 1.7, "m_d": 1.0,
                    "b_d": 50.0}


def study_verdict(fraction):
    """Verdict on "FO below PD" from the fraction of settings where it is so.

    Parameters
    ----------
    fraction : float or None
        Fraction in [0, 1] of the settings (that ran without a fall) where FO's mean stance peak is
        below PD's; None when no setting ran.

    Returns
    -------
    str
        ``"holds"``, ``"does not hold"`` or ``"inconclusive"``.
    """
    if fraction is None:
        return "inconclusive"
    if fraction >= HOLDS_FRACTION:
        return "holds"
    if fraction <= NOT_HOLDS_FRACTION:
        return "does not hold"
    return "inconclusive"


@dataclass
class QuadrupedStudy:
    """Result of :func:`sensitivity_study`.

    Parameters
    ----------
    rows : list of dict
        One per setting (stable order): ``group``, ``parameter``, ``value``, and per controller
        ``pd``/``fo`` the ``peak_force``, ``mean_stance_peak`` (N), ``weight_balance``,
        ``contacts_per_stance``, ``tracking_rms`` and ``fell``; ``fo_below_pd`` (bool or None).
    settings : dict
        The study's own settings (``t_end``, ``workers``, the varied values).
    matched : dict, optional
        :func:`matched_tuning`: PD and FO compared at equal free-air tracking accuracy.
    """

    rows: list
    settings: dict = field(default_factory=dict)
    matched: dict = None

    def unique_rows(self):
        """The rows with the default scenario once: each one-at-a-time group holds the default among its
        values, and counting it in every group would weigh one setting several times (issue 27)."""
        out, seen_default = [], False
        for r in self.rows:
            if r["value"] == SETTING_DEFAULTS.get(r["parameter"]):
                if seen_default:
                    continue
                seen_default = True
            out.append(r)
        return out

    @property
    def fo_below_pd_fraction(self):
        """Fraction of the unique settings (both runs standing) where FO's mean stance peak is below PD's."""
        v = [r["fo_below_pd"] for r in self.unique_rows() if r["fo_below_pd"] is not None]
        return sum(v) / len(v) if v else None

    @property
    def verdict(self):
        """:func:`study_verdict` of :attr:`fo_below_pd_fraction`."""
        return study_verdict(self.fo_below_pd_fraction)

    def groups(self):
        """The rows grouped by ``group``, in study order: dict of str -> list of dict."""
        out = {}
        for r in self.rows:
            out.setdefault(r["group"], []).append(r)
        return out

    def as_dict(self):
        """JSON-ready dict: ``settings``, ``rows``, ``fo_below_pd_fraction``, ``verdict``."""
        return {"settings": self.settings, "rows": self.rows, "fo_below_pd_fraction": self.fo_below_pd_fraction,
                "verdict": self.verdict, "matched_tracking": self.matched,
                "criterion": f"FO mean stance peak below PD's in >= {HOLDS_FRACTION:g} of the settings: holds; "
                             f"in <= {NOT_HOLDS_FRACTION:g}: does not hold; otherwise inconclusive"}

    def plot(self, **kwargs):
        """Draw the study (:func:`foanalysis.plotting.quadruped.plot_quadruped_study`).

        Parameters
        ----------
        **kwargs
            Passed to :func:`~foanalysis.plotting.quadruped.plot_quadruped_study` (``fig``).
        """
        from ...plotting.quadruped import plot_quadruped_study

        return plot_quadruped_study(self, **kwargs)


def _kwargs(parameter, value):
    from .controllers import PD_KD, PD_KP
    from .gait import TrotGait
    from .run import DEFAULT_SOLREF

    if parameter == "solref_timeconst":
        return {"solref": (float(value), DEFAULT_SOLREF[1])}
    if parameter == "period":
        return {"gait": TrotGait(period=float(value))}
    if parameter == "pd_gain_scale":
        return {"pd_gains": (PD_KP * float(value), PD_KD * float(value))}
    if parameter in ("alpha", "m_d", "b_d"):
        return {"fo_params": {parameter: float(value)}}
    raise ParameterError(f"study parameter must be one of solref_timeconst, period, pd_gain_scale, alpha, m_d, "
                         f"b_d, got {parameter!r}")


def _one(task):
    # one (setting, controller) run in a worker process: only the numbers travel back
    parameter, value, controller, t_end = task
    from .run import run_quadruped

    kw = _kwargs(parameter, value)
    if controller == "pd":
        kw.pop("fo_params", None)
    m = run_quadruped(controller, t_end=t_end, **kw).metrics
    keys = ("peak_force", "mean_stance_peak", "weight_balance", "contacts_per_stance", "tracking_rms", "fell")
    return {k: m.get(k) for k in keys}


def matched_tuning(t_end=3.0, lo=0.25, hi=1.0, iterations=6):
    """PD gains scaled until PD's free-air swing tracking equals the FO impedance's (issue 16 item 3).

    With the paper's gains PD tracks the swing more tightly than the FO impedance (its damping at
    the swing frequencies is larger); comparing contact peaks at equal tracking accuracy separates
    the contact behaviour from the tuning.  The tracking RMS falls as the PD gains grow, so the
    scale is found by bisection on ``log(scale)``.

    Parameters
    ----------
    t_end : float
        Simulated time per run (s), in [2, 60].
    lo, hi : float
        Bracket of the PD gain scale, 0 < lo < hi.
    iterations : int
        Bisection steps, >= 1.

    Returns
    -------
    dict
        ``pd_gain_scale``, per controller ``pd``/``fo`` the numbers of :func:`sensitivity_study`'s
        rows, ``tracking_rms_gap`` (m, PD minus FO) and ``fo_below_pd``.
    """
    import math

    t_end = check_range("t_end", t_end, 2.0, 60.0, lo_open=False, hi_open=False, why="s")
    check_range("lo", lo, 0.0, hi)
    iterations = check_int("iterations", iterations, lo=1)
    fo = _one(("pd_gain_scale", 1.0, "fo", t_end))
    target = fo["tracking_rms"]
    a, b = math.log(lo), math.log(hi)
    best = None
    for _ in range(iterations):  # a handful of full simulations: nothing to vectorise
        s = math.exp(0.5 * (a + b))
        pd = _one(("pd_gain_scale", s, "pd", t_end))
        if best is None or abs(pd["tracking_rms"] - target) < abs(best[1]["tracking_rms"] - target):
            best = (s, pd)
        a, b = (a, math.log(s)) if pd["tracking_rms"] < target else (math.log(s), b)  # too tight: lower gains
    s, pd = best
    ok = not pd["fell"] and not fo["fell"]
    return {"pd_gain_scale": s, "pd": pd, "fo": fo, "tracking_rms_gap": pd["tracking_rms"] - target,
            "fo_below_pd": bool(fo["mean_stance_peak"] < pd["mean_stance_peak"]) if ok else None}


def sensitivity_study(settings=DEFAULT_SETTINGS, t_end=3.0, workers=2, matched=True):
    """Run both controllers over one-at-a-time variations of the unstated settings.

    Parameters
    ----------
    settings : sequence of (group, parameter, values)
        ``parameter`` one of ``solref_timeconst`` (s), ``period`` (s), ``pd_gain_scale`` (both PD
        gains scaled; PD only in the default Cartesian forms), ``alpha``, ``m_d``, ``b_d`` (FO only);
        default :data:`DEFAULT_SETTINGS` (19 settings, 38 runs).
    t_end : float
        Simulated time per run (s), in [2, 60]: the drop, 1 s settling and at least one cycle.
    workers : int
        Worker processes, >= 1 (1 = in this process).
    matched : bool
        Also compare at equal free-air tracking (:func:`matched_tuning`, in this process).

    Returns
    -------
    QuadrupedStudy

    Raises
    ------
    ParameterError
        On an unknown parameter or a value out of its range (checked before any run).
    """
    t_end = check_range("t_end", t_end, 2.0, 60.0, lo_open=False, hi_open=False, why="s")
    workers = check_int("workers", workers, lo=1)
    points = [(g, p, float(v)) for g, p, values in settings for v in values]
    for _, p, v in points:  # validate every setting up front (runs fail late otherwise)
        _kwargs(p, v)
    tasks = [(p, v, c, t_end) for _, p, v in points for c in ("pd", "fo")]
    if workers == 1:
        results = [_one(t) for t in tasks]
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn")) as ex:
            results = list(ex.map(_one, tasks))
    rows = []
    for n, (g, p, v) in enumerate(points):
        pd_m, fo_m = results[2 * n], results[2 * n + 1]
        ok = not pd_m["fell"] and not fo_m["fell"] and None not in (pd_m["mean_stance_peak"], fo_m["mean_stance_peak"])
        rows.append({"group": g, "parameter": p, "value": v, "pd": pd_m, "fo": fo_m,
                     "fo_below_pd": bool(fo_m["mean_stance_peak"] < pd_m["mean_stance_peak"]) if ok else None})
    return QuadrupedStudy(rows, {"t_end": t_end, "workers": workers,
                                 "varied": [{"group": g, "parameter": p, "values": [float(v) for v in vals]}
                                            for g, p, vals in settings],
                                 "one_at_a_time": "each setting changes one value of the default scenario"},
                          matched_tuning(t_end) if matched else None)

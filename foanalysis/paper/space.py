"""Verdicts over the space of unknowns (issue 27 item 2): one generic rule for every claim.

A claim is measured at every setting of the unknowns it depends on (:mod:`.unknowns`); each
setting gives a row ``(setting, holds, margin)``.  :func:`verdict_over_space` turns the table into a
verdict:

* ``"holds"`` when the claim holds at every (unique, measured) setting;
* ``"does not hold"`` when it fails at every one;
* ``"inconclusive"`` otherwise, with the region where it holds, in words (``"holds for inner-loop
  bandwidth <= 200 rad/s"``) when one unknown alone decides it, else the list of the settings where
  it holds.

Settings are counted once each (a setting measured twice with the same outcome is one setting; with
two outcomes it is an error).  The margin of a row is its signed distance to the tolerance edge in
the claim's unit (positive inside); the verdict reports the worst one (the closest to flipping) and
says so when it lies within :data:`EDGE_FRACTION` of the tolerance's scale of the edge.

This module imports nothing heavy (no numpy).
"""
import math
from dataclasses import dataclass, field

from ..errors import ParameterError
from .claims import fmt

__all__ = ["EDGE_FRACTION", "SpaceVerdict", "verdict_over_space", "margin_to_interval", "margin_below",
           "space_row"]

EDGE_FRACTION = 0.10  # a verdict within 10 % of its tolerance's scale of the edge is "near the edge"
_LIST_MAX = 4  # settings listed in a region text before it gives counts instead


def margin_to_interval(measured, interval):
    """Signed distance of ``measured`` to the nearest edge of ``interval`` (positive inside), or None.

    Parameters
    ----------
    measured : float or None
        Our number.
    interval : (float, float)
        Accepted ``(lo, hi)``.
    """
    if measured is None or not math.isfinite(float(measured)):
        return None
    lo, hi = interval
    return min(float(measured) - lo, hi - float(measured))


def margin_below(measured, bound):
    """``bound - measured`` (positive when below the bound), or None without a measurement.

    Parameters
    ----------
    measured : float or None
        Our number.
    bound : float
        The bound it must stay below.
    """
    if measured is None or not math.isfinite(float(measured)):
        return None
    return float(bound) - float(measured)


def space_row(setting, holds, margin=None, value=None):
    """One row of a space table.

    Parameters
    ----------
    setting : dict
        ``unknown name -> value``.
    holds : bool or None
        Does the claim hold there (None: not measured, e.g. the robot fell).
    margin : float, optional
        Signed distance to the tolerance edge (positive inside).
    value : float, optional
        The measured number (for the report's tables).
    """
    return {"setting": dict(setting), "holds": None if holds is None else bool(holds),
            "margin": None if margin is None else float(margin), "value": value}


@dataclass
class SpaceVerdict:
    """The verdict of a claim over its space of unknowns (:func:`verdict_over_space`).

    Attributes
    ----------
    verdict : str
        ``"holds"``, ``"does not hold"`` or ``"inconclusive"``.
    region : str or None
        For an inconclusive verdict: where the claim holds (``"holds for k_d in [100, 250] N/m"``).
    n_settings, n_holds, n_unmeasured : int
        Unique measured settings, those where the claim holds, settings without a measurement.
    margin : float or None
        Worst margin: the smallest over the settings for "holds", the largest (closest to holding,
        negative) for "does not hold", the smallest of the holding settings for "inconclusive".
    scale : float or None
        The tolerance's scale the margin is compared with.
    near_edge : bool
        ``|margin| <= EDGE_FRACTION * scale``.
    unit : str
    rows : list of dict
        The unique rows judged.
    """

    verdict: str
    region: str
    n_settings: int
    n_holds: int
    n_unmeasured: int
    margin: float = None
    scale: float = None
    near_edge: bool = False
    unit: str = ""
    rows: list = field(default_factory=list)

    @property
    def condition(self):
        """The ``condition`` of a claim: the region for an inconclusive verdict, else None."""
        return self.region if self.verdict == "inconclusive" else None

    def text(self):
        """One sentence: holding share, margin and, near the edge, a warning."""
        parts = [f"holds in {self.n_holds} of {self.n_settings} unique settings"]
        if self.n_unmeasured:
            parts.append(f"{self.n_unmeasured} not measured (fell or diverged)")
        if self.margin is not None:
            parts.append(f"worst margin to the tolerance edge {fmt(self.margin)} {self.unit}".rstrip())
        out = "; ".join(parts)
        if self.near_edge:
            out += (f" -- within {100 * EDGE_FRACTION:g} % of the tolerance ({fmt(self.scale)} {self.unit}) of its "
                    "edge: a small change of a reading would flip it")
        return out

    def as_dict(self):
        return {"verdict": self.verdict, "region": self.region, "n_settings": self.n_settings,
                "n_holds": self.n_holds, "n_unmeasured": self.n_unmeasured, "margin": self.margin,
                "scale": self.scale, "near_edge": self.near_edge, "unit": self.unit, "text": self.text(),
                "rows": self.rows}


def _key(setting):
    return tuple(sorted((k, str(v)) for k, v in setting.items()))


def _unique(rows):
    seen, out, unmeasured = {}, [], set()
    for r in rows:
        if "setting" not in r or "holds" not in r:
            raise ParameterError(f"rows must be dicts with 'setting' and 'holds', got {r!r}")
        k = _key(r["setting"])
        if r["holds"] is None:
            unmeasured.add(k)
            continue
        if k in seen:
            if seen[k]["holds"] != bool(r["holds"]):
                raise ParameterError(f"rows: setting {dict(r['setting'])} is given twice with different outcomes")
            continue
        seen[k] = dict(r, holds=bool(r["holds"]))
        out.append(seen[k])
    return out, len(unmeasured - set(seen))


def _value_text(u, v):
    return u.text(v) if u is not None else (f"{v:g}" if isinstance(v, float) else str(v))


def _one_unknown_region(rows, name, u):
    """Region text when ``name`` alone decides the outcome (every value one outcome), else None."""
    by_value = {}
    for r in rows:
        by_value.setdefault(r["setting"][name], set()).add(r["holds"])
    if any(len(s) > 1 for s in by_value.values()):
        return None
    label = u.label if u is not None else name
    numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in by_value)
    values = sorted(by_value) if numeric else list(by_value)
    yes = [v for v in values if True in by_value[v]]
    idx = [values.index(v) for v in yes]
    if numeric and idx == list(range(idx[0], idx[-1] + 1)):  # contiguous along the unknown
        if idx[0] == 0:
            expr = f"<= {_value_text(u, yes[-1])}"
        elif idx[-1] == len(values) - 1:
            expr = f">= {_value_text(u, yes[0])}"
        else:  # "in [100, 250] N/m": the unit once, after the interval
            unit = f" {u.unit}" if u is not None and u.unit else ""
            expr = f"in [{yes[0]:g}, {yes[-1]:g}]{unit}"
        no = [v for v in values if v not in yes]
        return f"holds for {label} {expr} (fails at {', '.join(_value_text(u, v) for v in no)})"
    return f"holds for {label} = {', '.join(_value_text(u, v) for v in yes)}; not for " + \
        ", ".join(_value_text(u, v) for v in values if v not in yes)


def _region(rows, unknowns):
    names = []
    for r in rows:
        names += [k for k in r["setting"] if k not in names]
    umap = {u.name: u for u in (unknowns or ())}
    varied = [n for n in names if len({str(r["setting"].get(n)) for r in rows}) > 1]
    for n in varied:
        if all(n in r["setting"] for r in rows):
            text = _one_unknown_region(rows, n, umap.get(n))
            if text:
                return text
    yes = [r for r in rows if r["holds"]]
    # the values every holding setting shares: the claim needs them (necessary, not enough)
    shared = [n for n in varied if len(yes) > 1 and len({str(r["setting"].get(n)) for r in yes}) == 1]
    if shared:
        there = [r for r in rows if all(str(r["setting"].get(n)) == str(yes[0]["setting"].get(n)) for n in shared)]
        where = " and ".join(f"{umap[n].label if n in umap else n} = {_value_text(umap.get(n), yes[0]['setting'][n])}"
                             for n in shared)
        return f"holds only where {where} ({len(yes)} of the {len(there)} settings there)"

    def setting_text(s):
        return ", ".join(f"{umap[k].label if k in umap else k} {_value_text(umap.get(k), v)}" for k, v in s.items()
                         if k in varied)
    if len(yes) <= _LIST_MAX:
        return "holds only at " + "; ".join(setting_text(r["setting"]) for r in yes)
    # too many to list: the share of holding settings per value of each varied unknown
    parts = []
    for n in varied:
        vals = []
        for r in rows:
            v = r["setting"].get(n)
            if v not in vals:
                vals.append(v)
        share = [f"{_value_text(umap.get(n), v)} {sum(r['holds'] for r in rows if r['setting'].get(n) == v)}/"
                 f"{sum(r['setting'].get(n) == v for r in rows)}" for v in vals]
        parts.append(f"{umap[n].label if n in umap else n}: " + ", ".join(share))
    return f"holds in {len(yes)} of {len(rows)} settings (" + "; ".join(parts) + ")"


def verdict_over_space(rows, unknowns=None, scale=None, unit="", edge=EDGE_FRACTION):
    """Judge a claim over a table of ``(setting, holds, margin)`` rows (module docstring).

    Parameters
    ----------
    rows : iterable of dict
        :func:`space_row` dicts: ``setting`` (unknown -> value), ``holds`` (bool, None = not
        measured), ``margin`` (float or None, positive inside the tolerance).
    unknowns : sequence of Unknown, optional
        The declared unknowns (labels and units for the region text).
    scale : float, optional
        The tolerance's scale (the half-width of an accepted interval, the bound itself, ...);
        without it no verdict is marked near the edge.
    unit : str
        Unit of the margins.
    edge : float
        Fraction of ``scale`` within which a verdict is near the edge, in [0, 1].

    Returns
    -------
    SpaceVerdict

    Raises
    ------
    ParameterError
        Malformed rows, a setting given twice with different outcomes, ``edge`` outside [0, 1] or
        ``scale`` <= 0.

    Examples
    --------
    >>> rows = [space_row({"w": w}, w <= 200, 250 - w) for w in (150.0, 200.0, 300.0)]
    >>> verdict_over_space(rows).region
    'holds for w <= 200 (fails at 300)'
    """
    if not 0.0 <= edge <= 1.0:
        raise ParameterError(f"edge must be in [0, 1], got {edge!r}")
    if scale is not None and not scale > 0:
        raise ParameterError(f"scale must be > 0, got {scale!r}")
    uniq, n_unmeasured = _unique(list(rows))
    n, n_yes = len(uniq), sum(r["holds"] for r in uniq)
    if n == 0:
        return SpaceVerdict("inconclusive", "no setting could be measured", 0, 0, n_unmeasured, unit=unit)
    margins = [r["margin"] for r in uniq if r["margin"] is not None]
    yes_m = [r["margin"] for r in uniq if r["holds"] and r["margin"] is not None]
    if n_yes == n:
        verdict, region, margin = "holds", None, (min(margins) if margins else None)
    elif n_yes == 0:
        verdict, region, margin = "does not hold", None, (max(margins) if margins else None)
    else:
        verdict, region, margin = "inconclusive", _region(uniq, unknowns), (min(yes_m) if yes_m else None)
    near = bool(scale is not None and margin is not None and abs(margin) <= edge * scale)
    return SpaceVerdict(verdict, region, n, n_yes, n_unmeasured, margin, scale, near, unit, uniq)

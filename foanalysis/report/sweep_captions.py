"""Captions of the sigma-sweep figures, generated from the sweep they draw (issue 27 item 6).

A caption says only what the drawn runs show: where the runs are stable and where they grow, where a
run counted stable had its force fall to zero (the ideal-tracking mode uses a bilateral spring, so a
unilateral contact would have been lost there), where the full plant loses contact, and how closely
the fitted growth rate follows the exact ``log(rho)/T``.  :func:`sweep_facts` gives the numbers,
:func:`sweep_caption` the sentence; the tests check both against the figure's lines.
"""
import math

import numpy as np

__all__ = ["FLAT_RATE", "FIT_MIN_RATE", "sweep_facts", "sweep_caption"]

FLAT_RATE = 0.05  # 1/s: a fitted rate this close to 0 is a deviation that no longer decays measurably
FIT_MIN_RATE = 0.5  # 1/s: the fit is compared with log(rho)/T only where the exact rate is larger than this


def _first(values, mask):
    return float(values[np.argmax(mask)]) if mask.any() else None


def sweep_facts(sw):
    """The numbers a sweep caption states, per mode and for the fit.

    Parameters
    ----------
    sw : SweepResult
        From :func:`foanalysis.paper.simulation.sweep_stability` (a sigma sweep).

    Returns
    -------
    dict
        ``modes``: mode -> ``last_stable``, ``first_unstable`` (the sweep's bracket), ``first_lost``
        (first sigma whose force fell to zero), ``lost_counted_stable`` (sigmas counted stable with
        the force at zero), ``oscillating_counted_stable`` (sigmas counted stable with a sustained
        oscillation in their last window, drawn as squares), ``first_flat`` (first stable sigma > 0 whose fitted rate is within
        :data:`FLAT_RATE` of zero, after which every stable run stays there; None if none);
        ``fit``: ``median_pct``, ``max_pct``, ``worst_sigma``, ``n`` of the ideal-mode fit against
        ``log(rho)/T`` where ``|log(rho)/T| > FIT_MIN_RATE``; ``exact``: the exact bound.
    """
    v = np.asarray(sw.values, dtype=float)
    modes = {}
    for m, d in sw.modes.items():
        st = np.asarray(d["stable"], bool)
        lost = np.asarray(d["contact_lost"], bool)
        g = np.asarray(d["growth_rate"], dtype=float)
        flat = st & np.isfinite(g) & (np.abs(g) <= FLAT_RATE) & (v > 0)
        # the first sigma from which every stable run is flat (a lone flat point on the way is not a regime)
        first_flat = None
        for i in np.flatnonzero(flat):
            rest = st[i:] & ~lost[i:]
            if np.all(flat[i:][rest]):
                first_flat = float(v[i])
                break
        osc = st & ~lost & np.isfinite(g) & np.asarray(d.get("oscillating", np.zeros(v.size)), bool)
        modes[m] = {"last_stable": d["last_stable"], "first_unstable": d["first_unstable"],
                    "first_lost": _first(v, lost), "lost_counted_stable": [float(x) for x in v[st & lost]],
                    "oscillating_counted_stable": [float(x) for x in v[osc]], "first_flat": first_flat}
    fit = {"median_pct": None, "max_pct": None, "worst_sigma": None, "n": 0}
    if "ideal" in sw.modes and "growth_rate" in sw.predicted:
        gf = np.asarray(sw.modes["ideal"]["growth_rate"], dtype=float)
        ge = np.asarray(sw.predicted["growth_rate"], dtype=float)
        ok = np.isfinite(gf) & np.isfinite(ge) & (np.abs(ge) > FIT_MIN_RATE)
        if ok.any():
            rel = 100.0 * np.abs(gf[ok] / ge[ok] - 1.0)
            fit = {"median_pct": float(np.median(rel)), "max_pct": float(np.max(rel)),
                   "worst_sigma": float(v[ok][np.argmax(rel)]), "n": int(ok.sum())}
    return {"modes": modes, "fit": fit, "exact": float(np.asarray(sw.predicted["exact"]))}


def _span(xs, fmt):
    return fmt(xs[0]) if len(xs) == 1 else f"{fmt(xs[0])}-{fmt(xs[-1])}"


def _mode_text(m, f, fmt):
    parts = []
    if m == "ideal":
        lo, hi = f["last_stable"], f["first_unstable"]
        if hi is None:
            parts.append("the ideal-tracking runs (bilateral spring) are stable over the whole sweep")
        else:
            parts.append(f"the ideal-tracking runs (bilateral spring) are stable up to sigma = {fmt(lo)} and lose "
                         f"stability from {fmt(hi)}")
        if f["lost_counted_stable"]:
            parts.append(f"at sigma = {_span(f['lost_counted_stable'], fmt)} their force falls to zero although they count as stable (ringed): a "
                         "unilateral contact would be lost there")
    else:
        if f["first_lost"] is None:
            parts.append("the full plant (friction, unilateral contact) keeps contact over the whole sweep")
        else:
            parts.append(f"the full plant (friction, unilateral contact) loses contact from sigma = {fmt(f['first_lost'])}"
                         f" (stable up to {fmt(f['last_stable'])})")
        if f["first_flat"] is not None:
            parts.append(f"its fitted rate is within {FLAT_RATE:g} /s of zero from sigma = {fmt(f['first_flat'])} (the "
                         "deviation no longer decays measurably)")
    if f["oscillating_counted_stable"]:
        who = "their" if m == "ideal" else "its"
        parts.append(f"at sigma = {_span(f['oscillating_counted_stable'], fmt)} {who} runs count as stable but hold a "
                     "sustained oscillation (squares)")
    return "; ".join(parts)


def sweep_caption(sw, head, fmt, bound_text=True, fit=True):
    """The caption of a sigma-sweep figure (:func:`foanalysis.plotting.simulation.plot_sweep`).

    Parameters
    ----------
    sw : SweepResult
        The sweep drawn.
    head : str
        What is drawn (the opening of the caption).
    fmt : callable
        Number formatter (:func:`foanalysis.paper.claims.fmt`).
    bound_text : bool
        Say where the ideal-tracking onset lies against the exact bound (the eq. 10 sweep), else how far
        above the exact bound the first loss of stability or contact lies (another realisation).
    fit : bool
        Say how closely the fitted rate follows ``log(rho)/T`` (only where that is the model of the
        simulated loop: the eq. 10 filter).

    Returns
    -------
    str
    """
    f = sweep_facts(sw)
    out = [head]
    if fit and f["fit"]["n"]:
        fit = f["fit"]
        out.append(f"the fitted rate follows log(rho)/T within {fmt(fit['median_pct'], 2)} % at the median and "
                   f"{fmt(fit['max_pct'], 2)} % at worst (sigma = {fmt(fit['worst_sigma'])}) over the {fit['n']} "
                   f"ideal-tracking runs with |log(rho)/T| > {FIT_MIN_RATE:g} /s")
    for m in ("ideal", "full"):
        if m in f["modes"]:
            out.append(_mode_text(m, f["modes"][m], fmt))
    exact = f["exact"]
    ideal = f["modes"].get("ideal", {})
    if bound_text and ideal.get("first_unstable") is not None:
        out.append(f"the exact bound is {fmt(exact)}")
    elif not bound_text:
        firsts = [x for d in f["modes"].values() for x in (d["first_unstable"], d["first_lost"]) if x is not None]
        if firsts and math.isfinite(exact) and exact > 0:
            out.append(f"the first loss of stability or contact, at sigma = {fmt(min(firsts))}, is "
                       f"{fmt(min(firsts) / exact, 2)} times the exact bound {fmt(exact)} of the eq. 10 filter, for "
                       "which the bounds are derived")
    return "; ".join(out)

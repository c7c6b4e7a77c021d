"""What a user reads from a study: the summary numbers, a stability map, histograms (data objects;
:mod:`foanalysis.plotting.studies` draws them).

Only points of finished chunks count (``completed``); NaN outputs of finished points (a settling
time that never comes) are counted in ``nan`` and left out of the statistics.
"""
import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..results import delegate_plot
from . import store
from .analyses import get_analysis
from .execute import chunk_blocks

__all__ = ["summarize", "completed_mask", "stability_map", "histogram", "StudyMap", "StudyHistogram", "REDUCTIONS"]

REDUCTIONS = ("mean", "min", "max")


def completed_mask(folder, ds=None):
    """Boolean array over the study's shape: the points of finished chunks (marked done, with
    their data there and readable).

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.
    ds : xarray.Dataset, optional
        Not used (the record, the chunk marks and the data decide); kept for callers.
    """
    return _load(folder, values=False)[1]


def _load(folder, values=True):
    """(record, completed mask, checked values, problems) of a study folder: one read of the data."""
    rec = store.check_readable(folder)
    if rec is None:
        store.open_results(folder)  # raises the "not a study folder" error
    shape = tuple(rec["shape"])
    done, problems, arrays = store.check_chunks(folder, rec["description"]["outputs"], rec, values=values)
    mask = np.zeros(shape, bool)
    for cid, block in enumerate(chunk_blocks(shape, tuple(rec["chunk_shape"]))):
        if done[cid]:
            mask[block] = True
    return rec, mask, arrays, problems


def _stats(v):
    # statistics of the finite values; NaN ("not defined here") and +-inf (an infinite margin, an
    # unstable loop's norm) are counted apart, so an infinite worst case is never silently dropped
    f = v[np.isfinite(v)]
    n_nan, n_inf = int(np.isnan(v).sum()), int(np.isinf(v).sum())
    if f.size == 0:
        return {"min": None, "max": None, "mean": None, "p05": None, "p95": None, "count": 0,
                "nan": n_nan, "inf": n_inf}
    p05, p95 = np.percentile(f, [5, 95])
    return {"min": float(f.min()), "max": float(f.max()), "mean": float(f.mean()), "p05": float(p05),
            "p95": float(p95), "count": int(f.size), "nan": n_nan, "inf": n_inf}


def _group_stats(an, values, sel, outputs):
    out = {"points": int(sel.sum())}
    if "stable" in values:
        s = values["stable"][sel]
        s = s[np.isfinite(s)]
        out["stable_fraction"] = float(s.mean()) if s.size else None
    for o in outputs:
        spec = an.outputs[o]
        if spec.flag or not spec.worse:
            continue
        v = values[o][sel]
        q = "p95" if spec.worse == "max" else "p05"
        bad_inf = np.isposinf(v).any() if spec.worse == "max" else np.isneginf(v).any()
        inf = math.inf if spec.worse == "max" else -math.inf  # the worst side's infinity (-inf where lower is worse)
        v = v[np.isfinite(v)]
        if v.size == 0:
            out[o] = {"worst": inf if bad_inf else None, "mean": None, q: None}
            continue
        worst = inf if bad_inf else float(v.max() if spec.worse == "max" else v.min())
        out[o] = {"worst": worst, "mean": float(v.mean()), q: float(np.percentile(v, 95 if q == "p95" else 5))}
    return out


def summarize(folder, sample_bins=4):
    """Summary numbers of a study folder (the ``study show --json`` document).

    Keys: ``name``, ``analysis``, ``dims``, ``shape``, ``points``, ``completed``, ``chunks``,
    ``chunks_done`` (marked done with their data there), ``failed_chunks``, ``damaged_chunks``
    (``{chunk id: what is wrong}``: marked done, but a file missing or unreadable; not counted as
    completed, computed again by the next run), ``stable_fraction`` (None when the analysis has no
    ``stable`` output among the outputs), ``metrics`` (per output ``min``, ``max``, ``mean``,
    ``p05``, ``p95`` over the finite values, ``count`` of them, ``nan`` and ``inf`` counts; flags as
    their fraction), ``metrics_stable`` (the same
    over the stable points only; None without a ``stable`` output), ``per_parameter`` (per grid
    value, and per quantile bin of a sampled parameter: ``stable_fraction`` and each metric's
    ``worst``, ``mean`` and ``p95``/``p05`` on the worse side), ``foanalysis_version``, ``seed``,
    ``fingerprint``.

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.
    sample_bins : int
        Bins per sampled parameter of ``per_parameter``.
    """
    rec, mask, values, problems = _load(folder)
    desc = rec["description"]
    coords = store.read_coords(folder, [d for d in rec["dims"] if d != "sample"] + list(desc["sample"]))
    an = get_analysis(rec["analysis"])
    outputs = [o for o in desc["outputs"]]
    comp = {o: v[mask] for o, v in values.items()}
    metrics = {}
    for o in outputs:
        if an.outputs[o].flag:
            v = comp[o][np.isfinite(comp[o])]
            metrics[o] = {**_stats(comp[o]), "fraction": float(v.mean()) if v.size else None}
        else:
            metrics[o] = _stats(comp[o])
    stable, metrics_stable = None, None
    if "stable" in comp:
        s = comp["stable"][np.isfinite(comp["stable"])]
        stable = float(s.mean()) if s.size else None
        ok = comp["stable"] == 1.0
        metrics_stable = {o: _stats(comp[o][ok]) for o in outputs if not an.outputs[o].flag}
    per = {}
    dims = list(rec["dims"])
    for i, d in enumerate(dims):
        if d == "sample":
            continue
        coord = coords[d]
        rows = []
        for j, val in enumerate(coord):
            sel = np.zeros(mask.shape, bool)
            idx = [slice(None)] * mask.ndim
            idx[i] = j
            sel[tuple(idx)] = True
            rows.append({"value": float(val), **_group_stats(an, values, sel & mask, outputs)})
        per[d] = rows
    if "sample" in dims:
        axis = dims.index("sample")
        for name in desc["sample"]:
            v = coords[name]
            edges = np.quantile(v, np.linspace(0, 1, sample_bins + 1))
            rows = []
            for b in range(sample_bins):
                lo, hi = edges[b], edges[b + 1]
                inb = (v >= lo) & ((v < hi) if b < sample_bins - 1 else (v <= hi))
                shape = [1] * mask.ndim
                shape[axis] = v.size
                sel = np.broadcast_to(inb.reshape(shape), mask.shape) & mask
                rows.append({"range": [float(lo), float(hi)], **_group_stats(an, values, sel, outputs)})
            per[name] = rows
    failed = store.read_failed(folder)
    done = store.done_chunks(folder)
    return {
        "name": desc.get("name", ""), "analysis": rec["analysis"], "dims": dims, "shape": list(rec["shape"]),
        "points": int(mask.size), "completed": int(mask.sum()), "chunks": int(done.size),
        "chunks_done": int(done.sum()) - len(problems),
        "failed_chunks": {str(k): v for k, v in sorted(failed.items())},
        "damaged_chunks": {str(k): v for k, v in sorted(problems.items())},
        "stable_fraction": stable, "metrics": metrics, "metrics_stable": metrics_stable, "per_parameter": per,
        "foanalysis_version": rec.get("foanalysis_version"), "seed": rec.get("seed"),
        "fingerprint": rec.get("fingerprint"), "description": desc,
    }


@dataclass
class StudyMap:
    """``values[j, i]`` of ``var`` at ``(x[i], y[j])`` reduced over the other dims by ``reduce``.

    Attributes
    ----------
    x_name, y_name : str
        The two grid parameters.
    x, y : ndarray
        Their values.
    values : ndarray, shape (len(y), len(x))
        The reduced output (NaN where no point is finished).
    var : str
        The output mapped.
    reduce : {"mean", "min", "max"}
        The reduction over the other dimensions.
    reduced_over : tuple of str
        Those dimensions.
    """

    x_name: str
    y_name: str
    x: np.ndarray
    y: np.ndarray
    values: np.ndarray
    var: str
    reduce: str
    reduced_over: tuple

    plot = delegate_plot("studies.plot_study_map")


def stability_map(folder, x, y, var="stable", reduce="mean"):
    """A map of ``var`` over two grid parameters, the other dims reduced by min, max or mean.

    With ``var="stable"`` and ``reduce="mean"`` it is the stable fraction; ``"min"`` is "stable
    for every value of the others", ``"max"`` "stable for some".

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.
    x, y : str
        Two different grid parameters.
    var : str
        An output (default ``stable``).
    reduce : {"mean", "min", "max"}
        How the other dimensions are reduced.

    Raises
    ------
    ParameterError
        ``x``/``y`` not grid parameters of the study (or equal), ``var`` not an output, unknown ``reduce``.
    """
    rec = store.check_readable(folder)
    if rec is None:
        store.open_results(folder)  # raises the "not a study folder" error
    grid_dims = [d for d in rec["dims"] if d != "sample"]
    for name, v in (("x", x), ("y", y)):
        if v not in grid_dims:
            raise ParameterError(f"map {name} must be one of the grid parameters {', '.join(grid_dims) or '(none)'}, got {v!r}")
    if x == y:
        raise ParameterError(f"map x and y must differ, got {x!r} twice")
    if var not in rec["description"]["outputs"]:
        outs = ", ".join(rec["description"]["outputs"])
        raise ParameterError(f"map variable must be one of the study outputs {outs}, got {var!r}")
    if reduce not in REDUCTIONS:
        raise ParameterError(f"reduce must be one of {', '.join(REDUCTIONS)}, got {reduce!r}")
    _, mask, values, _ = _load(folder)
    dims = list(rec["dims"])
    others = tuple(d for d in dims if d not in (x, y))
    v = np.where(mask, values[var], np.nan)
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)  # an all-NaN slice (nothing finished there) is NaN
        red = getattr(np, "nan" + reduce)(v, axis=tuple(dims.index(d) for d in others)) if others else v
    if dims.index(x) < dims.index(y):
        red = red.T  # rows are y
    coords = store.read_coords(folder, [x, y])
    return StudyMap(x, y, coords[x], coords[y], np.asarray(red, float), var, reduce, others)


@dataclass
class StudyHistogram:
    """Counts of ``var`` over the finished points (finite values), bin ``edges``; ``nan`` not counted.

    Attributes
    ----------
    var : str
        The output.
    edges : ndarray
        Bin edges.
    counts : ndarray of int
        Points per bin.
    nan : int
        Finished points whose value is not finite.
    """

    var: str
    edges: np.ndarray
    counts: np.ndarray
    nan: int

    plot = delegate_plot("studies.plot_study_histogram")


def histogram(folder, var, bins=30):
    """Histogram of an output over the finished points.

    Parameters
    ----------
    folder : str
        A study folder written by :func:`~foanalysis.studies.run_study`.
    var : str
        One of the study's outputs.
    bins : int
        Number of bins.
    """
    rec = store.check_readable(folder)
    if rec is None:
        store.open_results(folder)  # raises the "not a study folder" error
    if var not in rec["description"]["outputs"]:
        raise ParameterError(f"histogram variable must be one of the study outputs "
                             f"{', '.join(rec['description']['outputs'])}, got {var!r}")
    _, mask, values, _ = _load(folder)
    v = values[var][mask]
    f = v[np.isfinite(v)]
    counts, edges = np.histogram(f, bins=bins) if f.size else (np.zeros(bins, int), np.linspace(0, 1, bins + 1))
    return StudyHistogram(var, edges, counts, int(v.size - f.size))

"""Timing helpers shared by the benchmark scripts (not part of the package, never used by tests).

Ratios on a noisy 2-core machine only hold when the two contenders are timed side by side:
:func:`side_by_side` runs them interleaved (A, B, A, B, ...) in one process after one warm-up
call each, so a burst of background load hits both, and reports the median of each.
"""
import statistics
import time

__all__ = ["side_by_side", "time_once", "make_row", "ROW_KEYS"]

ROW_KEYS = ("job", "size", "ours", "baseline", "ours_s", "baseline_s", "ratio", "our_err", "peer_err",
            "err_kind", "target", "target_met", "note")


def time_once(fn):
    """Wall time of one call of ``fn`` (perf_counter) and its result."""
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def side_by_side(contenders, repeats, warmup=True, stat="median"):
    """Median (or best) wall time of each callable, measured interleaved.

    Parameters
    ----------
    contenders : dict of str -> callable
        Zero-argument callables; order is kept.
    repeats : int or dict of str -> int
        Timed calls per contender (a dict lets a slow baseline run fewer times; the runs stay
        interleaved while both still have runs left).
    warmup : bool or collection of str
        One untimed call each first (imports, caches, FFT plans); a collection names the
        contenders to warm up (skip a long batch whose first call is as warm as the next).
    stat : {"median", "min"}
        The statistic returned; ``"min"`` (best of the repeats) estimates the intrinsic cost when
        background load only ever adds time (used for small overheads on a shared machine).

    Returns
    -------
    medians : dict of str -> float
        Median (or best) seconds per call.
    results : dict of str -> object
        The result of the last call of each contender (for accuracy checks).
    """
    names = list(contenders)
    reps = {n: (repeats[n] if isinstance(repeats, dict) else repeats) for n in names}
    results = {}
    warm = names if warmup is True else ([] if not warmup else [n for n in names if n in warmup])
    for n in warm:
        results[n] = contenders[n]()
    times = {n: [] for n in names}
    for i in range(max(reps.values())):
        for n in names:
            if i < reps[n]:
                dt, results[n] = time_once(contenders[n])
                times[n].append(dt)
    pick = {"median": statistics.median, "min": min}[stat]
    return {n: pick(times[n]) for n in names}, results


def make_row(job, size, ours, baseline, ours_s, baseline_s, our_err=None, peer_err=None, err_kind="",
             target=None, note=""):
    """One table row; ``ratio = baseline_s / ours_s`` (> 1: ours is faster).

    ``target`` is the required ratio (e.g. 50 for ">= 50x"), or None; ``target_met`` follows.
    """
    ratio = baseline_s / ours_s if (ours_s and baseline_s) else None
    met = None if (target is None or ratio is None) else bool(ratio >= target)
    return {"job": job, "size": size, "ours": ours, "baseline": baseline, "ours_s": ours_s,
            "baseline_s": baseline_s, "ratio": ratio, "our_err": our_err, "peer_err": peer_err,
            "err_kind": err_kind, "target": target, "target_met": met, "note": note}

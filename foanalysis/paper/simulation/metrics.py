"""Metrics of contact-force traces, vectorised over a batch of runs.

Definitions (forces positive in compression, ``d = f - f_d``):

* ``peak_N``: maximum contact force over the run.
* ``overshoot_N``: ``max(d, 0)`` over the contact transient ``[0, transient_window]`` (2 s).
* ``settling_time_s``: first time after which ``f`` stays within ``settle_tol`` (2 % of the mean
  desired force) of its own steady value (mean over the steady window), for at least 0.5 s (or the
  steady window if shorter) before the end; NaN if it never settles or the run diverged.
* ``steady_state_error_N``: RMS of ``d`` over the steady window, the last ``ss_window`` seconds
  (2 s; the last half of the run if that is shorter); NaN for a diverged run.
* ``diverged``: the run was stopped because the state left the physical range (see
  :mod:`.loop`); ``contact_lost``: the force fell to zero after contact was made (f > 1 N);
  ``oscillating``: sustained oscillation in the steady window -- a peak-to-peak deviation above
  ``osc_tol`` (0.2 N) with at least 6 crossings of its mean (faster than the 0.25 Hz stiffness
  ripple of the paper environment, which is not instability) that does not decay by more than
  half from the previous window.
* ``growth_rate``: exponential rate (1/s, > 0 growing) of the envelope of the force deviation,
  fitted where the response is measurable (:func:`envelope_growth_rate`): the sample-to-sample
  change of ``d`` (every mode of ``d`` at its own rate, no offset) is cut into blocks of 0.1 s, the block
  maxima above the noise floor and below saturation (force not clipped at 0 by contact loss, not
  above 1e4 N, before a diverged run was stopped) are kept, and ``log`` of them is fitted by least
  squares against time over the later half of the kept blocks, where the slowest (or fastest
  growing) mode dominates.  For a linear loop this is ``log(spectral radius)/T``.  NaN when fewer
  than three blocks are measurable.  (Until issue 13 it was the log ratio of the amplitudes of the
  last two windows, which saturated at +-log(1e300)/window once a run decayed to round-off or was
  frozen after divergence.)
* ``growth_rate_blocks``: how many blocks the fit used.
* ``stable``: neither diverged nor lost contact.
"""
import numpy as np

__all__ = ["force_metrics", "METRIC_KEYS", "envelope_growth_rate", "settle_after", "window_stats"]

METRIC_KEYS = ("peak_N", "overshoot_N", "settling_time_s", "steady_state_error_N", "stable",
               "diverged", "contact_lost", "oscillating", "growth_rate", "growth_rate_blocks")

_SATURATION_N = 1e4  # the loop stops a run at |f_e| > 1e5 N; above this the trace is no longer linear


def envelope_growth_rate(t, dev, valid, block=0.1, floor=1e-9, min_blocks=3):
    """Exponential growth rate of the envelope of ``dev``, fitted where it is measurable.

    Parameters
    ----------
    t : ndarray (N,)
        Uniform sample times (s).
    dev : ndarray (B, N)
        Deviation whose envelope is fitted.
    valid : ndarray of bool (B, N)
        Samples that may be used (not saturated, not frozen after a stop).
    block : float
        Block length (s) of the envelope; longer than half a period of the oscillation that
        dominates (the contact modes of Sec. 4.1 have periods of 0.1-0.2 s or far shorter).
    floor : float
        Noise floor of ``|dev|``: blocks whose maximum is below it are not used (round-off).
    min_blocks : int
        Fewer measurable blocks than this give NaN.

    Returns
    -------
    rate : ndarray (B,)
        1/s; NaN where not measurable.
    used : ndarray of int (B,)
        Blocks in the fit.
    """
    t = np.asarray(t, dtype=float)
    dt = float(t[1] - t[0]) if t.size > 1 else 1.0
    L = max(1, int(round(block / dt)))
    nb = t.size // L
    B = dev.shape[0]
    if nb < min_blocks:
        return np.full(B, np.nan), np.zeros(B, int)
    a = np.abs(dev[:, : nb * L]).reshape(B, nb, L)
    ok = np.all(valid[:, : nb * L].reshape(B, nb, L), axis=-1)
    env = np.max(a, axis=-1)
    tc = t[: nb * L].reshape(nb, L).mean(axis=-1)
    use = ok & (env > floor)
    # the later half of the measurable blocks of each run
    rank = np.cumsum(use, axis=-1)
    n_use = rank[:, -1]
    use &= rank > (n_use // 2)[:, None]
    w = use.astype(float)
    y = np.log(np.where(use, env, 1.0))
    sw = w.sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        tm = (w * tc).sum(axis=-1) / sw
        ym = (w * y).sum(axis=-1) / sw
        num = (w * (tc - tm[:, None]) * (y - ym[:, None])).sum(axis=-1)
        den = (w * (tc - tm[:, None]) ** 2).sum(axis=-1)
        rate = num / den
    used = sw.astype(int)
    return np.where(used >= min_blocks, rate, np.nan), used


def settle_after(t, dev, t0, t1, band, dwell=0.2):
    """Time after ``t0`` until ``|dev|`` stays within ``band`` up to ``t1``, per run (Fig. 9).

    Parameters
    ----------
    t : ndarray (N,)
    dev : ndarray (B, N)
        Force deviation ``f - f_d``.
    t0, t1 : float
        Window (s): the disturbance time and the end of the look.
    band : float
        Half-width of the band (N).
    dwell : float
        The run must stay in band for at least this long before ``t1`` (s).

    Returns
    -------
    ndarray (B,)
        Seconds after ``t0``; NaN when the run is never in band for ``dwell`` before ``t1``.
    """
    m = (t >= t0) & (t <= t1)
    tt, d = t[m], np.abs(dev[:, m])
    outside = d > band
    last = np.where(outside.any(axis=1), tt.size - 1 - np.argmax(outside[:, ::-1], axis=1), -1)
    settle = np.where(last < 0, 0.0, tt[np.minimum(last + 1, tt.size - 1)] - t0)
    return np.where((last >= tt.size - 1) | (t1 - t0 - settle < dwell), np.nan, settle)


def window_stats(t, force, f_d, window):
    """RMS, peak and peak-to-peak of the force error ``f - f_d`` over ``window = (t0, t1)``, per run.

    Parameters
    ----------
    t : ndarray, shape (N,)
        Times in s.
    force : ndarray, shape (B, N)
        Contact force traces.
    f_d : ndarray, shape (N,) or (B, N)
        Desired force.
    window : (float, float)
        ``(t0, t1)`` in s.

    Returns
    -------
    dict of ndarray (B,)
        ``"rms_N"`` (root mean square of ``f - f_d``), ``"peak_abs_N"`` (max ``|f - f_d|``),
        ``"p2p_N"`` (peak-to-peak of ``f``), ``"p2p_detrended_N"`` (peak-to-peak of ``f`` about its
        least-squares line over the window: the fluctuation without a drift of the level).
    """
    t = np.asarray(t, dtype=float)
    f = np.atleast_2d(np.asarray(force, dtype=float))
    m = (t >= window[0] - 1e-12) & (t <= window[1] + 1e-12)
    d = f[:, m] - np.broadcast_to(np.asarray(f_d, dtype=float), f.shape)[:, m]
    # fluctuation about the least-squares line through the window: a drift of the force level (the eq. 4
    # offset moving with a rising k_e) is not an oscillation
    tw = t[m] - t[m].mean()
    fw = f[:, m]
    slope = (fw - fw.mean(axis=-1, keepdims=True)) @ tw / max(float(tw @ tw), 1e-300)
    resid = fw - fw.mean(axis=-1, keepdims=True) - slope[:, None] * tw[None, :]
    return {"rms_N": np.sqrt(np.mean(d**2, axis=-1)), "peak_abs_N": np.max(np.abs(d), axis=-1),
            "p2p_N": np.ptp(fw, axis=-1), "p2p_detrended_N": np.ptp(resid, axis=-1)}


def _row_sum(a):
    """Sum of each row, sequentially: a run's metric does not depend on the other runs of its
    batch (numpy's pairwise reductions of a 2-D array may group differently with the row count)."""
    return np.cumsum(a, axis=-1)[:, -1]


def _window_stats(d, mask):
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = _row_sum(np.where(mask, d, 0.0)) / _row_sum(mask.astype(float))
    dev = np.where(mask, d - mean[:, None], 0.0)
    amp = np.max(np.abs(dev), axis=-1)
    sgn = np.sign(dev)
    cross = np.sum((sgn[:, 1:] * sgn[:, :-1] < 0) & mask[:, 1:] & mask[:, :-1], axis=-1)
    return mean, amp, cross, dev


def force_metrics(t, force, f_d, diverged=None, transient_window=2.0, ss_window=2.0,
                  settle_tol=None, osc_tol=0.2):
    """Compute the metrics of the module docstring.

    Parameters
    ----------
    t : ndarray, shape (N,)
    force : ndarray, shape (B, N)
        Contact force traces (finite).
    f_d : ndarray, shape (N,) or (B, N)
        Desired force.
    diverged : ndarray of bool, shape (B,), optional
    transient_window : float
        Length in s of the contact transient ``[0, transient_window]`` of the overshoot.
    ss_window : float
        Length in s of the steady window at the end (at most half the run).
    settle_tol : float, optional
        Settling band in N (default 2 % of the mean desired force).
    osc_tol : float
        Peak-to-peak deviation in N above which a steady window with 6 or more mean crossings is oscillating.

    Returns
    -------
    dict of ndarray, shape (B,) each, keys :data:`METRIC_KEYS`.
    """
    t = np.asarray(t, dtype=float)
    f = np.atleast_2d(np.asarray(force, dtype=float))
    fd = np.broadcast_to(np.asarray(f_d, dtype=float), f.shape)
    nb = f.shape[0]
    diverged = np.zeros(nb, bool) if diverged is None else np.asarray(diverged, bool)
    d = f - fd
    t_end = t[-1]
    w = min(ss_window, 0.5 * t_end)
    ss = t >= t_end - w - 1e-12
    prev = (t >= t_end - 2 * w - 1e-12) & ~ss
    tr = t <= transient_window + 1e-12

    peak = np.max(f, axis=-1)
    overshoot = np.maximum(np.max(np.where(tr, d, -np.inf), axis=-1), 0.0)
    sse = np.sqrt(_row_sum(d[:, ss] ** 2) / np.count_nonzero(ss))

    final = _row_sum(f[:, ss]) / np.count_nonzero(ss)
    tol = 0.02 * abs(float(np.mean(fd))) if settle_tol is None else float(settle_tol)
    outside = np.abs(f - final[:, None]) > tol
    any_out = np.any(outside, axis=-1)
    last_out = f.shape[1] - 1 - np.argmax(outside[:, ::-1], axis=-1)
    settled_idx = np.where(any_out, last_out + 1, 0)
    settling = np.where(settled_idx < f.shape[1], t[np.minimum(settled_idx, f.shape[1] - 1)], np.nan)
    # Settled only with a dwell in band before the end (one sample in band is not settling),
    # and never for a diverged run (its trace is frozen at the stop).
    dwell = min(0.5, w)
    settling = np.where(outside[:, -1] | (t_end - settling < dwell - 1e-12) | diverged, np.nan, settling)
    sse = np.where(diverged, np.nan, sse)

    made = f > 1.0
    first = np.where(np.any(made, axis=-1), np.argmax(made, axis=-1), f.shape[1])
    after = np.arange(f.shape[1])[None, :] > first[:, None]
    contact_lost = np.any(after & (f <= 0.0), axis=-1)

    _, a_ss, cross_ss, _ = _window_stats(d, np.broadcast_to(ss, f.shape))
    _, a_prev, _, _ = _window_stats(d, np.broadcast_to(prev, f.shape)) if prev.any() else (None, a_ss, None, None)
    # A diverged run is frozen at its stop: everything from the last change of its trace on is unusable.
    changed = np.concatenate([np.ones((nb, 1), bool), np.diff(f, axis=-1) != 0], axis=-1)
    last_change = f.shape[1] - 1 - np.argmax(changed[:, ::-1], axis=-1)
    live = np.where(diverged[:, None], np.arange(f.shape[1])[None, :] < last_change[:, None], True)
    # a unilateral contact clamps the force at exactly 0 (a bilateral spring goes negative: still linear)
    clipped = after & (f == 0.0)
    valid = live & ~clipped & (np.abs(f) < _SATURATION_N)
    floor = 1e-10 * max(1.0, float(np.max(np.abs(fd))))
    # The sample-to-sample change of the deviation has every mode of the deviation at the same rate,
    # and no offset: no steady value has to be estimated (one taken from a window where the transient
    # is still decaying would bias a decaying run's rate towards 0).
    dd = np.diff(d, axis=-1)
    growth, blocks = envelope_growth_rate(0.5 * (t[1:] + t[:-1]), dd, valid[:, 1:] & valid[:, :-1], floor=floor)
    oscillating = (2 * a_ss > osc_tol) & (cross_ss >= 6) & (a_ss >= 0.5 * a_prev)
    stable = ~diverged & ~contact_lost
    return {
        "peak_N": peak,
        "overshoot_N": overshoot,
        "settling_time_s": settling,
        "steady_state_error_N": sse,
        "stable": stable,
        "diverged": diverged,
        "contact_lost": contact_lost,
        "oscillating": oscillating,
        "growth_rate": growth,
        "growth_rate_blocks": blocks,
    }

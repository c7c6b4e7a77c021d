"""Metrics of a quadruped run: contact-force peaks per leg and per step, landing oscillation,
joint torque peaks and smoothness.  Pure numpy on the recorded traces (no MuJoCo here)."""
import numpy as np

from .model import LEGS

__all__ = ["contact_episodes", "moving_average", "landing_metrics", "walking_metrics", "torque_metrics", "gait_checks",
           "tracking_rms",
           "CONTACT_THRESHOLD_N", "BOUNCE_CLEARANCE_M", "SANE_ROLL_RAD", "SANE_PEAK_FACTOR", "walk_failures"]

CONTACT_THRESHOLD_N = 1.0  # a foot is "in contact" above this normal force
SANE_ROLL_RAD = 0.1  # |roll| bound of a sane 3d walk (rad)
SANE_PEAK_FACTOR = 4.0  # largest walking peak of a sane walk, in static stance loads (half the weight)
BOUNCE_CLEARANCE_M = 1e-3  # a foot that rises more than this between two contacts has bounced


def moving_average(x, n):
    """Centred moving average over ``n`` samples along axis 0 (edges use the available samples).

    Parameters
    ----------
    x : array_like
        Samples along axis 0.
    n : int
        Window length (samples); <= 1 returns a copy.

    Returns
    -------
    ndarray, shape of ``x``
    """
    x = np.asarray(x, dtype=float)
    if n <= 1 or x.shape[0] == 0:
        return x.copy()
    c = np.cumsum(np.concatenate((np.zeros((1,) + x.shape[1:]), x)), axis=0)
    i = np.arange(x.shape[0])
    lo = np.clip(i - n // 2, 0, x.shape[0])
    hi = np.clip(i - n // 2 + n, 0, x.shape[0])
    shape = (-1,) + (1,) * (x.ndim - 1)
    return (c[hi] - c[lo]) / (hi - lo).reshape(shape)


def contact_episodes(f, threshold=CONTACT_THRESHOLD_N, min_gap=10):
    """Start/stop indices ``[(i0, i1), ...]`` of contact episodes of a 1-D force trace.

    Samples above ``threshold`` are in contact; gaps shorter than ``min_gap`` samples (a foot
    bouncing at touch-down) are merged into one episode, so each episode is one step.

    Parameters
    ----------
    f : array_like, shape (n,)
        Force trace (N).
    threshold : float
        Contact threshold (N).
    min_gap : int
        Shorter gaps (samples) are merged.

    Returns
    -------
    list of (int, int)
    """
    on = np.asarray(f) > threshold
    if not on.any():
        return []
    d = np.diff(np.concatenate(([0], on.astype(int), [0])))
    starts, stops = np.nonzero(d == 1)[0], np.nonzero(d == -1)[0]
    keep = np.concatenate(([True], starts[1:] - stops[:-1] >= min_gap))
    # merge: an episode starts at a kept start and ends at the stop before the next kept start
    s = starts[keep]
    e = np.concatenate((stops[np.nonzero(keep)[0][1:] - 1], [stops[-1]]))
    return list(zip(s.tolist(), e.tolist()))


def landing_metrics(t, fz, weight, t_walk, dt):
    """Landing after the drop: peaks, settling of the total normal force, oscillation count.

    Returns a dict; ``landing_settle_time_s`` is None when the 20 ms moving average of the total
    normal force never stays within +-10 % of the weight before ``t_walk`` (not damped).

    Parameters
    ----------
    t : ndarray, shape (n,)
        Times (s).
    fz : ndarray, shape (n, 4)
        Vertical foot forces (N).
    weight : float
        Robot weight (N).
    t_walk : float
        End of the landing window (s).
    dt : float
        Sample period (s).

    Returns
    -------
    dict
    """
    total = fz.sum(axis=1)
    win = t < t_walk
    touch = np.nonzero(win & (total > CONTACT_THRESHOLD_N))[0]
    if touch.size == 0:
        return {"touchdown_s": None, "landing_peak_N": None, "landing_peak_per_leg_N": None,
                "landing_peak_total_N": None, "landing_settle_time_s": None,
                "landing_oscillation_peaks": 0, "landing_decay_ratio": None}
    i0, i1 = touch[0], np.nonzero(win)[0][-1] + 1
    sm = moving_average(total[i0:i1], max(1, int(round(0.02 / dt))))
    out_band = np.abs(sm - weight) > 0.1 * weight
    settle = None
    if not out_band[-1]:
        last_out = np.nonzero(out_band)[0]
        settle = float((last_out[-1] + 1 if last_out.size else 0) * dt)
    # oscillation peaks of the smoothed total force above 1.1 W (local maxima)
    ex = sm - weight
    is_pk = (ex[1:-1] > ex[:-2]) & (ex[1:-1] >= ex[2:]) & (ex[1:-1] > 0.1 * weight)
    pk = ex[1:-1][is_pk]
    seg = fz[i0:i1]
    return {
        "touchdown_s": float(t[i0]),
        "landing_peak_N": float(seg.max()),
        "landing_peak_per_leg_N": {leg: float(v) for leg, v in zip(LEGS, seg.max(axis=0))},
        "landing_peak_total_N": float(total[i0:i1].max()),
        "landing_settle_time_s": settle,
        "landing_oscillation_peaks": int(pk.size),
        "landing_decay_ratio": float(pk[1] / pk[0]) if pk.size >= 2 else None,
    }


def walking_metrics(t, fz, t_from, dt, foot_z=None, period=None):
    """Per-leg, per-step peaks of the normal force for ``t >= t_from`` (full-amplitude trot).

    A step is one stance of one leg.  With the gait ``period`` the steps are the gait cycles
    (each leg has one stance per cycle): the step peak is the leg's maximum over each whole cycle,
    and the contact episodes inside a stance (a foot bouncing) are counted separately
    (``walking_contact_episodes_per_step``).  Without it, each contact episode (gaps under 10 ms
    merged) is a step.  With ``foot_z`` (foot-centre heights, shape like ``fz``) the downward foot
    speed just before each touch-down is reported too (mean over the episodes).

    Parameters
    ----------
    t : ndarray, shape (n,)
        Times (s).
    fz : ndarray, shape (n, 4)
        Vertical foot forces (N).
    t_from : float
        Start of the window (s).
    dt : float
        Sample period (s).
    foot_z : ndarray, shape (n, 4), optional
        Foot-centre heights (m).
    period : float, optional
        Gait cycle (s).

    Returns
    -------
    dict
    """
    win = t >= t_from
    if not win.any():
        return {"walking_peak_N": None, "walking_peak_per_leg_N": None, "walking_step_peaks_N": None,
                "walking_step_peak_mean_N": None, "walking_step_peak_std_N": None}
    seg = fz[win]
    steps, speeds = {}, []
    zw = None if foot_z is None else foot_z[win]
    for j, leg in enumerate(LEGS):  # 4 legs: tiny loop, each call vectorised
        eps = contact_episodes(seg[:, j], min_gap=max(1, int(round(0.01 / dt))))
        # an episode cut by the window edges is not a whole step
        eps = [(a, b) for a, b in eps if a > 2 and b < seg.shape[0]]
        steps[leg] = [float(seg[a:b, j].max()) for a, b in eps]
        if zw is not None:
            speeds += [float((zw[a - 3, j] - zw[a - 1, j]) / (2 * dt)) for a, _ in eps]
    n_episodes = sum(len(v) for v in steps.values())
    extra = {}
    if period is not None:
        # one stance per leg per gait cycle: the peak over each whole cycle inside the window
        tw = t[win]
        n_cyc = int(np.floor((tw[-1] - t_from + dt / 2) / period))
        if n_cyc >= 1:
            k = np.floor((tw - t_from) / period).astype(int)
            inside = k < n_cyc
            peaks = np.full((n_cyc, len(LEGS)), -np.inf)
            np.maximum.at(peaks, k[inside], seg[inside])
            steps = {leg: [float(v) for v in peaks[:, j] if v > CONTACT_THRESHOLD_N] for j, leg in enumerate(LEGS)}
        n_steps = sum(len(v) for v in steps.values())
        extra["walking_contact_episodes_per_step"] = n_episodes / n_steps if n_steps else None
    allp = np.array([p for v in steps.values() for p in v])
    if zw is not None:
        extra["walking_touchdown_speed_mean_m_per_s"] = float(np.mean(speeds)) if speeds else None
    return extra | {
        "walking_peak_N": float(seg.max()),
        "walking_peak_per_leg_N": {leg: float(v) for leg, v in zip(LEGS, seg.max(axis=0))},
        "walking_step_peaks_N": steps,
        "walking_step_peak_mean_N": float(allp.mean()) if allp.size else None,
        "walking_step_peak_std_N": float(allp.std()) if allp.size else None,
        "walking_steps": int(allp.size),
    }


def torque_metrics(t, tau, t_from, dt):
    """Joint torque peaks (whole run and walking) and smoothness (RMS torque rate while walking).

    Parameters
    ----------
    t : ndarray, shape (n,)
        Times (s).
    tau : ndarray, shape (n, 4, 2)
        Legs x (hip, knee), the total actuator torque on each joint (N m).
    t_from : float
        Start of the walking window (s).
    dt : float
        Sample period (s).

    Returns
    -------
    dict
    """
    win = t >= t_from
    out = {
        "torque_peak_Nm": {"hip": float(np.abs(tau[..., 0]).max()), "knee": float(np.abs(tau[..., 1]).max())},
    }
    if win.sum() > 2:
        w = tau[win]
        rate = np.diff(w, axis=0) / dt
        out["walking_torque_peak_Nm"] = {"hip": float(np.abs(w[..., 0]).max()),
                                         "knee": float(np.abs(w[..., 1]).max())}
        out["walking_torque_rate_rms_Nm_per_s"] = {"hip": float(np.sqrt(np.mean(rate[..., 0] ** 2))),
                                                   "knee": float(np.sqrt(np.mean(rate[..., 1] ** 2)))}
        out["walking_torque_rms_Nm"] = {"hip": float(np.sqrt(np.mean(w[..., 0] ** 2))),
                                        "knee": float(np.sqrt(np.mean(w[..., 1] ** 2)))}
    return out


def gait_checks(t, fz, t_from, period, weight, stance, threshold=CONTACT_THRESHOLD_N, clearance=None,
                lift=BOUNCE_CLEARANCE_M):
    """Physical sanity of a walk (issue 16): force balance and contact episodes per stance.

    Parameters
    ----------
    t : ndarray, shape (n,)
        Times of the physics samples (s).
    fz : ndarray, shape (n, 4)
        Vertical ground force per foot (N).
    t_from : float
        Start of the full-amplitude walk (s); whole gait cycles from here on are used.
    period : float
        Gait cycle (s), > 0.
    weight : float
        Robot weight (N), > 0.
    stance : ndarray of bool, shape (n, 4)
        Scheduled stance of each leg at each sample.
    threshold : float
        Normal force (N) above which a foot is in contact.
    clearance : ndarray, shape (n, 4), optional
        Height of each foot's lowest point above the ground (m).  With it, two contact episodes
        count as one unless the foot rose more than ``lift`` between them (a bounce leaves the
        ground; a force that flickers around ``threshold`` while the foot rests does not).
    lift : float
        Clearance (m) that separates two contact episodes; default :data:`BOUNCE_CLEARANCE_M`.

    Returns
    -------
    dict
        ``weight_balance`` (summed vertical foot force averaged over whole cycles / weight;
        1 for a walk that neither rises nor sinks), ``contacts_per_stance`` (mean number of contact
        episodes, no gaps merged, that begin during a scheduled stance or within the swing just
        before it) and ``contacts_per_stance_max``, ``stances`` (counted), all None when the walk
        holds no whole cycle.
    """
    out = {"weight_balance": None, "contacts_per_stance": None, "contacts_per_stance_max": None, "stances": 0}
    n_cyc = int(np.floor((t[-1] - t_from) / period + 1e-9)) if t.size else 0
    if n_cyc < 1:
        return out
    win = (t >= t_from) & (t < t_from + n_cyc * period)
    out["weight_balance"] = float(fz[win].sum(axis=1).mean() / weight)
    counts = []
    for j in range(fz.shape[1]):  # four legs
        st = stance[win, j].astype(int)
        on = (fz[win, j] > threshold).astype(int)
        # scheduled stance windows [a, b) inside the cycles; a touch-down may come a little early,
        # so an episode counts for the stance it overlaps
        d = np.diff(np.concatenate(([0], st, [0])))
        a_st, b_st = np.nonzero(d == 1)[0], np.nonzero(d == -1)[0]
        e = np.diff(np.concatenate(([0], on, [0])))
        a_on, b_on = np.nonzero(e == 1)[0], np.nonzero(e == -1)[0]
        if clearance is not None and a_on.size > 1:
            c = clearance[win, j]
            # keep a new episode only if the foot left the ground by more than `lift` before it
            keep = np.array([True] + [c[b0:a1].max() > lift for b0, a1 in zip(b_on[:-1], a_on[1:])])
            idx = np.nonzero(keep)[0]
            a_on, b_on = a_on[idx], np.concatenate((b_on[idx[1:] - 1], [b_on[-1]]))
        for a, b in zip(a_st, b_st):
            if a == 0 or b == st.size:
                continue  # a stance cut by the window edge
            counts.append(int(np.sum((a_on < b) & (b_on > a))))
    if counts:
        out.update(contacts_per_stance=float(np.mean(counts)), contacts_per_stance_max=int(max(counts)),
                   stances=len(counts))
    return out


def tracking_rms(p, p_ref, free):
    """RMS foot tracking error in free air (issue 16 item 3).

    Parameters
    ----------
    p : ndarray, shape (n, 4, 2)
        Measured foot positions (hip frame, m).
    p_ref : ndarray, shape (n, 4, 2)
        Nominal gait references at the same instants (m).
    free : ndarray of bool, shape (n, 4)
        Samples where the leg swings and its foot touches nothing.

    Returns
    -------
    float or None
        ``sqrt(mean |p - p_ref|^2)`` over the free samples (m); None without any.
    """
    if not np.any(free):
        return None
    err = np.linalg.norm(np.asarray(p) - np.asarray(p_ref), axis=-1)[free]
    return float(np.sqrt(np.mean(err * err)))


def walk_failures(metrics, weight):
    """The issue-16 walk checks a run's metrics fail (empty for a physically sane walk).

    Parameters
    ----------
    metrics : dict
        ``QuadrupedResult.metrics`` (``weight_balance``, ``contacts_per_stance_max``,
        ``trunk_contact``, ``fell``, ``peak_force``, ``roll_max_abs_rad``).
    weight : float
        Robot weight (N); a stance foot's static load is half of it (two feet down in a trot).

    Returns
    -------
    list of str
        One line per failed check: the summed vertical force off the weight by more than 5 %, more
        than one contact episode in a stance, a fall or trunk contact, a walking peak above
        :data:`SANE_PEAK_FACTOR` static stance loads, |roll| above :data:`SANE_ROLL_RAD`.  A check
        whose number is missing (a run too short to hold a whole gait cycle) is not failed.
    """
    out = []
    wb, cps = metrics.get("weight_balance"), metrics.get("contacts_per_stance_max")
    peak, roll = metrics.get("peak_force"), metrics.get("roll_max_abs_rad")
    if wb is not None and abs(wb - 1.0) > 0.05:
        out.append(f"weight balance {wb:.3f} (1 +- 0.05)")
    if cps is not None and cps > 1:
        out.append(f"{cps} contact episodes in a stance (1)")
    if metrics.get("fell") or metrics.get("trunk_contact"):
        out.append(f"fell ({metrics.get('fall_reason')})")
    if peak is not None and peak > SANE_PEAK_FACTOR * weight / 2:
        out.append(f"walking peak {peak:.0f} N (< {SANE_PEAK_FACTOR:g} x {weight / 2:.1f} N static stance load)")
    if roll is not None and roll > SANE_ROLL_RAD:
        out.append(f"|roll| up to {roll:.3f} rad (< {SANE_ROLL_RAD:g})")
    return out

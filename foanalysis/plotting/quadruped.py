"""Quadruped figures: the Fig. 11 analogue (vertical foot forces against time, PD vs FO impedance,
stance phases shaded), the sensitivity study, and pre-rendered frames.  Drawing only: every figure
is made from a result object (or frames) its caller passes."""
__all__ = ["plot_quadruped_forces", "plot_quadruped_frames", "plot_quadruped_study",
           "LEG_COLOURS", "STANCE_SHADE"]

import numpy as np

STANCE_SHADE = {"color": "C0", "alpha": 0.08}  # scheduled stance of the pair (FL, RR)
LEG_COLOURS = {"FL": "C0", "FR": "C1", "RL": "C2", "RR": "C3"}


def plot_quadruped_forces(results, ax=None, output_dt=0.004, paper=None):
    """Draw the foot contact forces of one or several runs, one panel per run.

    Parameters
    ----------
    results : QuadrupedResult or sequence of QuadrupedResult
        From :func:`foanalysis.paper.quadruped.run.run_quadruped`.
    ax : matplotlib Axes or sequence of Axes, optional
        One Axes per run; a new Figure with stacked panels is made when omitted.
    output_dt : float
        Peak-preserving decimation of the traces (s), as in the JSON output.
    paper : dict, optional
        ``controller -> (force N, label)``: the value the paper prints for that run (Fig. 11: about 70 N
        under PD, below 50 N under FO), drawn as a magenta dash-dot line.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    if not isinstance(results, (list, tuple)):
        results = [results]
    if ax is None:
        fig = Figure(figsize=(9, 3.2 * len(results)), layout="constrained")
        axes = fig.subplots(len(results), 1, sharex=True, squeeze=False)[:, 0]
    else:
        axes = list(ax) if isinstance(ax, (list, tuple)) or hasattr(ax, "__len__") else [ax]
        fig = axes[0].figure
    for a, r in zip(axes, results):
        t, f = r.decimated(output_dt)
        if r.stance is not None and len(r.t):
            _shade_stance(a, r.t, r.stance[:, 0] & (r.t >= r.settings["gait"]["t_walk"]))
        for j, leg in enumerate(LEG_COLOURS):
            a.plot(t, f[:, j], color=LEG_COLOURS[leg], lw=0.8, label=leg)
        m = r.metrics
        t_walk = r.settings["gait"]["t_walk"]
        a.axvline(t_walk, color="0.5", ls=":", lw=1)
        if m.get("walking_peak_N") is not None:
            a.axhline(m["walking_peak_N"], color="k", ls="--", lw=0.8,
                      label=f"walking peak {m['walking_peak_N']:.0f} N")
        if paper and r.controller in paper:
            val, lab = paper[r.controller]
            a.axhline(val, color="magenta", ls="-.", lw=1.5, label=lab)
        title = _title(r)
        if m.get("fell"):
            title += f" - fell at {m['fall_time_s']:.2f} s"
        a.set_title(title)
        a.set_ylabel("foot contact force [N]")
        a.legend(loc="upper right", ncol=6 if paper else 5, fontsize=9)
    axes[-1].set_xlabel("time [s]")
    return fig


def _title(r):
    s = r.settings
    if r.controller == "pd" and s.get("pd"):
        p = s["pd"]
        where = "at the foot" if p["mode"] == "cartesian" else f"at the joints, {p['mode']}"
        return f"PD {where}: kp = {p['kp']:g} {p['units'][0]}, kd = {p['kd']:g} {p['units'][1]}"
    if r.controller == "fo" and s.get("fo"):
        f = s["fo"]
        return (f"FO impedance ({f['form']}: m_d = {f['m_d']:g}, b_d = {f['b_d']:g}, k_d = {f['k_d']:g}, "
                f"alpha = {f['alpha']:g})")
    return r.controller


def _shade_stance(ax, t, on):
    # one span per scheduled stance of the pair (FL, RR); the other pair stands in the gaps
    d = np.diff(np.concatenate(([0], on.astype(int), [0])))
    for a, b in zip(np.nonzero(d == 1)[0], np.nonzero(d == -1)[0]):
        ax.axvspan(t[a], t[b - 1], lw=0, **STANCE_SHADE)


# axis labels with units of the sensitivity study's settings
_AXIS = {"solref_timeconst": "contact time constant [s]", "period": "trot period [s]",
         "pd_gain_scale": "PD gain scale [-]", "alpha": "FO order alpha [-]", "m_d": "FO m_d [N s^alpha/m]",
         "b_d": "FO b_d [N s/m]", "drop_height": "drop height [m]", "k_d": "FO k_d [N/m]"}


def plot_quadruped_study(study, fig=None, paper=(70.0, 50.0)):
    """Sensitivity study: mean stance peak and largest walking peak of PD and FO per setting.

    Parameters
    ----------
    study : QuadrupedStudy
        From :func:`foanalysis.paper.quadruped.study.sensitivity_study`.
    fig : matplotlib Figure, optional
        Drawn into (one panel per varied group); a new Figure when omitted.
    paper : (float, float)
        The paper's PD value and FO bound (N), drawn as dash-dot reference lines.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    groups = study.groups()  # one panel per varied setting
    ncol = min(3, len(groups))
    nrow = -(-len(groups) // ncol)
    if fig is None:
        fig = Figure(figsize=(3.6 * ncol, 3.0 * nrow + 0.6), layout="constrained")
    axes = fig.subplots(nrow, ncol, sharey=True, squeeze=False).ravel()
    for a in axes[len(groups):]:
        a.set_visible(False)
    for a, (g, rows) in zip(axes, groups.items()):
        x = np.arange(len(rows))
        for c, colour, dx in (("pd", "C3", -0.08), ("fo", "C0", 0.08)):
            mean = [np.nan if r[c]["mean_stance_peak"] is None else r[c]["mean_stance_peak"] for r in rows]
            peak = [np.nan if r[c]["peak_force"] is None else r[c]["peak_force"] for r in rows]
            a.plot(x + dx, mean, "o-", color=colour, label=f"{c.upper()} mean stance peak")
            a.plot(x + dx, peak, "^", mfc="none", color=colour, label=f"{c.upper()} largest peak")
        a.axhline(paper[0], color="C3", ls="-.", lw=0.8)
        a.axhline(paper[1], color="C0", ls="-.", lw=0.8)
        a.set_xticks(x, [f"{r['value']:g}" for r in rows])
        a.set_xlabel(_AXIS.get(rows[0]["parameter"], rows[0]["parameter"]))
        a.set_title(g)
    for a in axes[::ncol]:
        a.set_ylabel("vertical foot force [N]")
    # one legend for the figure, below the panels: inside a panel it hid the points it sat on
    handles, labels = axes[0].get_legend_handles_labels()
    from matplotlib.layout_engine import ConstrainedLayoutEngine

    outside = isinstance(fig.get_layout_engine(), ConstrainedLayoutEngine)
    fig.legend(handles, labels, loc="outside lower center" if outside else "lower center", ncol=4, fontsize=9)
    frac = study.fo_below_pd_fraction
    fig.suptitle(f"FO below PD in {'-' if frac is None else format(frac, '.2f')} of the unique settings: {study.verdict}"
                 f" (dash-dot: paper {paper[0]:g} N PD, {paper[1]:g} N FO bound)", fontsize="medium")
    return fig


def plot_quadruped_frames(frames, ax=None):
    """Draw pre-rendered frames side by side (drawing only: the caller renders them).

    Parameters
    ----------
    frames : list of (float, ndarray)
        ``(t, rgb image)`` pairs, e.g. from :func:`foanalysis.paper.quadruped.render.render_frames`.
    ax : sequence of matplotlib Axes, optional
        One Axes per frame; a new Figure with one row is made when omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    if ax is None:
        fig = Figure(figsize=(2.6 * max(len(frames), 1), 2.2), layout="constrained")
        axes = fig.subplots(1, max(len(frames), 1), squeeze=False)[0]
    else:
        axes = list(ax)
        fig = axes[0].figure
    for a, (t, img) in zip(axes, frames):
        a.imshow(img)
        a.set_title(f"t = {t:.2f} s")
        a.set_axis_off()
    return fig


# the old name render_quadruped_frames: now foanalysis.paper.quadruped.render (rendering loads a model)
from ..deprecation import moved_names_getattr  # noqa: E402

__getattr__ = moved_names_getattr(__name__)

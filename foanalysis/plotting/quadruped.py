"""Fig. 11 analogue: vertical foot contact force of the four legs against time, PD vs FO impedance."""
__all__ = ["plot_quadruped_forces", "plot_quadruped_frames", "render_quadruped_frames", "LEG_COLOURS"]

LEG_COLOURS = {"FL": "C0", "FR": "C1", "RL": "C2", "RR": "C3"}


def plot_quadruped_forces(results, ax=None, output_dt=0.004, paper=None):
    """Draw the foot contact forces of one or several runs, one panel per run.

    Parameters
    ----------
    results : QuadrupedResult or sequence of QuadrupedResult
        From :func:`foanalysis.quadruped.run.run_quadruped`.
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
    names = {"pd": "joint PD (kp = 1e3, kd = 1e2)", "fo": "FO impedance (alpha = 1.7)"}
    for a, r in zip(axes, results):
        t, f = r.decimated(output_dt)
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
        title = names.get(r.controller, r.controller)
        if m.get("fell"):
            title += f" - fell at {m['fall_time_s']:.2f} s"
        a.set_title(title)
        a.set_ylabel("foot contact force [N]")
        a.legend(loc="upper right", ncol=6 if paper else 5, fontsize="small")
    axes[-1].set_xlabel("time [s]")
    return fig


def render_quadruped_frames(result, times=(0.0, 0.15, 1.0, 2.0, 3.0), width=480, height=320):
    """Deprecated: use :func:`foanalysis.quadruped.render.render_result_frames`.

    Rendering needs the MuJoCo model, which the plotting layer does not load; this alias forwards
    to the quadruped layer and emits a DeprecationWarning.

    Parameters
    ----------
    result : QuadrupedResult
        A recorded run.
    times : sequence of float
        Requested times (s).
    width, height : int
        Image size in pixels.

    Returns
    -------
    list of (float, ndarray)
    """
    import warnings

    warnings.warn("foanalysis.plotting.quadruped.render_quadruped_frames is deprecated; use "
                  "foanalysis.quadruped.render.render_result_frames", DeprecationWarning, stacklevel=2)
    from ..quadruped.render import render_result_frames

    return render_result_frames(result, times, width, height)


def plot_quadruped_frames(frames, ax=None):
    """Draw pre-rendered frames side by side (drawing only: the caller renders them).

    Parameters
    ----------
    frames : list of (float, ndarray)
        ``(t, rgb image)`` pairs, e.g. from :func:`foanalysis.quadruped.render.render_frames`.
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

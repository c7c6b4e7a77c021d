"""Fig. 11 analogue: vertical foot contact force of the four legs against time, PD vs FO impedance."""
__all__ = ["plot_quadruped_forces", "LEG_COLOURS"]

LEG_COLOURS = {"FL": "C0", "FR": "C1", "RL": "C2", "RR": "C3"}


def plot_quadruped_forces(results, ax=None, output_dt=0.004):
    """Draw the foot contact forces of one or several runs, one panel per run.

    Parameters
    ----------
    results : QuadrupedResult or sequence of QuadrupedResult
        From :func:`foanalysis.quadruped.run.run_quadruped`.
    ax : matplotlib Axes or sequence of Axes, optional
        One Axes per run; a new Figure with stacked panels is made when omitted.
    output_dt : float
        Peak-preserving decimation of the traces (s), as in the JSON output.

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
        title = names.get(r.controller, r.controller)
        if m.get("fell"):
            title += f" - fell at {m['fall_time_s']:.2f} s"
        a.set_title(title)
        a.set_ylabel("foot contact force [N]")
        a.legend(loc="upper right", ncol=5, fontsize="small")
    axes[-1].set_xlabel("time [s]")
    return fig

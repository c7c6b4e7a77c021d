"""Contact-simulation figures (analogues of Fig. 3, 7, 8, 9) drawn from result objects.

Every function draws a :class:`foanalysis.paper.simulation.ContactResult` (or a dict of them, or a
:class:`foanalysis.paper.simulation.SweepResult`) into ``ax=``/new Agg Figures; nothing is computed
here beyond selecting samples.
"""
import numpy as np

__all__ = ["CONTROLLER_STYLE", "plot_contact_force", "plot_force_error", "plot_fig3", "plot_fig7", "plot_fig8",
           "plot_fig9", "plot_sweep"]


# One colour per controller; IO solid, FO dashed with sparse markers, so curves that lie on top of each
# other stay distinguishable.
CONTROLLER_STYLE = {
    "io-ic": dict(color="tab:blue", ls="-", lw=1.4),
    "io-aic": dict(color="tab:red", ls="-", lw=1.4),
    "fuzzy-io-aic": dict(color="tab:orange", ls="-", lw=1.4),
    "fo-ic": dict(color="tab:cyan", ls="--", lw=1.6, marker="o", ms=3.5, markevery=0.08),
    "fo-aic": dict(color="tab:purple", ls="--", lw=1.6, marker="s", ms=3.5, markevery=0.08),
    "fuzzy-fo-aic": dict(color="tab:green", ls="--", lw=1.6, marker="^", ms=3.5, markevery=(0.04, 0.08)),
}


def _new_axes(ax, n=1, figsize=(7.0, 4.0)):
    if ax is not None:
        return ax.figure, [ax] if n == 1 else ax
    from matplotlib.figure import Figure

    fig = Figure(figsize=(figsize[0], figsize[1] * (1 if n == 1 else 0.8 * n)))
    axes = fig.subplots(n, 1, squeeze=False)[:, 0]
    return fig, list(axes)


def _label(result, i, by="controller"):
    if by == "alpha":
        return f"{_controller_label(result.controller[i])} alpha={result.alpha[i]:g}"
    return _controller_label(result.controller[i])


def _controller_label(name):
    """The paper's label of a controller (``fo-aic`` -> ``FO-AIC``), from its one definition."""
    from ..paper.simulation.controllers import CONTROLLERS

    spec = CONTROLLERS.get(name)
    return spec.label if spec is not None else name


def _finish_time_axes(ax, ylabel, title, legend=True):
    """Labels, title, legend and grid shared by the force-against-time panels."""
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=9)
    if legend:
        ax.legend(fontsize=9, ncol=2, loc="best")
    ax.grid(True, alpha=0.3)


def plot_contact_force(result, ax=None, window=None, runs=None, by="controller", title=None):
    """Contact force against time for the selected runs, with the desired force (Fig. 7 style).

    Parameters
    ----------
    result : ContactResult
    ax : Axes, optional
    window : (float, float), optional
        Time window to show (Fig. 7: the contact transient, e.g. (0, 1.5)).
    runs : sequence of int, optional
        Run indices (default: all).
    by : {"controller", "alpha"}
        Legend text.
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax,) = _new_axes(ax)
    t = result.t
    sel = slice(None) if window is None else (t >= window[0]) & (t <= window[1])
    for i in range(len(result)) if runs is None else runs:
        style = CONTROLLER_STYLE.get(result.controller[i], {}) if by == "controller" else {"lw": 1.2}
        ax.plot(t[sel], result.force[i, sel], label=_label(result, i, by), **style)
    ax.plot(t[sel], result.f_d[sel], color="k", ls=(0, (4, 3)), lw=0.9, label="f_d")
    _finish_time_axes(ax, "contact force f_e [N]", title)
    return fig


def plot_force_error(result, ax=None, window=None, runs=None, by="controller", title=None):
    """Force tracking error ``f_e - f_d`` in a window (Fig. 8 style: the steady state).

    Parameters
    ----------
    result : ContactResult
        The runs.
    ax : matplotlib.axes.Axes, optional
        Drawn into; a new Figure is made when omitted.
    window : (float, float), optional
        Time window in s (default: the last 2 s).
    runs : sequence of int, optional
        Run indices (default: all).
    by : {"controller", "alpha"}
        Legend text.
    title : str, optional
        Axes title.
    """
    fig, (ax,) = _new_axes(ax)
    t = result.t
    if window is None:
        window = (max(0.0, t[-1] - 2.0), t[-1])
    sel = (t >= window[0]) & (t <= window[1])
    for i in range(len(result)) if runs is None else runs:
        ax.plot(t[sel], result.force[i, sel] - result.f_d[sel], lw=1.0, label=_label(result, i, by))
    ax.axhline(0.0, color="k", lw=0.8)
    _finish_time_axes(ax, "f_e - f_d [N]", title)
    return fig


def plot_fig7(result, window=(0.0, 1.5)):
    """Fig. 7 analogue: contact force of every controller over the contact transient ``window``.

    Paper: Fig. 7

    Parameters
    ----------
    result : ContactResult
        From :func:`~foanalysis.paper.simulation.compare_controllers`.
    window : (float, float)
        The contact transient, s.
    """
    fig, (ax,) = _new_axes(None, figsize=(8.0, 4.6))
    plot_contact_force(result, ax=ax, window=window,
                       title=f"Fig. 7 analogue: contact transient, {window[0]:g}-{window[1]:g} s")
    ax.legend(fontsize=9, ncol=2, loc="lower right")
    # The FO curves lie within a few newtons of f_d, under each other at full scale: zoom on them.
    fo = [i for i, c in enumerate(result.controller) if c.startswith(("fo", "fuzzy-fo"))]
    if fo:
        ins = ax.inset_axes([0.33, 0.6, 0.36, 0.36])
        t = result.t
        sel = (t >= window[0]) & (t <= window[0] + 0.5 * (window[1] - window[0]))
        for i in fo:
            ins.plot(t[sel], result.force[i, sel], **CONTROLLER_STYLE.get(result.controller[i], {}))
        ins.plot(t[sel], result.f_d[sel], color="k", ls=(0, (4, 3)), lw=0.8)
        lo = min(float(np.min(result.force[i, sel][t[sel] > 0.01])) for i in fo)
        hi = max(float(np.max(result.force[i, sel])) for i in fo)
        ins.set_ylim(lo - 0.5, hi + 0.5)
        ins.set_title("FO controllers, zoomed", fontsize=7)
        ins.tick_params(labelsize=6)
        ins.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def plot_fig8(result, window):
    """Fig. 8 analogue: the force error of each controller over ``window``, one panel each (own y scale),
    so that errors of a few millinewtons are not hidden under offsets of a newton.

    Paper: Fig. 8

    Parameters
    ----------
    result : ContactResult
        From :func:`~foanalysis.paper.simulation.compare_controllers`.
    window : (float, float)
        The steady-state window, s.
    """
    from matplotlib.figure import Figure

    n = len(result)
    cols = 2
    rows = (n + cols - 1) // cols
    fig = Figure(figsize=(9.0, 1.9 * rows + 0.6), layout="constrained")
    axes = fig.subplots(rows, cols, sharex=True, squeeze=False).ravel()
    t = result.t
    sel = (t >= window[0]) & (t <= window[1])
    for i in range(n):
        ax = axes[i]
        style = dict(CONTROLLER_STYLE.get(result.controller[i], {}))
        style.pop("marker", None)
        ax.plot(t[sel], result.force[i, sel] - result.f_d[sel], **style)
        ax.axhline(0.0, color="k", lw=0.7)
        ax.set_title(_label(result, i), fontsize=9)
        ax.set_ylabel("f_e - f_d [N]", fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax in axes[max(0, n - cols):n]:
        ax.set_xlabel("t [s]")
    fig.suptitle(f"Fig. 8 analogue: steady-state force error, {window[0]:g}-{window[1]:g} s (each panel on its own scale)",
                 fontsize=10)
    return fig


_FIG3_DASHES = ("-", (0, (6, 2)), (0, (3, 1.5)), (0, (6, 1.5, 1.5, 1.5)), (0, (1.5, 1.5)), (0, (8, 2, 2, 2, 2, 2)))


def _fig3_width(i, n):
    return 3.2 - 2.2 * i / max(n - 1, 1)


def plot_fig3(results, inset=None):
    """Fig. 3 analogue: ``{"step": r, "slope": r, "sine": r}`` from ``fig3_scenario``, one row each.

    ``inset = (t0, t1)`` adds a zoom panel on that time window (the contact transient, where the
    claim of Fig. 3 lives) beside every row.

    Paper: Fig. 3

    Parameters
    ----------
    results : dict
        ``{"step", "slope", "sine"}`` -> ContactResult, from :func:`~foanalysis.paper.simulation.fig3_scenario`.
    inset : (float, float), optional
        Time window of the zoom panels, s.
    """
    from matplotlib.figure import Figure

    n = len(results)
    cols = 2 if inset is not None else 1
    fig = Figure(figsize=(10.0 if inset is not None else 8.0, 2.9 * n + 0.6), layout="constrained")
    axes = fig.subplots(n, cols, squeeze=False, width_ratios=[2.2, 1] if cols == 2 else None)
    for row, (name, res) in enumerate(results.items()):
        ax = axes[row, 0]
        plot_contact_force(res, ax=ax, by="alpha", title=f"{name} desired force")
        ax.get_legend().remove()
        # the orders' curves lie almost on each other: each its own dash pattern and width (widest first,
        # drawn lowest), so a curve under another still shows at its edges
        for i, line in enumerate(ax.get_lines()[: len(res)]):
            line.set_linestyle(_FIG3_DASHES[i % len(_FIG3_DASHES)])
            line.set_linewidth(_fig3_width(i, len(res)))
            line.set_zorder(2 + i)
        if inset is not None:
            zx = axes[row, 1]
            sel = (res.t >= inset[0]) & (res.t <= inset[1])
            for i, line in enumerate(ax.get_lines()[: len(res)]):
                zx.plot(res.t[sel], res.force[i, sel], color=line.get_color(), lw=_fig3_width(i, len(res)),
                        ls=line.get_linestyle(), zorder=2 + i)
            zx.plot(res.t[sel], res.f_d[sel], color="k", ls=(0, (4, 3)), lw=0.8)
            zx.set_title(f"{name}: first {inset[1] - inset[0]:g} s (contact)", fontsize=9)
            zx.set_xlabel("t [s]")
            zx.grid(True, alpha=0.3)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=9, ncol=4, loc="outside lower center")
    fig.suptitle("Fig. 3 analogue: FO-AIC by order and IO-AIC", fontsize=10)
    return fig


def plot_fig9(results):
    """Fig. 9 analogue: ``{"step": r, "ramp": r}`` from ``fig9_scenario``: one panel per controller and
    stiffness profile (columns), force against f_d, stiffness k_e on a twin axis.

    Paper: Fig. 9

    Parameters
    ----------
    results : dict
        ``{"step", "ramp"}`` -> ContactResult, from :func:`~foanalysis.paper.simulation.fig9_scenario`.
    """
    from matplotlib.figure import Figure

    profiles = list(results)
    n = len(results[profiles[0]])
    fig = Figure(figsize=(10.0, 1.9 * n + 0.8), layout="constrained")
    axes = fig.subplots(n, len(profiles), sharex=True, squeeze=False)
    for j, name in enumerate(profiles):
        res = results[name]
        for i in range(n):
            ax = axes[i, j]
            style = dict(CONTROLLER_STYLE.get(res.controller[i], {}))
            style.pop("marker", None)
            ax.plot(res.t, res.force[i], label=_label(res, i), **style)
            ax.plot(res.t, res.f_d, color="k", ls=(0, (4, 3)), lw=0.8)
            ax.set_ylabel("f_e [N]", fontsize=8)
            ax.set_title(f"{_label(res, i)}, stiffness profile '{name}'", fontsize=8)
            ax.grid(True, alpha=0.3)
            ax2 = ax.twinx()
            ax2.plot(res.t, res.k_e, color="0.55", lw=0.8, ls=":")
            ax2.tick_params(labelsize=6, colors="0.4")
            if j == len(profiles) - 1:
                ax2.set_ylabel("k_e [N/m]", color="0.4", fontsize=7)
        axes[-1, j].set_xlabel("t [s]")
    fig.suptitle("Fig. 9 analogue: force tracking in a high-stiffness environment (dashed: f_d, dotted: k_e)",
                 fontsize=10)
    return fig


def plot_sweep(sweep, ax=None, title=None):
    """Measured growth rate of the force deviation against the swept parameter, with the bounds.

    For a sigma sweep the printed (eq. 20), derived and exact bounds are vertical lines; the
    predicted growth rate ``log(rho)/T`` of the exact ZOH model is drawn for comparison.  Runs that
    diverged (and were stopped) are marked with a cross; unstable runs whose growth rate could not be
    measured (contact lost before the envelope could be fitted) are drawn as triangles on the upper
    edge of the axes, other unstable runs (contact lost or growing, rate measured) as diamonds.  Runs counted stable whose force nevertheless fell to zero (the bilateral spring
    of the ideal-tracking mode: a unilateral contact would have been lost) are ringed, and runs counted
    stable with a sustained oscillation in their last window are squares, so no run is drawn as plainly
    stable that is not.

    Parameters
    ----------
    sweep : SweepResult
        From :func:`~foanalysis.paper.simulation.sweep_stability`.
    ax : matplotlib.axes.Axes, optional
        Drawn into; a new Figure is made when omitted.
    title : str, optional
        Axes title.
    """
    own = ax is None
    fig, (ax,) = _new_axes(ax, figsize=(9.0, 6.4))
    if own:  # room for the legend below the axes
        fig.subplots_adjust(bottom=0.29, top=0.92, left=0.09, right=0.97)
    v = np.asarray(sweep.values)
    colours = {"ideal": "tab:blue", "full": "tab:orange"}
    for mode, d in sweep.modes.items():
        g = np.asarray(d["growth_rate"], dtype=float)
        st = np.asarray(d["stable"], bool)
        div = np.asarray(d["diverged"], bool)
        c = colours.get(mode, "tab:green")
        ok = np.isfinite(g)
        ax.plot(v[ok], g[ok], "-", color=c, lw=1.2, marker=".", ms=4, label=f"simulated ({mode} tracking)")
        m = div & ok
        if m.any():
            ax.plot(v[m], g[m], "x", color=c, ms=7, mew=1.6, label=f"diverged, stopped ({mode})")
        m = ~st & ~div & ok
        if m.any():
            ax.plot(v[m], g[m], "D", color=c, ms=5, mfc="none", mew=1.2,
                    label=f"unstable: contact lost or growing ({mode})")
        m = ~st & ~ok
        if m.any():
            ax.plot(v[m], np.full(m.sum(), 1.0), "^", color=c, ms=6, mfc="none", transform=ax.get_xaxis_transform(),
                    clip_on=False, label=f"unstable, rate not measurable ({mode})")
        lost = st & np.asarray(d.get("contact_lost", np.zeros(v.size)), bool) & ok
        if lost.any():
            ax.plot(v[lost], g[lost], "o", color=c, ms=9, mfc="none", mew=1.3,
                    label=f"counted stable, force fell to zero ({mode}: bilateral spring)")
        osc = st & np.asarray(d.get("oscillating", np.zeros(v.size)), bool) & ok & ~lost
        if osc.any():
            ax.plot(v[osc], g[osc], "s", color=c, ms=6, mfc="none", mew=1.1,
                    label=f"counted stable, sustained oscillation ({mode})")
    if "growth_rate" in sweep.predicted:
        ax.plot(v, sweep.predicted["growth_rate"], color="k", ls=(0, (5, 2)), lw=1.2,
                label="exact ZOH model of the eq. 10 filter, log(rho)/T")
    if sweep.param == "sigma":
        for key, style in (("printed", ":"), ("derived", "--"), ("exact", "-")):
            val = float(np.asarray(sweep.predicted[key]))
            if np.isfinite(val):
                ax.axvline(val, color="tab:red" if key == "printed" else "0.45", ls=style, lw=1.2,
                           label=f"{key} bound {val:.3g}")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel(f"{sweep.param} [-]")
    ax.set_ylabel("growth rate of |f - f_d| [1/s]")
    # padded: the triangles of unmeasurable runs sit on the upper edge
    ax.set_title(title or f"Growth rate of the force deviation against {sweep.param}", fontsize=9, pad=14)
    # the legend below the axes: at page width it stays readable (9 pt) and hides no point
    ax.legend(fontsize=9, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2, framealpha=0.9)
    ax.grid(True, alpha=0.3)
    return fig

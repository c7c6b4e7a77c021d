"""Contact-simulation figures (analogues of Fig. 3, 7, 8, 9) drawn from result objects.

Every function draws a :class:`foanalysis.simulation.ContactResult` (or a dict of them, or a
:class:`foanalysis.simulation.SweepResult`) into ``ax=``/new Agg Figures; nothing is computed
here beyond selecting samples.
"""
import numpy as np

__all__ = ["plot_contact_force", "plot_force_error", "plot_fig3", "plot_fig9", "plot_sweep"]

_LABEL = {"io-ic": "IO-IC", "io-aic": "IO-AIC", "fuzzy-io-aic": "Fuzzy-IO-AIC", "fo-ic": "FO-IC",
          "fo-aic": "FO-AIC", "fuzzy-fo-aic": "Fuzzy-FO-AIC"}


def _new_axes(ax, n=1, figsize=(7.0, 4.0)):
    if ax is not None:
        return ax.figure, [ax] if n == 1 else ax
    from matplotlib.figure import Figure

    fig = Figure(figsize=(figsize[0], figsize[1] * (1 if n == 1 else 0.8 * n)))
    axes = fig.subplots(n, 1, squeeze=False)[:, 0]
    return fig, list(axes)


def _label(result, i, by="controller"):
    if by == "alpha":
        return f"{_LABEL.get(result.controller[i], result.controller[i])} alpha={result.alpha[i]:g}"
    return _LABEL.get(result.controller[i], result.controller[i])


def _finish_time_axes(ax, ylabel, title):
    """Labels, title, legend and grid shared by the force-against-time panels."""
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    ax.legend(fontsize=7, ncol=2)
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

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax,) = _new_axes(ax)
    t = result.t
    sel = slice(None) if window is None else (t >= window[0]) & (t <= window[1])
    for i in range(len(result)) if runs is None else runs:
        ax.plot(t[sel], result.force[i, sel], lw=1.2, label=_label(result, i, by))
    ax.plot(t[sel], result.f_d[sel], "k--", lw=1.0, label="f_d")
    _finish_time_axes(ax, "contact force f_e [N]", title)
    return fig


def plot_force_error(result, ax=None, window=None, runs=None, by="controller", title=None):
    """Force tracking error ``f_e - f_d`` in a window (Fig. 8 style: the steady state)."""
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


def plot_fig3(results):
    """Fig. 3 analogue: ``{"step": r, "slope": r, "sine": r}`` from ``fig3_scenario``, one panel each."""
    fig, axes = _new_axes(None, n=len(results))
    for ax, (name, res) in zip(axes, results.items()):
        plot_contact_force(res, ax=ax, by="alpha", title=f"{name} desired force")
    fig.tight_layout()
    return fig


def plot_fig9(results):
    """Fig. 9 analogue: ``{"step": r, "ramp": r}`` from ``fig9_scenario``, force and stiffness."""
    fig, axes = _new_axes(None, n=len(results))
    for ax, (name, res) in zip(axes, results.items()):
        plot_contact_force(res, ax=ax, title=f"stiffness profile '{name}'")
        ax2 = ax.twinx()
        ax2.plot(res.t, res.k_e, color="0.6", lw=0.8, ls=":")
        ax2.set_ylabel("k_e [N/m]", color="0.4")
    fig.tight_layout()
    return fig


def plot_sweep(sweep, ax=None):
    """Measured growth rate of the force deviation against the swept parameter, with the bounds.

    For a sigma sweep the printed (eq. 20), derived and exact bounds are vertical lines; the
    predicted growth rate ``log(rho)/T`` of the exact ZOH model is drawn for comparison.
    """
    fig, (ax,) = _new_axes(ax)
    v = np.asarray(sweep.values)
    for mode, d in sweep.modes.items():
        g = np.asarray(d["growth_rate"], dtype=float)
        st = np.asarray(d["stable"], bool)
        line, = ax.plot(v, g, "-", lw=1.0, label=f"simulated ({mode})")
        ax.plot(v[~st], g[~st], "x", color=line.get_color())
    if "growth_rate" in sweep.predicted:
        ax.plot(v, sweep.predicted["growth_rate"], "k--", lw=1.0, label="exact ZOH model log(rho)/T")
    if sweep.param == "sigma":
        for key, style in (("printed", ":"), ("derived", "--"), ("exact", "-")):
            val = float(np.asarray(sweep.predicted[key]))
            if np.isfinite(val):
                ax.axvline(val, color="tab:red" if key == "printed" else "tab:gray", ls=style, lw=1.0,
                           label=f"{key} bound {val:.3g}")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel(sweep.param)
    ax.set_ylabel("growth rate of |f - f_d| [1/s]")
    ax.legend(fontsize=7)
    ax.grid(True, alpha=0.3)
    return fig

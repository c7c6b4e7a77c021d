"""Figures of a design study: a stability map over two swept parameters and output histograms.

Both take the data objects of :mod:`foanalysis.studies.summary` (they compute nothing) and an
optional ``ax``; without one they return a new Figure (no pyplot state).
"""
import numpy as np

__all__ = ["plot_study_map", "plot_study_histogram", "plot_split_histogram"]


def _fig_ax(ax, size=(6.0, 4.2)):
    if ax is not None:
        return ax.figure, ax
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    return fig, fig.add_subplot(1, 1, 1)


def _edges(v):
    v = np.asarray(v, float)
    if v.size == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5]) if v[0] == 0 else np.array([0.9 * v[0], 1.1 * v[0]])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate(([v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]))


def _is_log(v):
    """Log axis for positive values spanning a decade or more (a logspace grid, or a list like
    0.005 .. 0.5 that a linear axis would squash)."""
    v = np.asarray(v, float)
    return v.size > 1 and np.all(v > 0) and v.max() / v.min() >= 10.0


def plot_study_map(m, ax=None, labels=None, annotate=False):
    """Draw a :class:`~foanalysis.studies.StudyMap` as a colour map (axes log where the grid is).

    Parameters
    ----------
    m : StudyMap
        From :func:`~foanalysis.studies.summary.stability_map`.
    ax : matplotlib.axes.Axes, optional
        Drawn into; a new Figure is made when omitted.
    labels : dict, optional
        Axis labels (with units) by parameter name; the name itself otherwise.
    annotate : bool
        Write each cell's value in it (a share as a percentage).
    """
    fig, ax = _fig_ax(ax)
    labels = labels or {}
    xl, yl = _is_log(m.x), _is_log(m.y)
    xe = np.exp(_edges(np.log(m.x))) if xl else _edges(m.x)
    ye = np.exp(_edges(np.log(m.y))) if yl else _edges(m.y)
    flag = m.var == "stable"
    mesh = ax.pcolormesh(xe, ye, m.values, cmap="RdYlGn" if flag else "viridis",
                         vmin=0.0 if flag else None, vmax=1.0 if flag else None, shading="flat")
    if xl:
        ax.set_xscale("log")
    if yl:
        ax.set_yscale("log")
    ax.set_xlabel(labels.get(m.x_name, m.x_name))
    ax.set_ylabel(labels.get(m.y_name, m.y_name))
    if annotate:
        for j, yv in enumerate(m.y):
            for i, xv in enumerate(m.x):
                val = m.values[j, i]
                if np.isfinite(val):
                    ax.text(xv, yv, f"{val:.0%}" if flag else f"{val:.3g}", ha="center", va="center", fontsize=9)
    over = ", ".join(m.reduced_over) if m.reduced_over else "nothing"
    names = {"mean": "stable fraction", "min": "stable for every value of the others",
             "max": "stable for some value of the others"}
    label = names[m.reduce] if flag else f"{m.reduce} of {m.var}"
    ax.set_title(f"{label} ({m.reduce} over {over})", fontsize=9)
    fig.colorbar(mesh, ax=ax, label=label)
    return fig


def plot_study_histogram(h, ax=None):
    """Draw a :class:`~foanalysis.studies.StudyHistogram` (bars over its edges).

    Parameters
    ----------
    h : StudyHistogram
        From :func:`~foanalysis.studies.summary.histogram`.
    ax : matplotlib.axes.Axes, optional
        Drawn into; a new Figure is made when omitted.
    """
    fig, ax = _fig_ax(ax)
    ax.stairs(h.counts, h.edges, fill=True, alpha=0.7)
    ax.set_xlabel(h.var)
    ax.set_ylabel("points")
    ax.set_title(f"{h.var}: {int(np.sum(h.counts))} points" + (f", {h.nan} undefined (NaN)" if h.nan else ""),
                 fontsize=9)
    return fig


def plot_split_histogram(edges, counts, n_apart, xlabel, label="stable runs", apart_label="diverged or lost contact",
                         ax=None):
    """A histogram of the runs that finished well, with the runs that did not in a bar of their own.

    A diverged run has no meaningful value of the drawn quantity (its overshoot is where the run stopped),
    so it is never mixed into a bin: it is counted in a separate bar right of the histogram.

    Parameters
    ----------
    edges : array_like
        Bin edges of ``counts``.
    counts : array_like of int
        Runs per bin (the well-finished ones).
    n_apart : int
        Runs drawn apart.
    xlabel : str
        The quantity with its unit (``"overshoot above F_d (N)"``).
    label, apart_label : str
        Legend entries (the counts are appended).
    ax : matplotlib.axes.Axes, optional
        Drawn into; a new Figure is made when omitted.
    """
    fig, ax = _fig_ax(ax)
    edges = np.asarray(edges, float)
    counts = np.asarray(counts)
    ax.stairs(counts, edges, fill=True, alpha=0.7, label=f"{label} ({int(counts.sum())})")
    width = edges[-1] - edges[0]
    x_apart = edges[-1] + 0.12 * width
    ax.bar([x_apart], [n_apart], width=0.08 * width, color="tab:red", alpha=0.8,
           label=f"{apart_label} ({int(n_apart)}), any value")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("runs")
    ax.legend(fontsize=9, loc="upper center")
    return fig


"""Stability-region figure: exact spectral radius with the printed, derived and exact boundaries.

Draws a :class:`foanalysis.paper.regions.StabilityRegion`; computes nothing.
"""
import numpy as np

__all__ = ["BOUNDARY_STYLE", "plot_region"]

# Drawn in this order: the exact boundary underneath, thick, so that the dashed ones stay
# visible where they coincide with it.
BOUNDARY_STYLE = {
    "sampled_exact": dict(color="black", ls="-", lw=3.0, label="exact sampled-data"),
    "derived": dict(color="tab:orange", ls="--", lw=1.6, label="derived (corrected eq. 17-20)"),
    "printed_eq20": dict(color="gold", ls=(0, (2, 1.5)), lw=2.2, label="printed eq. 20"),
}
# the printed eq. 20 line gets a black casing so that it stands out on the red and on the blue side
_CASING = dict(color="black", lw=4.2)


def _casing_effects():
    from matplotlib import patheffects

    return [patheffects.Stroke(linewidth=_CASING["lw"], foreground=_CASING["color"]), patheffects.Normal()]


def plot_region(result, ax=None, onsets=None, operating_point=None, operating_label=None):
    """Draw a stability region: spectral radius map and the three sigma boundaries.

    Parameters
    ----------
    result : StabilityRegion
        From :func:`foanalysis.paper.regions.stability_region`.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new Agg :class:`~matplotlib.figure.Figure` is made when omitted.
    onsets : sequence of (x, y), optional
        Instability onsets found by simulation, overlaid as markers.
    operating_point : (float, float), optional
        The paper's operating point in the plotted coordinates, marked with a star.
    operating_label : str, optional
        Its legend text.

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding the axes.
    """
    from matplotlib.colors import TwoSlopeNorm
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    from ..paper.regions import UNITS

    if ax is None:
        fig = Figure(figsize=(7, 5), layout="constrained")
        ax = fig.add_subplot()
    fig = ax.figure
    rad = np.asarray(result.spectral_radius, dtype=float)
    finite = rad[np.isfinite(rad)]
    lo = min(float(finite.min()), 0.999) if finite.size else 0.9
    hi = max(min(float(finite.max()), 1.2), 1.001) if finite.size else 1.1
    # Diverging map centred on |z| = 1: blue stable, red unstable.
    mesh = ax.pcolormesh(result.x, result.y, np.clip(rad, lo, hi), shading="auto", cmap="RdBu_r",
                         norm=TwoSlopeNorm(vcenter=1.0, vmin=lo, vmax=hi), rasterized=True)
    fig.colorbar(mesh, ax=ax, label="spectral radius max|z| (exact, %s)" % result.method)
    handles = []
    for name, style in BOUNDARY_STYLE.items():
        margin = result.margins.get(name)
        if margin is None:
            continue
        style = dict(style)
        label = style.pop("label")
        if np.nanmin(margin) < 0 < np.nanmax(margin):
            cs = ax.contour(result.x, result.y, margin, levels=[0.0], colors=[style["color"]],
                            linestyles=[style["ls"]], linewidths=[style["lw"]])
            if name == "printed_eq20":
                cs.set(path_effects=_casing_effects())
        else:
            label += " (outside the plot)"
        if name == "printed_eq20":
            style["path_effects"] = _casing_effects()
        handles.append(Line2D([], [], label=label, **style))
    if onsets is not None and len(onsets):
        pts = np.asarray(onsets, dtype=float).reshape(-1, 2)
        handles.append(ax.plot(pts[:, 0], pts[:, 1], "o", mfc="none", mec="lime", mew=1.5, ms=6,
                               label="simulated instability onset")[0])
    if operating_point is not None:
        handles.append(ax.plot([operating_point[0]], [operating_point[1]], marker="*", ms=15, mfc="white", mec="black",
                               mew=1.3, ls="none", label=operating_label or "operating point")[0])
    ax.set_xlabel(UNITS[result.x_name])
    ax.set_ylabel(UNITS[result.y_name])
    fixed = ", ".join(f"{k}={v:g}" for k, v in result.fixed.items())
    ax.set_title(f"Stability of the sampled adaptive loop (eq. 10-11), {result.update}-sample update\n"
                 f"fixed: {fixed}", fontsize=8)
    ax.set_xlim(result.x[0], result.x[-1])
    ax.set_ylim(result.y[0], result.y[-1])
    ax.legend(handles=handles, fontsize=9, loc="best", framealpha=0.85)
    return fig

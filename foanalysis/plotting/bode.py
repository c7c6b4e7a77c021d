"""Bode figures of the exact FO admittance against its approximations (paper Fig. 2 analogue)."""
import numpy as np

__all__ = ["MODEL_STYLE", "plot_bode_comparison", "plot_error_atlas", "plot_effective_parameters"]

# One colour and one line style per model (the single-order figure tells models apart by both);
# in the several-orders figure the colour is the order's and the style the model's.
MODEL_STYLE = {
    "exact": dict(ls="-", lw=2.4, color="black", label="exact FO"),
    "oustaloup": dict(ls="--", lw=1.4, color="tab:blue", label="Oustaloup"),
    "refined_oustaloup": dict(ls=(0, (1, 1.5)), lw=1.8, color="tab:green", marker="^", markevery=0.07, ms=4,
                              label="refined Oustaloup"),
    "beta_mapped": dict(ls="-.", lw=1.6, color="tab:orange", label="beta-mapped (eq. 9)"),
    "eq10": dict(ls=(0, (5, 1, 1, 1, 1, 1)), lw=1.4, color="tab:red", label="eq. 10 filter"),
}
ORDER_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:cyan"]


def plot_bode_comparison(comparisons, fig=None, models=None, reference=None, title=None):
    """Magnitude, phase, and their errors against the exact response, for one or several alphas.

    Paper: Fig. 2

    Parameters
    ----------
    comparisons : BodeComparison or list of BodeComparison
    fig : matplotlib.figure.Figure, optional
        Drawn into (4 stacked axes); a new Figure is made when omitted.
    models : sequence of str, optional
        Models to draw (default: all in the comparison).
    reference : dict, optional
        An extra curve drawn on the magnitude and phase axes, e.g. the integer-order admittance
        (``alpha = 2``, eq. 5) the paper's Fig. 2 compares against: ``{"omega", "mag_db",
        "phase_deg", "label"}``.
    title : str, optional
        Figure title (default: what is compared, with the Oustaloup band when a filter is drawn).

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Both panels of errors mark the error band (shaded, where the error tables are taken) and the
    filter band of the Oustaloup filters (dashed grey lines).
    """
    from matplotlib.figure import Figure

    if not isinstance(comparisons, (list, tuple)):
        comparisons = [comparisons]
    single = len(comparisons) == 1
    if fig is None:
        fig = Figure(figsize=(8.5 if single else 10.5, 10), layout="constrained")
    ax_mag, ax_ph, ax_emag, ax_eph = fig.subplots(4, 1, sharex=True)
    for i, comp in enumerate(comparisons):
        order = np.argsort(comp.omega)
        w = comp.omega[order]
        for name, model in comp.models.items():
            if models is not None and name not in models:
                continue
            style = dict(MODEL_STYLE[name])
            label = style.pop("label")
            if not single:  # colour = order, style = model
                style["color"] = ORDER_COLOURS[i % len(ORDER_COLOURS)]
                style["lw"] = min(style["lw"], 1.6)
                label = f"{label}, alpha={comp.params.alpha:g}"
            ax_mag.semilogx(w, model.mag_db[order], label=label, **style)
            ax_ph.semilogx(w, model.phase_deg[order], **style)
            if name != "exact":
                ax_emag.semilogx(w, model.mag_err_db[order], **style)
                ax_eph.semilogx(w, model.phase_err_deg[order], **style)
    if reference is not None:
        ax_mag.semilogx(reference["omega"], reference["mag_db"], color="0.25", ls=(0, (6, 2)), lw=2.0,
                        label=reference["label"])
        ax_ph.semilogx(reference["omega"], reference["phase_deg"], color="0.25", ls=(0, (6, 2)), lw=2.0)
    comp0 = comparisons[0]
    drawn = [n for n in comp0.models if models is None or n in models]
    with_filters = any(n in ("oustaloup", "refined_oustaloup") for n in drawn)
    if with_filters:  # the filter band only means something where a filter is drawn
        for ax in (ax_mag, ax_ph, ax_emag, ax_eph):
            for edge in comp0.band:
                ax.axvline(edge, color="0.5", lw=0.8, ls="--")
    for ax in (ax_emag, ax_eph):
        ax.axvspan(*comp0.error_band, color="gold", alpha=0.18, lw=0,
                   label=f"error band {comp0.error_band[0]:g}-{comp0.error_band[1]:g} rad/s")
        ax.axhline(0.0, color="0.3", lw=0.6)
        if single:  # symmetric log: errors of 0.01 and of 10 both readable (Oustaloup against refined Oustaloup)
            ax.set_yscale("symlog", linthresh=0.01)
    if with_filters:
        ax_eph.plot([], [], color="0.5", lw=0.8, ls="--",
                    label=f"Oustaloup filter band {comp0.band[0]:g}-{comp0.band[1]:g} rad/s")
    ax_mag.set_ylabel("|Y| (dB re 1 m/N)")
    ax_ph.set_ylabel("phase Y (deg)")
    ax_emag.set_ylabel("magnitude error (dB" + (", symlog)" if single else ")"))
    ax_eph.set_ylabel("phase error (deg" + (", symlog)" if single else ")"))
    ax_eph.set_xlabel("frequency (rad/s)")
    fig.suptitle(title or ("Admittance Y = 1/(m_d s^alpha + b_d (s + rho)): exact vs approximations"
                           + (f" (Oustaloup band {comp0.band[0]:g}-{comp0.band[1]:g} rad/s, N={comp0.order})"
                              if with_filters else "")), fontsize=9)
    handles, labels = ax_mag.get_legend_handles_labels()
    if not single:
        # colour = order and line style = model, one legend entry each (not one per curve: 11 entries at 6 pt
        # were unreadable at page width), below the axes, not over the curves
        from matplotlib.lines import Line2D

        proxies = [Line2D([], [], color=ORDER_COLOURS[i % len(ORDER_COLOURS)], lw=2.5,
                          label=f"alpha = {c.params.alpha:g}") for i, c in enumerate(comparisons)]
        proxies += [Line2D([], [], color="0.2", lw=1.6, ls=MODEL_STYLE[n].get("ls", "-"),
                           label=MODEL_STYLE[n]["label"]) for n in drawn]
        proxies += [h for h, lab in zip(handles, labels) if reference is not None and lab == reference["label"]]
        fig.legend(handles=proxies, fontsize=10, loc="outside lower center", ncol=min(4, len(proxies)))
    else:
        ax_mag.legend(handles, labels, fontsize=9, ncol=2, loc="lower left")
    ax_eph.legend(fontsize=9, loc="lower left")  # the lower left is empty: no curve hidden
    for ax in (ax_mag, ax_ph, ax_emag, ax_eph):
        ax.grid(True, which="both", alpha=0.3)
    return fig


def plot_error_atlas(atlas, fig=None):
    """Max error against alpha and N for each approximation (heat maps).

    Parameters
    ----------
    atlas : ErrorAtlas or dict
        From :func:`foanalysis.paper.comparison.error_atlas`; a dict with its keys (``alpha``, ``order``,
        ``band``, ``error_band``, ``models``) is accepted too.  Models that do not depend on N
        (beta-mapped) are shown as one row repeated.
    fig : matplotlib.figure.Figure, optional
        Drawn into; a new Figure is made when omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    if isinstance(atlas, dict):  # the dict error_atlas returned before ErrorAtlas: same fields
        from types import SimpleNamespace

        atlas = SimpleNamespace(**atlas)
    names = list(atlas.models)
    if fig is None:
        fig = Figure(figsize=(3.2 * len(names), 5.5), layout="constrained")
    axes = fig.subplots(2, len(names), squeeze=False)
    alpha, order = np.asarray(atlas.alpha), np.asarray(atlas.order)
    for j, name in enumerate(names):
        for i, key in enumerate(("mag_db", "phase_deg")):
            ax = axes[i, j]
            data = np.asarray(atlas.models[name][key], dtype=float)
            mesh = ax.pcolormesh(alpha, order, np.log10(np.maximum(data, 1e-6)), shading="nearest", cmap="viridis")
            cb = fig.colorbar(mesh, ax=ax)
            unit = "dB" if key == "mag_db" else "deg"
            cb.set_label(f"log10 of max |{'magnitude' if key == 'mag_db' else 'phase'} error| [{unit}]", fontsize=8)
            ax.set_xlabel("order alpha [-]")
            ax.set_ylabel("filter order N [-]")
            ax.set_title(f"{name}: {'magnitude (dB)' if i == 0 else 'phase (deg)'}", fontsize=8)
    fig.suptitle(f"Max error over {atlas.error_band[0]:g}-{atlas.error_band[1]:g} rad/s "
                 f"(filter band {atlas.band[0]:g}-{atlas.band[1]:g} rad/s)", fontsize=9)
    return fig


def plot_effective_parameters(data, fig=None):
    """Effective mass and damping of the FO impedance against frequency, our reading and the paper's.

    ``data = {"omega": [...], "alpha": [...], "mass": 2-D, "damping": 2-D, "paper_mass": 2-D}``
    (rows per alpha), as built by the report from :mod:`foanalysis.paper.impedance`.

    Paper: eq. 8

    Parameters
    ----------
    data : dict
        ``{"omega", "alpha", "mass", "damping", "paper_mass"}`` as above.
    fig : matplotlib.figure.Figure, optional
        Drawn into; a new Figure is made when omitted.
    """
    from matplotlib.figure import Figure

    if fig is None:
        fig = Figure(figsize=(10, 3.8), layout="constrained")
    ax_m, ax_b, ax_p = fig.subplots(1, 3)
    w = np.asarray(data["omega"])
    for i, a in enumerate(data["alpha"]):
        c = f"C{i}"
        ax_m.loglog(w, np.abs(data["mass"][i]), color=c, label=f"alpha={a:g}")
        ax_b.semilogx(w, data["damping"][i], color=c)
        ax_p.loglog(w, np.abs(data["paper_mass"][i]), color=c)
    ax_m.set_title("effective mass -m_d w^(a-2) cos(a pi/2)", fontsize=8)
    ax_m.set_ylabel("kg")
    ax_b.set_title("effective damping b_d + m_d w^(a-1) sin(a pi/2)", fontsize=8)
    ax_b.set_ylabel("N s/m")
    ax_p.set_title("paper's 'effective mass' m_d w^a sin(a pi/2)", fontsize=8)
    ax_p.set_ylabel("N/m (a stiffness, not a mass)")
    for ax in (ax_m, ax_b, ax_p):
        ax.set_xlabel("frequency (rad/s)")
        ax.grid(True, which="both", alpha=0.3)
    ax_m.legend(fontsize=9)
    return fig

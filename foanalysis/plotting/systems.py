"""Figures of any FO system: Bode (continuous phase), Nyquist, time responses.

Each draws a result object of :mod:`foanalysis.analysis.bode` or
:mod:`foanalysis.time.responses`; nothing is computed here.  python-control's own
``bode_plot``/``nyquist_plot``/``nichols_plot`` take ``G.frequency_response(w)`` directly; these
figures add what they lack for FO systems (the continuous phase anchored at the exact asymptote,
approximation errors, both Nyquist branches of an exact response).
"""
import numpy as np

__all__ = ["plot_system_bode", "plot_nyquist", "nyquist_view", "plot_time_response"]

_APPROX_STYLE = {"oustaloup": dict(ls="--", color="C1", label="Oustaloup"),
                 "refined_oustaloup": dict(ls="-.", color="C2", label="refined Oustaloup")}


def plot_system_bode(bode, fig=None):
    """Magnitude and continuous phase of a :class:`~foanalysis.analysis.bode.SystemBode`.

    Parameters
    ----------
    bode : SystemBode
        From :func:`~foanalysis.analysis.bode.system_bode`.
    fig : matplotlib.figure.Figure, optional
        Drawn into; a new Figure is made when omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    if fig is None:
        fig = Figure(figsize=(7.5, 6), layout="constrained")
    ax_mag, ax_ph = fig.subplots(2, 1, sharex=True)
    w = bode.omega
    ax_mag.semilogx(w, bode.mag_db, color="C0", lw=2.0, label="exact")
    ax_ph.semilogx(w, bode.phase_deg, color="C0", lw=2.0)
    for name, ap in bode.approximations.items():
        style = dict(_APPROX_STYLE.get(name, dict(ls=":", label=name)))
        label = f"{style.pop('label')} (N={ap['order']}, max err {ap['max_mag_err_db']:.2g} dB)"
        ax_mag.semilogx(w, ap["mag_db"], lw=1.2, label=label, **style)
        ax_ph.semilogx(w, ap["phase_deg"], lw=1.2, **style)
    ax_mag.set_ylabel("magnitude (dB)")
    ax_ph.set_ylabel("phase (deg, continuous)")
    ax_ph.set_xlabel("frequency (rad/s)")
    for ax in (ax_mag, ax_ph):
        ax.grid(True, which="both", alpha=0.3)
    ax_mag.legend(loc="best", fontsize="small")
    fig.suptitle(f"Bode of {bode.system}")
    return fig


def nyquist_view(L):
    """Half-width ``R`` of the square view of a Nyquist curve, and whether the curve leaves it.

    The view is what decides the encirclements: -1 and the real-axis crossings within 20 of the
    origin, with 25 % room (at least 2.5).  A low-frequency branch that runs to infinity (an
    integrator) is clipped rather than let it shrink that region to a dot.

    Parameters
    ----------
    L : ndarray of complex
        ``L(j w)`` on the grid.

    Returns
    -------
    (float, bool)
    """
    im = L.imag
    cross = np.flatnonzero(np.sign(im[1:]) * np.sign(im[:-1]) < 0)
    # real part at the crossing, linearly between the two samples around it
    t = im[cross] / (im[cross] - im[cross + 1])
    x = np.abs(L.real[cross] + t * (L.real[cross + 1] - L.real[cross]))
    near = x[x <= 20.0]
    radius = max(2.5, 1.25 * float(near.max())) if near.size else 2.5
    finite = np.abs(L[np.isfinite(L)])
    return radius, bool(finite.size and finite.max() > radius)


def plot_nyquist(nyq, ax=None):
    """Nyquist curve of a :class:`~foanalysis.analysis.nyquist.NyquistResponse`: ``w > 0`` solid,
    ``w < 0`` (the conjugate) dashed, the critical point -1 marked.

    When the curve runs far out (an integrator's low-frequency branch), the axes are clipped to
    the square of :func:`nyquist_view` around the origin (a linear scale, not a compressed one),
    and the figure says so, with the arc at infinity that closes the indented contour.

    Parameters
    ----------
    nyq : NyquistResponse
        From :func:`~foanalysis.analysis.nyquist.nyquist_response`.
    ax : matplotlib.axes.Axes, optional
        Drawn into; a new Figure is made when omitted.
    """
    from matplotlib.figure import Figure

    fig = None
    if ax is None:
        fig = Figure(figsize=(6.5, 6), layout="constrained")
        ax = fig.subplots()
    L = nyq.response
    ax.plot(L.real, L.imag, color="C0", lw=1.6, label="w > 0")
    ax.plot(L.real, -L.imag, color="C0", lw=1.0, ls="--", label="w < 0")
    radius, clipped = nyquist_view(L)
    inside = np.flatnonzero(np.abs(L) <= radius) if clipped else np.arange(L.size)
    mid = int(inside[inside.size // 2]) if inside.size else L.size // 2
    if L.size > 2 and mid + 1 < L.size:
        ax.annotate("", xy=(L.real[mid + 1], L.imag[mid + 1]), xytext=(L.real[mid], L.imag[mid]),
                    arrowprops=dict(arrowstyle="->", color="C0"))
    ax.plot([-1], [0], "r+", ms=12, mew=2, label="-1")
    ax.axhline(0, color="0.7", lw=0.6)
    ax.axvline(0, color="0.7", lw=0.6)
    ax.set_xlabel("Re L(jw)")
    ax.set_ylabel("Im L(jw)")
    enc = "n/a" if nyq.encirclements is None else str(nyq.encirclements)
    title = f"Nyquist of {nyq.system}\nclockwise encirclements of -1: {enc}"
    if nyq.closed_loop_unstable is not None:
        title += f" (closed loop: {nyq.closed_loop_unstable} unstable pole(s))"
    ax.set_title(title, fontsize="medium")
    if clipped:
        ax.set_xlim(-radius, radius)
        ax.set_ylim(-radius, radius)
        ax.set_aspect("equal", adjustable="box")
        note = f"view clipped to |Re|, |Im| <= {radius:.3g} (linear); |L| reaches {np.max(np.abs(L)):.3g}"
        a = getattr(nyq, "integrator_order", 0.0)
        if a:
            note += f"\nw -> 0: closed by a clockwise arc of {a:g} pi at infinity (s^-{a:g} at the origin)"
        ax.text(0.02, 0.02, note, transform=ax.transAxes, fontsize="small", va="bottom", color="0.3")
    ax.legend(loc="best", fontsize="small")
    ax.grid(True, alpha=0.3)
    return fig if fig is not None else ax.figure


def plot_time_response(res, ax=None):
    """``y(t)`` of a time response.

    Parameters
    ----------
    res : SystemTimeResponse or FOTimeResponse
        From :mod:`foanalysis.time.responses` (titled with its kind and system) or
        :func:`foanalysis.time.gl.step_response` / ``forced_response`` (titled ``num / den``).
    ax : matplotlib.axes.Axes, optional
        Drawn into; a new Figure is made when omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    fig = None
    if ax is None:
        fig = Figure(figsize=(7, 4), layout="constrained")
        ax = fig.subplots()
    ax.plot(np.asarray(res.t), np.asarray(res.y), color="C0")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("y")
    if hasattr(res, "system"):
        title = f"{res.kind} response of {res.system}"
    else:  # FOTimeResponse: a num/den pair and an input
        title = f"response of ({res.num}) / ({res.den}) ({res.method})"
    ax.set_title(title, fontsize="medium")
    ax.grid(True, alpha=0.3)
    return fig if fig is not None else ax.figure

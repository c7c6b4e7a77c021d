"""`foanalysis approximate`: an integer-order realisation of an FO system in a band, its error, and a Bode figure.

    foanalysis approximate "1/(s^1.5 + 1)" --method oustaloup --band 0.01,100 --order 5 --json --plot bode.png
    foanalysis approximate "1.2 + 0.8s^-0.9 + 0.3s^0.7" --method matsuda --rolloff 1000

``--json`` keys: ``system``, ``method``, ``band``, ``order``, ``zeros`` and ``poles`` (``[re, im]``
pairs), ``gain``, ``sos`` (analog sections, rows ``b0 b1 b2 a0 a1 a2`` highest power first, ``a0 = 1``),
``max_error_db`` and ``max_error_deg`` (over 200 log-spaced frequencies in the band), ``roll_off``
(what happens above the band; for an improper system the corner of the added poles).
"""

__all__ = ["register", "run"]

# foanalysis.approx.realise.METHODS, spelled here: building the parser must not import numpy (a test
# keeps the two equal)
METHODS = ("oustaloup", "refined_oustaloup", "cfe", "matsuda", "carlson", "charef")


def register(sub):
    """Add the ``approximate`` subcommand to ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand parsers of the ``foanalysis`` parser.
    """
    p = sub.add_parser(
        "approximate",
        help="an integer-order realisation of an FO system in a band: zeros, poles, sections, error, Bode figure",
        description="Approximate SYSTEM (an FO system string) by an integer-order realisation over --band, report "
        "its zeros, poles, gain, second-order sections and its error against the exact response.",
    )
    p.add_argument("system", help='the system, e.g. "1/(s^1.5 + 1)" or "1.2 + 0.8s^-0.9 + 0.3s^0.7"')
    p.add_argument("--method", choices=list(METHODS), default="oustaloup", help="the filter of each s^f "
                   "(default oustaloup)")
    p.add_argument("--band", default="0.01,100", metavar="WB,WH", help="band in rad/s (default 0.01,100)")
    p.add_argument("--order", type=int, default=5, help="N: 2N+1 pairs (Oustaloup, Charef), N pairs (CFE, Matsuda), "
                   "iterations (Carlson) (default 5)")
    p.add_argument("--rolloff", type=float, default=None,
                   help="an improper system's roll-off: real poles at -ROLLOFF rad/s above the band")
    p.add_argument("--pade", type=int, default=None, help="order of a Pade approximant of the delay, if any")
    p.add_argument("--plot", metavar="FILE", default=None, help="Bode figure of exact against realisation, "
                   ".png/.svg/.pdf")
    p.add_argument("--json", action="store_true", help="print the realisation and its error as JSON")
    p.set_defaults(func=run)


def _pairs(roots):
    return [[float(r.real), float(r.imag)] for r in roots]


def _figure(ap, err, path):
    from matplotlib.figure import Figure

    import numpy as np

    from .common import save_figure

    w = np.logspace(np.log10(ap.band[0]) - 1, np.log10(ap.band[1]) + 1, 400)
    exact, real = ap.system.freqresp(w), ap.response(w)
    fig = Figure(figsize=(7, 6), layout="constrained")
    ax_m, ax_p = fig.subplots(2, 1, sharex=True)
    ax_m.semilogx(w, 20 * np.log10(np.abs(exact)), "k-", lw=2.2, label="exact")
    ax_m.semilogx(w, 20 * np.log10(np.abs(real)), "--", color="tab:blue", label=f"{ap.method}, N = {ap.order}")
    ax_p.semilogx(w, np.degrees(np.unwrap(np.angle(exact))), "k-", lw=2.2)
    ax_p.semilogx(w, np.degrees(np.unwrap(np.angle(real))), "--", color="tab:blue")
    for ax in (ax_m, ax_p):
        for edge in ap.band:
            ax.axvline(edge, color="0.6", ls=":", lw=1)
    ax_m.set_ylabel("magnitude [dB]")
    ax_p.set_ylabel("phase [deg]")
    ax_p.set_xlabel("omega [rad/s]")
    ax_m.legend(loc="best")
    ax_m.set_title(f"{ap.system}: {err['max_mag_db']:.3g} dB, {err['max_phase_deg']:.3g} deg over the band")
    save_figure(fig, path)


def run(args):
    """Run ``foanalysis approximate`` with the parsed ``args``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    """
    import numpy as np

    from ..approx.realise import approximate, second_order_sections
    from ..errors import ParameterError
    from ..systems import fotf
    from .common import check_output_path, emit_json, parse_float_list

    band = parse_float_list("band", args.band)
    if len(band) != 2:
        raise ParameterError(f"band must be two numbers WB,WH, got {args.band!r}")
    if args.plot:
        check_output_path("plot", args.plot, (".png", ".svg", ".pdf"))
    G = fotf(args.system)
    kw = {k: v for k, v in (("rolloff", args.rolloff), ("pade", args.pade)) if v is not None}
    ap = approximate(G, args.method, band=tuple(band), order=args.order, **kw)
    err = ap.error(np.logspace(np.log10(ap.band[0]), np.log10(ap.band[1]), 200))
    sos = []
    for b, a in second_order_sections(ap.zeros, ap.poles, ap.gain):
        sos.append([0.0] * (3 - b.size) + [float(v) for v in b] + [0.0] * (3 - a.size) + [float(v) for v in a])
    doc = {"system": str(G), "method": ap.method, "band": list(ap.band), "order": ap.order,
           "zeros": _pairs(ap.zeros), "poles": _pairs(ap.poles), "gain": float(ap.gain), "sos": sos,
           "max_error_db": float(err["max_mag_db"]), "max_error_deg": float(err["max_phase_deg"]),
           "roll_off": ap.roll_off}
    if args.plot:
        _figure(ap, err, args.plot)
    if args.json:
        emit_json(doc)
        return 0
    print(f"{ap.method} realisation of {G} over {ap.band[0]:g}..{ap.band[1]:g} rad/s, order {ap.order}: "
          f"{ap.zeros.size} zeros, {ap.poles.size} poles, gain {ap.gain:.10g}")
    print(f"  error against the exact response: {doc['max_error_db']:.3g} dB, {doc['max_error_deg']:.3g} deg")
    ro = ap.roll_off
    print(f"  above the band: relative degree {ro['relative_degree']}" + (
        f", {ro['poles_added']} pole(s) added at -{ro['corner']:g} rad/s" if ro["poles_added"] else ""))
    for row in sos:
        print("  " + " ".join(f"{v: .10g}" for v in row))
    return 0

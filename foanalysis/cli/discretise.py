"""`foanalysis discretise`: an FO controller at a sample time, its error against the exact response, and code.

    foanalysis discretise "1.2 + 0.8s^-0.9 + 0.3s^0.7" --dt 0.001 --method oustaloup-bilinear --order 5 \\
        --band 0.01,100 --rolloff 1000 --export c --out DIR --json

``--json`` keys: ``method``, ``dt``, ``order``, ``sos`` (rows ``b0 b1 b2 1 a1 a2``), ``num``, ``den``
(the multiplied-out z^-1 coefficients, for reference: run the sections), ``max_error_db``,
``max_error_deg`` and ``band`` (where that error holds), ``stable``; ``error_to_nyquist`` (the same
from the band's low edge to 0.99 pi/dt: ``max_error_db``, ``max_error_deg``, ``omega``); ``memory`` (FIR methods);
``precision`` with ``--precision float32,q7.24`` (each format's error against float64);
``sampled_loop`` with ``--plant P`` (:func:`foanalysis.design.sampled_loop.verify_sampled`: the
controller in the sampled loop with ``P`` through a ZOH; ``sampled`` and ``continuous`` step
information and margins, ``max_deviation``).  ``--export c|python|json --out
DIR`` writes ``DIR/<name>.c`` (``.py``, ``.json``).
"""

__all__ = ["register", "run"]

_SUFFIX = {"c": ".c", "python": ".py", "json": ".json"}
# foanalysis.approx.discretise.DISCRETE_METHODS, spelled here: that module imports numpy, and building
# the parser must not (``foanalysis --help`` starts light; a test keeps the two equal)
METHODS = ("oustaloup-bilinear", "oustaloup-matched", "zoh", "tustin-cfe", "al-alaoui-cfe", "tustin-pse", "euler-pse",
           "gl-fir", "lubich-fir")


def register(sub):
    """Add the ``discretise`` subcommand to ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand parsers of the ``foanalysis`` parser.
    """
    p = sub.add_parser(
        "discretise",
        help="an FO controller at a sample time: second-order sections, the error against the exact response, code",
        description="Discretise CONTROLLER (an FO system string) at --dt, report its frequency-response error "
        "against the exact response over --band and its stability, and export it as C, Python or JSON.",
    )
    p.add_argument("controller", help='the system, e.g. "1.2 + 0.8s^-0.9 + 0.3s^0.7" or "s^0.5"')
    p.add_argument("--dt", type=float, required=True, help="sample time in s")
    p.add_argument("--method", choices=list(METHODS), default="oustaloup-bilinear",
                   help="indirect (oustaloup-bilinear, oustaloup-matched, zoh), direct (CFE / power series of Tustin, "
                   "Al-Alaoui, Euler) or FIR (gl-fir, lubich-fir) (default oustaloup-bilinear)")
    p.add_argument("--order", type=int, default=5, help="Oustaloup N, or the expansion order (default 5)")
    p.add_argument("--band", default=None, metavar="WB,WH", help="band in rad/s below Nyquist pi/dt, e.g. 0.01,100")
    p.add_argument("--rolloff", type=float, default=None,
                   help="an improper controller's roll-off: real poles at -ROLLOFF rad/s above the band")
    p.add_argument("--memory", type=int, default=None,
                   help="taps per power of gl-fir and lubich-fir (the memory length MEMORY*dt s; default 200)")
    p.add_argument("--sections", choices=("paired", "split"), default="paired",
                   help="paired: scipy's zpk2sos second-order sections; split: each real pole in a first-order row "
                   "(robust in float32 and fixed point when poles crowd z = 1) (default paired)")
    p.add_argument("--precision", default=None, metavar="FORMATS",
                   help="run the sections in these formats against float64, e.g. float32,q7.24 (qM.N: M integer, "
                   "N fraction bits, round to nearest, saturate)")
    p.add_argument("--precision-steps", type=int, default=10000, help="samples of the --precision run (default 10000)")
    p.add_argument("--plant", default=None, metavar="P",
                   help="check the controller in the sampled loop with this continuous plant through a ZOH: step "
                   "response and margins against the continuous design")
    p.add_argument("--t-end", type=float, default=None,
                   help="horizon of the --plant check in s (default 20 / the continuous gain crossover)")
    p.add_argument("--substeps", type=int, default=10, help="sub-steps per sample of the --plant check (default 10)")
    p.add_argument("--plot", metavar="FILE", default=None,
                   help="figure of the --plant check: sampled (held steps, samples) against continuous step response, "
                   ".png/.svg/.pdf")
    p.add_argument("--export", choices=sorted(_SUFFIX), default=None, help="write the realisation as code")
    p.add_argument("--out", metavar="DIR", default=None, help="folder of --export (default: the current one)")
    p.add_argument("--name", default="fo_filter", help="identifier of the exported code (default fo_filter)")
    p.add_argument("--json", action="store_true", help="print the realisation and its error as JSON")
    p.set_defaults(func=run)


def run(args):
    """Run ``foanalysis discretise`` with the parsed ``args``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    """
    import os

    import numpy as np
    from scipy.signal import sos2tf

    from ..approx.discretise import discretisation
    from ..approx.export import export
    from ..errors import ParameterError
    from ..systems import fotf
    from .common import emit_json, info, parse_float_list

    band = None
    if args.band is not None:
        band = parse_float_list("band", args.band)
        if len(band) != 2:
            raise ParameterError(f"band must be two numbers WB,WH, got {args.band!r}")
    if args.plot:
        from .common import check_output_path

        if not args.plant:
            raise ParameterError("--plot draws the --plant check: give --plant P")
        check_output_path("plot", args.plot, (".png", ".svg", ".pdf"))
    if args.out and not args.export:
        raise ParameterError("--out names the folder of --export: give --export c|python|json")
    G = fotf(args.controller)
    kw = {} if args.rolloff is None else {"rolloff": args.rolloff}
    if args.memory is not None:
        kw["memory"] = args.memory
    kw["sections"] = args.sections
    d = discretisation(G, args.dt, args.method, order=args.order, band=None if band is None else tuple(band), **kw)
    err = d.error()
    sos = d.sos
    num, den = sos2tf(sos)
    if not d.stable:
        info(f"warning: the realisation is not stable (largest pole modulus {float(np.max(np.abs(d.poles))):.6g})")
    if args.export:
        folder = args.out or "."
        if not os.path.isdir(folder):
            raise ParameterError(f"out must be an existing folder, got {folder!r}")
        path = os.path.join(folder, args.name + _SUFFIX[args.export])
        text = export(d, args.export, name=args.name)
        tmp = path + ".tmp"
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, path)  # written whole or not at all
        info(f"wrote {path}")
    doc = {"method": d.method, "dt": d.dt, "order": d.order, "sos": sos.tolist(), "num": num.tolist(),
           "den": den.tolist(), "max_error_db": float(err["max_mag_db"]), "max_error_deg": float(err["max_phase_deg"]),
           "band": list(d.band), "stable": d.stable}
    if d.memory is not None:
        doc["memory"] = d.memory
    nyq = d.error_to_nyquist()
    doc["error_to_nyquist"] = {"max_error_db": float(nyq["max_mag_db"]), "max_error_deg": float(nyq["max_phase_deg"]),
                               "omega": [float(nyq["omega"][0]), float(nyq["omega"][-1])]}
    if args.precision:
        formats = [f.strip() for f in args.precision.split(",") if f.strip()]
        doc["precision"] = d.precision(n_steps=args.precision_steps, formats=formats)
    check = None
    if args.plant:
        from ..design.sampled_loop import verify_sampled

        check = verify_sampled(d, args.plant, t=args.t_end, substeps=args.substeps)
        doc["sampled_loop"] = check.as_dict()
        if args.plot:
            _figure(check, args.plot)
    if args.json:
        emit_json(doc)
        return 0
    print(f"{d.method} of {G} at dt = {d.dt:g} s, order {d.order}: {len(sos)} {'' if d.sections == 'paired' else 'split '}"
          "second-order sections, "
          f"{'stable' if d.stable else 'NOT stable'}")
    print(f"  error against the exact response over {d.band[0]:g}..{d.band[1]:g} rad/s: "
          f"{doc['max_error_db']:.3g} dB, {doc['max_error_deg']:.3g} deg; up to 0.99 Nyquist "
          f"({doc['error_to_nyquist']['omega'][1]:.4g} rad/s): {doc['error_to_nyquist']['max_error_db']:.3g} dB, "
          f"{doc['error_to_nyquist']['max_error_deg']:.3g} deg")
    if "precision" in doc:
        pr = doc["precision"]
        print(f"  precision over {pr['n_steps']} samples of a {pr['signal']} (peak |y| = {pr['peak']:.6g}):")
        for f in formats:
            r = pr[f]
            print(f"    {f:>8}: max error {r['max_error']:.3g} ({r['relative_error']:.3g} of the peak)"
                  + (f", {r['saturations']} saturations" if r["saturations"] else ""))
    if check is not None:
        _print_check(check)
    for row in sos:
        print("  " + " ".join(f"{v: .10g}" for v in row))
    return 0


def _figure(check, path):
    from matplotlib.figure import Figure

    from .common import save_figure

    fig = Figure(figsize=(7, 4.5), layout="constrained")
    ax = fig.subplots()
    ax.plot(check.t_fine, check.y_continuous, "k-", lw=2, label="continuous design")
    ax.plot(check.t_fine, check.y_fine, "-", color="tab:blue", lw=1.2, label=f"sampled, dt = {check.dt:g} s (ZOH)")
    ax.plot(check.t, check.y, "o", color="tab:blue", ms=3, label="samples")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("y")
    ax.legend(loc="best")
    pm, pmc = check.margins["phase_margin_deg"], check.margins_continuous["phase_margin_deg"]
    ax.set_title(f"{check.discrete.method}, order {check.discrete.order}: PM {pm:.3g} deg sampled, {pmc:.3g} "
                 "continuous" if pm is not None and pmc is not None else
                 f"{check.discrete.method}, order {check.discrete.order}")
    save_figure(fig, path)


def _print_check(check):
    def num(x, unit=""):
        return "none" if x is None else f"{x:.4g}{unit}"

    print(f"  sampled loop with {check.plant} (ZOH, output on dt/{check.substeps}), against the continuous design:")
    rows = (("overshoot %", "Overshoot"), ("settling time s", "SettlingTime"), ("rise time s", "RiseTime"))
    for label, key in rows:
        print(f"    {label:>16}: {num(check.step_info[key])} sampled, {num(check.step_info_continuous[key])} continuous")
    for label, key in (("gain margin", "gain_margin"), ("phase margin deg", "phase_margin_deg"),
                       ("gain crossover", "gain_crossover")):
        print(f"    {label:>16}: {num(check.margins[key])} sampled, "
              f"{num(check.margins_continuous[key])} continuous")
    print(f"    max |y_sampled - y_continuous| = {check.max_deviation:.4g}")

"""`foanalysis bode`: exact FO admittance against Oustaloup, refined Oustaloup, eq. 9 and eq. 10 models."""
import sys

from .common import add_impedance_options, emit_json, info, parse_float_list, save_figure

__all__ = ["register", "run", "save_figure", "check_out"]


def register(sub):
    """Add the ``bode`` subcommand and its options to ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand parsers of the ``foanalysis`` parser.
    """
    from ..paper.params import DEFAULT_BAND, DEFAULT_ORDER

    p = sub.add_parser(
        "bode",
        help="exact FO frequency response against its approximations, with error table and figure",
        description="Bode of the admittance Y = 1/(m_d s^alpha + b_d (s + rho)) (eq. 6), exact (principal "
        "branch) against Oustaloup, refined Oustaloup (b=10, d=9), the beta-mapped model (eq. 9) and the "
        "filter of eq. 10, on one grid. Errors are over the printed grid (or --error-band).",
    )
    p.add_argument("system", nargs="?", default=None,
                   help="optional FO system, e.g. \"1/(0.8s^2.2+0.5s^0.9+1)\": its exact Bode (continuous phase) "
                   "against its Oustaloup and refined Oustaloup approximations (--band, --order). Grammar: "
                   "numbers, s, ^ or ** (orders exact: s^2.2, s^(1/3), s^-0.5), * /, + -, parentheses, "
                   "exp(-L s) for a delay. Without it: the paper's admittance comparison (--alpha)")
    p.add_argument("--alpha", default=None, help="order(s) in (0, 2) of the paper's admittance, comma-separated "
                   "to overlay (default 1.3); not with SYSTEM")
    add_impedance_options(p)
    p.add_argument("--rho", type=float, default=0.0, help="constant damping compensation rho (default 0)")
    p.add_argument("--band", nargs="+", metavar="WB WH", default=DEFAULT_BAND,
                   help=f"Oustaloup band in rad/s, 0 < WB < WH, as two numbers or WB,WH (as discretise takes it; "
                   f"default {DEFAULT_BAND[0]:g} {DEFAULT_BAND[1]:g})")
    p.add_argument("--order", type=int, default=DEFAULT_ORDER,
                   help=f"Oustaloup order N, 1-200 (1-50 with SYSTEM): 2N+1 zero/pole pairs (default {DEFAULT_ORDER})")
    p.add_argument("--omega-min", type=float, default=1e-2, help="grid start, rad/s, 1e-30..1e30 (default 0.01)")
    p.add_argument("--omega-max", type=float, default=1e4, help="grid end, rad/s, 1e-30..1e30 (default 1e4)")
    p.add_argument("--points", type=int, default=400,
                   help="grid points, log-spaced, 2-1000000 (at most 100000 with the figure; default 400)")
    p.add_argument("--omega", default=None, help="explicit frequencies W1,W2,... (rad/s); overrides the grid")
    p.add_argument("--error-band", nargs=2, type=float, metavar=("LO", "HI"), default=None,
                   help="frequencies over which max/RMS errors are taken (default: the whole grid)")
    p.add_argument("--tol-db", type=float, default=1.0, help="magnitude tolerance for the valid range (default 1 dB)")
    p.add_argument("--tol-deg", type=float, default=5.0, help="phase tolerance for the valid range (default 5 deg)")
    p.add_argument("--out", default="bode.png", help="figure file, .png/.svg/.pdf (default bode.png)")
    p.add_argument("--no-plot", action="store_true", help="do not write the figure")
    p.add_argument("--json", action="store_true", help="print the numbers as one JSON document on stdout")
    p.set_defaults(func=run)


def _table(comp):
    lines = [f"alpha = {comp.params.alpha:g}: errors against the exact admittance "
             f"over {comp.error_band[0]:g}-{comp.error_band[1]:g} rad/s",
             f"  {'model':<18} {'max |dB|':>9} {'max |deg|':>10} {'rms dB':>8} {'rms deg':>8}  within {comp.tol_db:g} dB/{comp.tol_deg:g} deg"]
    mx, rms, tol = comp.max_error(), comp.rms_error(), comp.within_tolerance()
    for name in mx:
        rng = tol[name]
        rng_s = f"{rng[0]:.3g}-{rng[1]:.3g} rad/s" if rng else "nowhere"
        lines.append(f"  {name:<18} {mx[name]['mag_db']:9.3g} {mx[name]['phase_deg']:10.3g} "
                     f"{rms[name]['mag_db']:8.3g} {rms[name]['phase_deg']:8.3g}  {rng_s}")
    return "\n".join(lines)


def _num(v, spec):
    """A table number, or 'undefined' where it is not one (a pole on the axis: inf/inf)."""
    import math

    width = "".join(ch for ch in spec.split(".")[0] if ch.isdigit())
    v = float(v)
    return format(v, spec) if math.isfinite(v) else "undefined".rjust(int(width) if width else 0)


def _band(value):
    """``--band`` as a float pair: ``["1", "10"]`` or ``["1,10"]``; a ParseError naming it otherwise."""
    from ..errors import ParseError

    if isinstance(value, tuple):  # the default
        return value
    text = ",".join(value)
    items = parse_float_list("band", text)
    if len(items) != 2:
        raise ParseError(f"band must be two numbers WB WH (or WB,WH) with 0 < WB < WH, got {' '.join(value)!r}")
    return tuple(items)


def check_out(path):
    """Fail before any work on an output path that cannot be written (one line, exit 2).

    Parameters
    ----------
    path : str
        The ``--out`` file.
    """
    from .common import check_output_path

    check_output_path("out", path, (".png", ".svg", ".pdf"))


def run(args):
    """Run ``foanalysis bode`` with the parsed ``args``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    """
    import numpy as np

    from ..errors import check_range
    from ..paper.comparison import compare_bode, frequency_grid
    from ..paper.params import ImpedanceParams

    args.band = _band(args.band)
    if not args.no_plot:
        check_out(args.out)
        from ..limits import check_plot_points

        check_plot_points("points", args.points if args.omega is None else 0)
    if args.system is not None:
        return _run_system(args)
    alphas = parse_float_list("alpha", repr(ImpedanceParams().alpha) if args.alpha is None else args.alpha)
    for a in alphas:
        check_range("alpha", a, 0, 2, why="for bode")
    if args.omega is not None:
        import warnings

        ignored = [f"--{k.replace('_', '-')}" for k, d in (("omega_min", 1e-2), ("omega_max", 1e4), ("points", 400))
                   if getattr(args, k) != d]
        if ignored:
            warnings.warn(f"{', '.join(ignored)} not used: --omega gives the frequencies")
        omega = np.asarray(parse_float_list("omega", args.omega))
    else:
        omega = frequency_grid(args.omega_min, args.omega_max, args.points)
    comps = []
    for a in alphas:
        params = ImpedanceParams(m_d=args.m_d, b_d=args.b_d, alpha=a, rho=args.rho)
        comps.append(compare_bode(params, omega, band=tuple(args.band), order=args.order,
                                  error_band=tuple(args.error_band) if args.error_band else None,
                                  tol_db=args.tol_db, tol_deg=args.tol_deg))
    out = sys.stderr if args.json else sys.stdout
    for comp in comps:
        for note in comp.notes:
            info(f"note: {note}")
        out.write(_table(comp) + "\n")
    if not args.no_plot:
        from ..plotting.bode import plot_bode_comparison

        fig = plot_bode_comparison(comps)
        save_figure(fig, args.out)
    if args.json:
        docs = [c.as_dict() for c in comps]
        emit_json(docs[0] if len(docs) == 1 else docs)
    return 0


def _run_system(args):
    """`bode SYSTEM`: exact response of any FO system against its approximations."""
    import numpy as np

    from ..analysis.bode import system_bode
    from ..errors import ParameterError
    from ..paper.comparison import frequency_grid
    from ..systems import fotf

    if args.alpha is not None:
        raise ParameterError("--alpha selects the paper's admittance; it cannot be combined with a SYSTEM")
    from ..paper.params import PAPER_DEFAULT as P

    for flag, value, default in (("--m-d", args.m_d, P.m_d), ("--b-d", args.b_d, P.b_d), ("--rho", args.rho, P.rho)):
        if value != default:
            raise ParameterError(f"{flag} belongs to the paper's admittance; it has no meaning with a SYSTEM")
    # Checked here, not left to system_bode's per-method notes: those are for systems a method does
    # not fit (delays, integer orders); a bad --band or --order is the user's, and exits 2 as in
    # the paper mode.  50 is the bound of approx.realise.approximate.
    from ..approx.oustaloup import check_band
    from ..errors import check_int

    check_band(*args.band)
    check_int("order", args.order, lo=1, hi=50)
    g = fotf(args.system)
    if args.omega is not None:
        omega = np.asarray(parse_float_list("omega", args.omega))
    else:
        omega = frequency_grid(args.omega_min, args.omega_max, args.points)
    bode = system_bode(g, omega, approximations=("oustaloup", "refined_oustaloup"),
                       band=tuple(args.band), order=args.order)
    out = sys.stderr if args.json else sys.stdout
    for note in bode.notes:
        info(f"note: {note}")
    out.write(f"Bode of {g} over {bode.omega[0]:g}-{bode.omega[-1]:g} rad/s ({bode.omega.size} points)\n")
    for name, ap in bode.approximations.items():
        out.write(f"  {name:<18} N={ap['order']} band {ap['band'][0]:g}-{ap['band'][1]:g} rad/s: max error "
                  f"{_num(ap['max_mag_err_db'], '.3g')} dB / {_num(ap['max_phase_err_deg'], '.3g')} deg\n")
    k = max(1, bode.omega.size // 8)
    out.write(f"  {'omega':>12} {'mag dB':>10} {'phase deg':>10}\n")
    for i in list(range(0, bode.omega.size, k)):
        out.write(f"  {bode.omega[i]:12.4g} {_num(bode.mag_db[i], '10.4f')} {_num(bode.phase_deg[i], '10.3f')}\n")
    if not (np.all(np.isfinite(bode.mag_db)) and all(np.isfinite(float(ap["max_mag_err_db"]))
                                                     for ap in bode.approximations.values())):
        out.write("  undefined: the grid meets a pole on the imaginary axis (|G| infinite there)\n")
    if not args.no_plot:
        fig = bode.plot()
        save_figure(fig, args.out)
    if args.json:
        emit_json(bode.as_dict())
    return 0

"""`foanalysis stability`: bounds on sigma (eq. 20, corrected, exact sampled-data), regions, FO test.

``foanalysis stability [options]`` prints the bounds; ``foanalysis stability region`` draws a
stability region; ``foanalysis stability fo "POLY"`` tests an FO pseudo-polynomial.  The shared
options work before or after the sub-command: the sub-parsers declare them again with
``default=argparse.SUPPRESS`` so that a value given before the sub-command is not overwritten.
"""
import argparse
import sys
import warnings

from ..paper.params import PAPER_DEFAULT, PAPER_SCENARIO
from .common import add_deprecated_alias, deprecation_note, emit_json, info, save_figure

__all__ = ["register", "run"]

_REGION_DEFAULT_OUT = "stability_region.png"
# Copies of foanalysis.paper.regions.VARIABLES / DEFAULT_RANGES (a test keeps them equal): the parser
# is built without importing numpy.  "T" is the deprecated name of "dt" (still accepted, with a note).
_VARIABLES = ("sigma", "beta", "dt", "m_d", "b_d", "k_e")
_RANGES_HELP = "sigma 0..0.5, beta 0.02..0.98, dt 0.0005..0.02, m_d 0.1..5, b_d 5..200, k_e 500..50000"


# Defaults of the model options (an axis of a region given a value different from these is a conflict).
_MODEL_DEFAULTS = {"sigma": None, "beta": PAPER_DEFAULT.beta, "dt": PAPER_SCENARIO.dt, "m_d": PAPER_DEFAULT.m_d,
                   "b_d": PAPER_DEFAULT.b_d, "k_e": PAPER_SCENARIO.k_e}


def _add_shared(p, suppress):
    """Model parameters, --json and --out (defaults only on the top-level parser)."""

    def d(value):
        return argparse.SUPPRESS if suppress else value

    g = p.add_argument_group("model (paper Sec. 4.1 defaults)")
    g.add_argument("--sigma", type=float, default=d(None),
                   help="update rate sigma of eq. 11: evaluated against the bounds (warns above one); "
                   "the fixed value of a region whose axes do not include sigma (default 0.05 there)")
    m = _MODEL_DEFAULTS
    g.add_argument("--beta", type=float, default=d(m["beta"]), help=f"beta = alpha - 1 in (0, 1) (default {m['beta']:g})")
    g.add_argument("--dt", type=float, default=d(m["dt"]),
                   help=f"sample period in s, the paper's T (default {m['dt']:g}; --T: deprecated)")
    add_deprecated_alias(g, "--T", "--dt", dest="dt", type=float)
    g.add_argument("--m-d", type=float, default=d(m["m_d"]), help=f"desired mass m_d (default {m['m_d']:g})")
    g.add_argument("--b-d", type=float, default=d(m["b_d"]), help=f"desired damping b_d in N s/m (default {m['b_d']:g})")
    g.add_argument("--k-e", type=float, default=d(m["k_e"]), help=f"environment stiffness k_e in N/m (default {m['k_e']:g})")
    p.add_argument("--json", action="store_true", default=d(False),
                   help="print the numbers as one JSON document on stdout (text goes to stderr)")
    p.add_argument("--out", default=d(None),
                   help="figure file (.png/.svg/.pdf): the region (region: default "
                   f"{_REGION_DEFAULT_OUT}); without a sub-command, a sigma-beta region at the given parameters")


def register(sub):
    """Add the ``stability`` subcommand and its options to ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand parsers of the ``foanalysis`` parser.
    """
    p = sub.add_parser(
        "stability",
        help="bounds on sigma (printed eq. 20, corrected, exact sampled-data), stability regions, FO test",
        description="Without a sub-command: the upper bounds on the update rate sigma of eq. 11 for one "
        "parameter set: printed eq. 20, the corrected derivation (same S ~ (1-Ts)/(Ts) approximation), "
        "the exact sampled-data bound (ZOH, eq. 11 from the previous sample) and every discretisation "
        "variant. Sign convention: e_f = f_e - f_d, f_e = -k_e e, c = f_d - f_e.",
    )
    _add_shared(p, suppress=False)
    p.set_defaults(func=run, stability_job=None)
    jobs = p.add_subparsers(dest="stability_job", metavar="[{region,fo}]", title="optional sub-job")
    ranges = _RANGES_HELP
    r = jobs.add_parser(
        "region", help="stability region over two parameters, with the three boundaries",
        description="Exact spectral radius on a grid over two of sigma, beta, dt, m_d, b_d, k_e (the others "
        "fixed by the model options), with the boundaries of the printed eq. 20, the corrected derivation "
        f"and the exact sampled-data analysis. Default ranges: {ranges}.",
    )
    r.add_argument("--x", default="sigma", choices=_VARIABLES + ("T",), metavar="{" + ",".join(_VARIABLES) + "}",
                   help="x-axis parameter (default sigma)")
    r.add_argument("--y", default="beta", choices=_VARIABLES + ("T",), metavar="{" + ",".join(_VARIABLES) + "}",
                   help="y-axis parameter (default beta)")
    r.add_argument("--x-range", nargs=2, type=float, metavar=("A", "B"), default=None,
                   help="x-axis limits (default: the parameter's range above)")
    r.add_argument("--y-range", nargs=2, type=float, metavar=("C", "D"), default=None,
                   help="y-axis limits (default: the parameter's range above)")
    r.add_argument("--points", type=int, default=200, help="grid points per axis, 2-2000 (at most 1000 with the figure; default 200)")
    r.add_argument("--method", default="zoh", choices=("zoh", "tustin", "backward_euler", "forward_euler"),
                   help="discretisation of the exact model (default zoh)")
    r.add_argument("--update", default="previous", choices=("previous", "current"),
                   help="force error sample used by eq. 11 (default previous, as printed)")
    r.add_argument("--no-plot", action="store_true", help="do not write the figure")
    _add_shared(r, suppress=True)
    f = jobs.add_parser(
        "fo", help="exact stability test of an FO pseudo-polynomial (Matignon + argument principle)",
        description='Stability of P(s) = sum a_k s^alpha_k, e.g. "0.8s^2.2 + 0.5s^0.9 + 1" (a bare s is s^1, '
        "a constant is s^0; orders are non-negative, integer or decimal, kept exact). Put -- before a "
        "polynomial that starts with a minus sign.",
    )
    f.add_argument("poly", help='FO pseudo-polynomial, e.g. "m s^1.3 + 44 s + 8000"')
    _add_shared(f, suppress=True)


def _model(args):
    return {"beta": args.beta, "dt": args.dt, "m_d": args.m_d, "b_d": args.b_d, "k_e": args.k_e}


def _with_old_keys(params):
    """A JSON ``params`` object with the deprecated key ``"T"`` beside ``"dt"`` (for existing readers)."""
    return {**params, "T": params["dt"]} if "dt" in params else dict(params)


def _at_sigma(sigma, bounds):
    from ..errors import StabilityWarning, check_positive
    from ..paper.regions import variant_key
    from ..paper.sampled_data import METHODS, UPDATES, spectral_radius

    sigma = check_positive("sigma", sigma, allow_zero=True)
    p = bounds.params
    radius = {
        variant_key(m, u): float(spectral_radius(sigma, p["beta"], p["dt"], p["m_d"], p["b_d"], p["k_e"], m, u))
        for u in UPDATES
        for m in METHODS
    }
    exceeded = bounds.exceeded_by(sigma)
    if exceeded:
        names = ", ".join(f"{n} = {getattr(bounds, n):.6g}" for n in exceeded)
        verdict = "unstable" if "sampled_exact" in exceeded else "still stable"
        warnings.warn(f"sigma = {sigma:g} is at or above the bound(s) {names}; the exact sampled-data "
                      f"loop (zoh) is {verdict} (spectral radius {radius['zoh']:.6g})", StabilityWarning)
    return {"sigma": sigma, "spectral_radius": radius, "stable_zoh": radius["zoh"] < 1.0,
            "exceeds": exceeded}


def _bounds_text(doc):
    b = doc["sigma_bound"]
    lines = ["upper bound on sigma (stable for 0 < sigma < bound):",
             f"  printed eq. 20                 {b['printed_eq20']:.6g}",
             f"  derived (corrected eq. 17-20)  {b['derived']:.6g}",
             f"  exact sampled-data (zoh)       {b['sampled_exact']:.6g}",
             "  by discretisation (eq. 11 update from the previous / current sample):"]
    for key in ("zoh", "tustin", "backward_euler", "forward_euler"):
        lines.append(f"    {key:<15} {b['by_discretisation'][key]:10.6g} / {b['by_discretisation'][key + '_current']:.6g}")
    lines.append("  continuous approximations of S(s) = sum e^{-nTs} (Routh):")
    for key, val in b["s_domain"].items():
        lines.append(f"    {key:<25} {val:.6g}")
    if "at_sigma" in doc:
        a = doc["at_sigma"]
        lines.append(f"sigma = {a['sigma']:g}: spectral radius (zoh) {a['spectral_radius']['zoh']:.6g} -> "
                     f"{'stable' if a['stable_zoh'] else 'UNSTABLE'}")
    return "\n".join(lines)


def _run_bounds(args):
    from ..paper.regions import sigma_bounds
    from .common import check_output_path

    if args.out:
        check_output_path("out", args.out, (".png", ".svg", ".pdf"))
    bounds = sigma_bounds(**_model(args))
    d = bounds.as_dict()
    doc = {"params": d.pop("params"), "sigma_bound": d,
           "paper_approximation": "S ~ (1-Ts)/(Ts) is 1/(z-1) under the backward-Euler map z^-1 = 1 - Ts; "
           "the true Laurent series is 1/(Ts) - 1/2 + Ts/12 - ... (Tustin keeps the -1/2)"}
    if args.sigma is not None:
        doc["at_sigma"] = _at_sigma(args.sigma, bounds)
    doc["notes"] = ["a bound of 0 means no sigma > 0 is stable (the loop is unstable already as sigma -> 0+); "
                    "null (JSON) / inf (text) means no loss of stability up to sigma = 1e6"]
    if d["sampled_exact"] == 0.0:
        import warnings

        from ..errors import StabilityWarning

        warnings.warn("the exact sampled-data loop (zoh) is unstable for every sigma > 0 at these parameters "
                      "(sampled_exact = 0)", StabilityWarning)
    (sys.stderr if args.json else sys.stdout).write(_bounds_text(doc) + "\n")
    if args.out:
        from ..plotting.stability import plot_region
        from ..paper.regions import stability_region

        fixed = dict(_model(args))
        fixed.pop("beta")
        save_figure(plot_region(stability_region("sigma", "beta", **fixed)), args.out)
        doc["out"] = args.out
    if args.json:
        emit_json(doc)
    return 0


def _run_region(args):
    from ..errors import ParameterError
    from ..paper.regions import stability_region
    from .common import check_output_path

    for role in ("x", "y"):
        if getattr(args, role) == "T":
            deprecation_note(f"--{role} T", f"--{role} dt")
            setattr(args, role, "dt")
    given = dict(_model(args), sigma=args.sigma)
    for axis in (args.x, args.y):
        if given.get(axis) is not None and given[axis] != _MODEL_DEFAULTS.get(axis):
            raise ParameterError(f"{axis} must not be given when it is an axis of the region (--x {args.x} --y "
                                 f"{args.y}), got {axis} = {given[axis]:g}; set its range with --x-range/--y-range")
    if not args.no_plot:
        from ..limits import MAX_REGION_PLOT_POINTS, check_plot_points

        check_output_path("out", args.out or _REGION_DEFAULT_OUT, (".png", ".svg", ".pdf"))
        check_plot_points("points", args.points, MAX_REGION_PLOT_POINTS, 620.0 * args.points, 2000)
    elif args.out:
        raise ParameterError(f"out must not be given with --no-plot (no figure is written), got {args.out!r}")
    fixed = dict(_model(args))
    if args.sigma is not None:
        fixed["sigma"] = args.sigma
    for axis in (args.x, args.y):
        fixed.pop(axis, None)
    res = stability_region(args.x, args.y, x_range=args.x_range, y_range=args.y_range, points=args.points,
                           method=args.method, update=args.update, **fixed)
    info(f"region {args.x} x {args.y}: {res.spectral_radius.size} points, stable fraction "
         f"{float(res.stable.mean()):.3f} ({args.method}, {args.update}-sample update; fixed "
         + ", ".join(f"{k}={v:g}" for k, v in res.fixed.items()) + ")")
    out = None
    if not args.no_plot:
        from ..plotting.stability import plot_region

        out = args.out or _REGION_DEFAULT_OUT
        save_figure(plot_region(res), out)
    if args.json:
        emit_json({"params": _with_old_keys(res.fixed), "region": res.as_dict(), "out": out})
    return 0


def _run_fo(args):
    from ..systems.stability import fo_stability

    if args.out:
        warnings.warn("--out is not used by 'stability fo' (it writes no figure); ignored")
    given = dict(_model(args), sigma=args.sigma)
    unused = [k for k, v in given.items() if v is not None and v != _MODEL_DEFAULTS[k]]
    if unused:
        warnings.warn(f"--{unused[0].replace('_', '-')} is not used by 'stability fo' (it tests the polynomial "
                      "as given); ignored")
    res = fo_stability(args.poly)
    doc = res.as_dict()
    text = (f"{doc.get('polynomial', args.poly)}: {'STABLE' if doc['stable'] else 'UNSTABLE'} "
            f"(method {doc.get('method')}, commensurate order {doc.get('commensurate_order')})")
    (sys.stderr if args.json else sys.stdout).write(text + "\n")
    if args.json:
        emit_json(doc)
    return 0


def run(args):
    """Run ``foanalysis stability`` with the parsed ``args``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    """
    job = getattr(args, "stability_job", None)
    if job == "region":
        return _run_region(args)
    if job == "fo":
        return _run_fo(args)
    return _run_bounds(args)

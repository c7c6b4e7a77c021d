"""`foanalysis nyquist "SYSTEM" --out F.png`: Nyquist curve of an FO open loop on its exact response."""
from .margins import SYSTEM_HELP

__all__ = ["register", "run"]


def register(sub):
    """Add the ``nyquist`` subcommand and its options to ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand parsers of the ``foanalysis`` parser.
    """
    p = sub.add_parser(
        "nyquist",
        help="Nyquist curve of an FO open loop (exact response), with the encirclements of -1",
        description="Nyquist curve L(jw) of an FO system on a log grid (w > 0 solid, w < 0 dashed), the "
        "critical point -1 and the net clockwise encirclements of the contour indented around an (FO) "
        "integrator at s = 0, with the closed loop's unstable poles Z = N + P; the figure is clipped to "
        "the region around -1 when the curve runs far out.",
    )
    p.add_argument("system", help=SYSTEM_HELP)
    p.add_argument("--omega-range", nargs=2, type=float, metavar=("LO", "HI"), default=None,
                   help="frequency range, rad/s (default: the corners of L widened by 3 decades)")
    p.add_argument("--points", type=int, default=2000, help="log-spaced frequencies (default 2000)")
    p.add_argument("--out", default="nyquist.png", help="figure file, .png/.svg/.pdf (default nyquist.png)")
    p.add_argument("--no-plot", action="store_true", help="do not write the figure")
    p.add_argument("--json", action="store_true", help="print the numbers as one JSON document on stdout")
    p.set_defaults(func=run)


def run(args):
    """Run ``foanalysis nyquist`` with the parsed ``args``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    """
    import numpy as np

    from ..analysis.nyquist import nyquist_response
    from ..errors import check_int, check_pair, check_positive
    from ..systems import fotf
    from .bode import check_out
    from .common import save_figure
    from .common import emit_json, info

    if not args.no_plot:
        check_out(args.out)
    points = check_int("points", args.points, lo=10, hi=1_000_000)
    g = fotf(args.system)
    omega = None
    if args.omega_range:
        lo, hi = check_pair("omega-range", args.omega_range, ordered=True,
                            message="{name} must have 0 < LO < HI, got {lo:g} {hi:g}")
        check_positive("omega-range", lo)
        omega = np.logspace(np.log10(lo), np.log10(hi), points)
    nyq = nyquist_response(g, omega=omega, points=points)
    if not args.no_plot:
        save_figure(nyq.plot(), args.out)
    if args.json:
        emit_json(nyq.as_dict())
        return 0
    line = (f"Nyquist of {g}: {nyq.omega.size} frequencies {nyq.omega[0]:.3g}-{nyq.omega[-1]:.3g} rad/s; "
            f"clockwise encirclements of -1: {'n/a' if nyq.encirclements is None else nyq.encirclements}")
    if nyq.integrator_order:
        line += f" (contour indented at s = 0: arc of {nyq.integrator_order:g} pi at infinity)"
    if nyq.closed_loop_unstable is not None:
        line += (f"; open-loop unstable poles {nyq.open_loop_unstable}, closed loop "
                 f"{'stable' if nyq.closed_loop_unstable == 0 else f'{nyq.closed_loop_unstable} unstable poles'}")
    print(line)
    return 0

"""`foanalysis margins "SYSTEM"`: gain/phase/delay margins, sensitivity peaks, bandwidth and norms.

    foanalysis margins "2*exp(-0.3s)/(1.5s^0.8 + 1)" [--omega-range LO HI] [--json]
"""
import math

__all__ = ["register", "run", "SYSTEM_HELP"]

SYSTEM_HELP = ("an FO system, e.g. \"2*exp(-0.3s)/(1.5s^0.8 + 1)\". Grammar: numbers (2, .5, 1e-3), s, "
               "^ or ** (orders exact: s^2.2, s^(1/3), s^-0.5 = 1/s^0.5), * and /, + and -, parentheses, "
               "exp(-L s) for a delay of L seconds; a factor next to another multiplies (0.8s^2.2)")


def register(sub):
    """Add the ``margins`` subcommand and its options to ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand parsers of the ``foanalysis`` parser.
    """
    p = sub.add_parser(
        "margins",
        help="stability margins of an FO open loop on its exact response",
        description="Every gain and phase crossover of the open loop L in a frequency range, found on the "
        "exact response (grid bracketing, then Brent); gain margin (closest to 1), phase margin (smallest), "
        "delay margin, peak sensitivity Ms = max|1/(1+L)|, Mt = max|L/(1+L)|, closed-loop bandwidth (-3 dB), "
        "and the H-infinity and H2 norms of L. 'stable' is the closed loop L/(1+L). A margin that does "
        "not exist is null in --json, with the reason on stderr.",
    )
    p.add_argument("system", help=SYSTEM_HELP)
    p.add_argument("--omega-range", nargs=2, type=float, metavar=("LO", "HI"), default=None,
                   help="frequencies searched, rad/s (default: the corners of L widened by 3 decades)")
    p.add_argument("--json", action="store_true", help="print the numbers as one JSON document on stdout")
    p.set_defaults(func=run)


def _fmt(x, unit=""):
    if x is None:
        return "none"
    if isinstance(x, float) and math.isinf(x):
        return "inf"
    if isinstance(x, float) and math.isnan(x):
        return "undefined"
    return f"{x:.6g}{unit}"


def run(args):
    """Run ``foanalysis margins`` with the parsed ``args``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    """
    from ..analysis.margins import stability_margins
    from ..systems import fotf
    from .common import emit_json, info

    g = fotf(args.system)
    m = stability_margins(g, omega_range=tuple(args.omega_range) if args.omega_range else None)
    doc = m.as_dict()
    for key, why in m.reasons.items():
        info(f"note: {key}: {why}")
    if args.json:
        emit_json(doc)
        return 0
    print(f"open loop L = {g}")
    verdict = "undecided" if m.stable is None else ("stable" if m.stable else "UNSTABLE")
    print(f"  closed loop L/(1+L): {verdict}")
    print(f"  gain margin   {_fmt(m.gain_margin)} ({_fmt(m.gain_margin_db, ' dB')}) at {_fmt(m.phase_crossover, ' rad/s')}")
    print(f"  phase margin  {_fmt(m.phase_margin_deg, ' deg')} at {_fmt(m.gain_crossover, ' rad/s')}")
    print(f"  delay margin  {_fmt(m.delay_margin, ' s')}")
    print(f"  Ms = {_fmt(m.peak_sensitivity)}, Mt = {_fmt(m.peak_complementary_sensitivity)}, "
          f"bandwidth {_fmt(m.bandwidth, ' rad/s')}")
    print(f"  ||L||_inf = {_fmt(m.hinf_norm)}, ||L||_2 = {_fmt(m.h2_norm)}")
    print(f"  gain crossovers (rad/s): {', '.join(f'{w:.6g}' for w in m.gain_crossovers) or 'none'}")
    pcs = m.phase_crossovers
    more = f" ... ({len(pcs)} in all)" if len(pcs) > 8 else ""
    print(f"  phase crossovers (rad/s): {', '.join(f'{w:.6g}' for w in pcs[:8]) or 'none'}{more}")
    print(f"  searched {m.omega_range[0]:.3g}-{m.omega_range[1]:.3g} rad/s")
    return 0

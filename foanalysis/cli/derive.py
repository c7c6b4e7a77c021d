"""`foanalysis derive`: the paper's derivation chain eq. 1-20 regenerated with sympy, with errata."""
import sys

from .common import emit_json

__all__ = ["register", "run"]


def register(sub):
    """Add the ``derive`` subcommand and its options to ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand parsers of the ``foanalysis`` parser.
    """
    p = sub.add_parser(
        "derive",
        help="symbolic derivation of eq. 1-20 (printed vs derived), Routh table, sigma bounds, errata",
        description="Regenerates the paper's stability derivation (eq. 10-20) and the preliminary claims "
        "(eq. 1-9) with sympy: each printed equation beside our derivation, agrees or differs and why; the Routh "
        "table of the corrected characteristic polynomial; the sigma bound as printed (eq. 20) and as derived, at "
        "the Sec. 4.1 values for k_e = 7200, 8000, 8800, with variants; the errata. Sign convention: "
        "e_f = f_e - f_d, f_e = -k_e e, c = f_d - f_e.",
    )
    out = p.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="print everything as one JSON document on stdout")
    out.add_argument("--markdown", action="store_true",
                     help="print the derivation as markdown (mathtext/GitHub-compatible LaTeX) on stdout")
    p.set_defaults(func=run)


def _text(res):
    lines = ["Derivation of eq. 1-20 (sign convention: " + res["conventions"]["force_error"] + "; "
             + res["conventions"]["environment"] + "; " + res["conventions"]["c_and_r"] + ")", ""]
    for st in res["steps"]:
        lines.append(f"eq. {st['equation']:>2}  {'agrees ' if st['agrees'] else 'DIFFERS'}  [{st['kind']}] {st['title']}")
        if not st["agrees"]:
            lines.append(f"        printed: {st['printed'][:160]}")
            lines.append(f"        derived: {st['derived'][:160]}")
    lines += ["", "Routh table of the corrected eq. 17:"]
    for label, row in zip(res["routh_rows"], res["routh_table"]):
        lines.append(f"  {label}: " + " | ".join(row))
    lines += ["", "Bounds on sigma (m_d = 1, b_d = 44, beta = 0.3, T = 0.004; k_e = 7200 / 8000 / 8800):"]
    cases = [("printed eq. 20", res["sigma_bound"]["printed_eq20"]), ("derived", res["sigma_bound"]["derived"])]
    cases += [(v["name"], v) for v in res["variants"]]
    for name, b in cases:
        vals = " / ".join(f"{v:.6g}" for v in b["values_by_k_e"].values())
        inside = "0..0.05 inside" if b["paper_range_inside"] else "0..0.05 NOT inside"
        lines.append(f"  {name:<20} {vals:<32} {inside:<19} {b['formula']}")
    lines += ["", "Errata:"]
    for e in res["errata"]:
        tag = "" if e.get("own_error", True) else " (inherited)"
        lines.append(f"  eq. {e['equation']}{tag}: printed {e['printed'][:120]}")
        lines.append(f"        correct {e['correct'][:160]}")
    return "\n".join(lines)


def run(args):
    """Run ``foanalysis derive`` with the parsed ``args``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    """
    from ..paper.derivation import derivation_markdown, derivation_result

    if args.markdown:
        sys.stdout.write(derivation_markdown())
        return 0
    res = derivation_result()
    if args.json:
        emit_json(res)
    else:
        sys.stdout.write(_text(res) + "\n")
    return 0

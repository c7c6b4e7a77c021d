"""`foanalysis report`: build reports/ (index.md, figures, numbers.json) atomically."""
from .common import emit_json

__all__ = ["register", "run"]


def register(sub):
    """Add the ``report`` subcommand and its options to ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand parsers of the ``foanalysis`` parser.
    """
    p = sub.add_parser(
        "report",
        help="write reports/: the paper's figures and claims reproduced and checked",
        description="Build the report (index.md, figures/, numbers.json) into a temporary folder and move it "
        "into place only when complete. Progress on stderr.",
    )
    p.add_argument("--out", default="reports", help="destination folder (default reports)")
    p.add_argument("--quick", action="store_true", help="coarser grids and shorter runs; every section kept")
    p.add_argument("--only", default=None, help=argparse_hidden())
    p.add_argument("--json", action="store_true", help="print numbers.json on stdout")
    p.add_argument("--cache", default=None, metavar="DIR",
                   help="folder of the cached studies over the unknowns (default $FOANALYSIS_REPORT_CACHE or "
                        "~/.cache/foanalysis/report-studies); a rerun reads them, --quick only reads them")
    p.set_defaults(func=run)


def argparse_hidden():
    import argparse

    return argparse.SUPPRESS


def run(args):
    """Run ``foanalysis report`` with the parsed ``args``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    """
    from ..report import build_report
    from ..report.build import SECTIONS
    from ..errors import ParameterError

    sections = None
    if args.only:
        sections = [s.strip() if s.strip().endswith("_section") else f"{s.strip()}_section" for s in args.only.split(",")]
        unknown = [s for s in sections if s not in SECTIONS]
        if unknown:
            raise ParameterError(f"only must name sections among {', '.join(x[:-8] for x in SECTIONS)}, got {unknown}")
    if getattr(args, "cache", None):
        import os

        # an environment variable, so the section worker processes see it too
        os.environ["FOANALYSIS_REPORT_CACHE"] = os.path.abspath(args.cache)
    numbers = build_report(args.out, quick=args.quick, sections=sections)
    if args.json:
        emit_json(numbers)
    return 0

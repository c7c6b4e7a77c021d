"""`foanalysis study`: design studies over parameter grids and Monte-Carlo samples, on Dask.

    foanalysis study run FILE --out DIR [--scheduler ADDRESS|auto|local|serial] [--workers N] [--timeout S]
                         [--chunk-points N] [--stop-after N] [--quiet] [--json]
    foanalysis study show DIR [--map X,Y] [--var stable] [--reduce mean|min|max] [--no-figures] [--json]

``run`` computes the chunks of the study described in FILE (TOML, see
:mod:`foanalysis.studies.spec`) that DIR does not hold yet (a rerun resumes), with a progress bar
on stderr; ``show`` prints the summary of DIR and writes its figures to DIR/figures/.  ``--json``
prints the summary as one document: ``points``, ``completed``, ``stable_fraction``, ``metrics``
(per output ``min``, ``max``, ``mean``, ``p05``, ``p95``), ``per_parameter`` and, for ``run``,
``run`` (chunks computed, skipped, failed, the estimate); ``damaged_chunks`` lists chunks marked
done whose data are missing or unreadable (``show`` says so on stderr; ``run`` computes them
again).  A damaged or half-created DIR is one line on stderr and exit code 2 (``run`` rebuilds
what the store allows).  Exit code 1 when chunks failed after
their retries (listed on stderr and in DIR/failed.json), 2 on bad input.
"""
import os
import sys

from .common import emit_json, info

__all__ = ["register", "run"]


def register(sub):
    """Add the ``study`` subcommand and its options to ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand parsers of the ``foanalysis`` parser.
    """
    p = sub.add_parser("study", help="design studies: any analysis over grids and samples, on Dask, resumable",
                       description="Run an analysis (system, stability, contact, margins, quadruped) over "
                       "parameter grids and Monte-Carlo samples on Dask, store labelled results (xarray/zarr), "
                       "summarise them.")
    s = p.add_subparsers(dest="action", metavar="ACTION")
    r = s.add_parser("run", help="run (or resume) the study described in FILE into --out DIR")
    r.add_argument("file", metavar="FILE", help="study description (TOML)")
    r.add_argument("--out", required=True, metavar="DIR", help="study folder (created, or resumed)")
    r.add_argument("--scheduler", default="auto", metavar="ADDRESS",
                   help="dask.distributed scheduler address (tcp://host:8786), 'local' (a local cluster, one "
                   "worker process per core), 'serial' (this process, no Dask) or 'auto' (default: serial when "
                   "the estimated work is under a few seconds, where a cluster's start-up costs more than it "
                   "saves, else local)")
    r.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes of the local cluster (with 'auto': 1 runs serially, more starts "
                   "the cluster; default: one per core)")
    r.add_argument("--timeout", type=float, default=10.0, metavar="SECONDS",
                   help="seconds to wait for a remote scheduler, in (0, inf) (default 10)")
    r.add_argument("--chunk-points", type=int, default=None, metavar="N",
                   help="points per chunk (default: the study's chunk_points, else from the cost model)")
    r.add_argument("--stop-after", type=int, default=None, metavar="N",
                   help="compute at most N chunks now (rerun to continue)")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--json", action="store_true", help="print the summary as one JSON document")
    r.set_defaults(func=run)
    w = s.add_parser("show", help="summary and figures of a study folder")
    w.add_argument("dir", metavar="DIR", help="study folder written by 'study run'")
    w.add_argument("--map", default=None, metavar="X,Y", help="grid parameters of the map (default: the first two)")
    w.add_argument("--var", default=None, help="output drawn on the map (default: stable when the study has it, "
                   "else its first flag output, e.g. fell, else its first output)")
    w.add_argument("--reduce", default="mean", help="reduction over the other dims: mean, min or max (default mean)")
    w.add_argument("--no-figures", action="store_true", help="do not write DIR/figures/")
    w.add_argument("--json", action="store_true", help="print the summary as one JSON document")
    w.set_defaults(func=run)
    p.set_defaults(func=run, action=None)


def _fmt(v):
    return "-" if v is None else f"{v:.4g}"


def _print_summary(s, stream):
    w = stream.write
    w(f"study {s['name'] or '(unnamed)'}: analysis {s['analysis']}, dims {' x '.join(f'{d}={n}' for d, n in zip(s['dims'], s['shape'])) or 'none'}\n")
    w(f"points {s['points']}, completed {s['completed']} ({s['chunks_done']}/{s['chunks']} chunks)"
      + (f", {len(s['failed_chunks'])} failed chunks" if s["failed_chunks"] else "") + "\n")
    if s["stable_fraction"] is not None:
        w(f"stable fraction {s['stable_fraction']:.4g}\n")
    w(f"{'output':<32} {'min':>10} {'p05':>10} {'mean':>10} {'p95':>10} {'max':>10} {'NaN':>6} {'inf':>6}\n")
    for o, m in s["metrics"].items():
        w(f"{o:<32} {_fmt(m['min']):>10} {_fmt(m['p05']):>10} {_fmt(m['mean']):>10} {_fmt(m['p95']):>10} "
          f"{_fmt(m['max']):>10} {m['nan']:>6} {m.get('inf', 0):>6}\n")
    for param, rows in s["per_parameter"].items():
        w(f"per {param}:\n")
        for row in rows:
            key = f"{row['value']:.4g}" if "value" in row else f"[{row['range'][0]:.4g}, {row['range'][1]:.4g}]"
            parts = [f"points {row['points']}"]
            if row.get("stable_fraction") is not None:
                parts.append(f"stable {row['stable_fraction']:.3g}")
            for o, m in row.items():
                if isinstance(m, dict) and m.get("worst") is not None:
                    parts.append(f"worst {o} {m['worst']:.4g}")
            w(f"  {param} = {key}: " + ", ".join(parts) + "\n")


def _figures(folder, summary, map_arg, var, reduce):
    from ..plotting.studies import plot_study_histogram, plot_study_map
    from ..studies import get_analysis, histogram, stability_map

    written = []
    os.makedirs(os.path.join(folder, "figures"), exist_ok=True)
    grid = [d for d in summary["dims"] if d != "sample"]
    if map_arg:
        xy = [t.strip() for t in map_arg.split(",")]
        if len(xy) != 2:
            from ..errors import ParseError

            raise ParseError(f"--map must be X,Y (two grid parameters), got {map_arg!r}")
    else:
        xy = grid[:2] if len(grid) >= 2 else None
    an = get_analysis(summary["analysis"])
    outputs = summary["description"]["outputs"]
    if var is None:  # stable if the study has it, else its first flag (quadruped: fell), else its first output
        var = "stable" if "stable" in outputs else next((o for o in outputs if an.outputs[o].flag), outputs[0])
    if xy:
        m = stability_map(folder, xy[0], xy[1], var=var, reduce=reduce)
        path = os.path.join(folder, "figures", f"map_{var}_{xy[0]}_{xy[1]}_{reduce}.png")
        plot_study_map(m).savefig(path, dpi=100, metadata={"Software": None})
        written.append(path)
    for o in outputs:
        if an.outputs[o].flag:
            continue
        path = os.path.join(folder, "figures", f"hist_{o}.png")
        plot_study_histogram(histogram(folder, o)).savefig(path, dpi=100, metadata={"Software": None})
        written.append(path)
    return written


def _check_flags(args):
    """The numbers of ``run`` named by their flags (argparse takes nan, inf and negatives)."""
    import math

    from ..errors import ParameterError

    if args.stop_after is not None and args.stop_after < 0:
        raise ParameterError(f"--stop-after must be an integer in [0, inf), got {args.stop_after}")
    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers must be an integer in [1, inf), got {args.workers}")
    if not (math.isfinite(args.timeout) and args.timeout > 0):
        raise ParameterError(f"--timeout must be a number of seconds in (0, inf), got {args.timeout:g}")


def _report_damaged(s):
    bad = s.get("damaged_chunks") or {}
    if bad:
        first = next(iter(bad.items()))
        info(f"warning: {len(bad)} chunk(s) marked done have missing or damaged data and are not counted "
             f"(chunk {first[0]}: {first[1]}); 'study run FILE --out DIR' computes them again")


def run(args):
    """Run ``foanalysis study`` with the parsed ``args``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    """
    if args.action is None:
        sys.stderr.write("foanalysis study: error: give an action: run FILE --out DIR, or show DIR\n")
        return 2
    from ..studies import load_study, run_study, summarize

    if args.action == "run":
        _check_flags(args)
        study = load_study(args.file)
        if args.chunk_points is not None:
            from ..errors import ParameterError

            if args.chunk_points < 1:
                raise ParameterError(f"--chunk-points must be an integer in [1, inf), got {args.chunk_points}")
            study.chunk_points = args.chunk_points
        res = run_study(study, args.out, scheduler=args.scheduler, progress=not args.quiet,
                        stop_after=args.stop_after, timeout=args.timeout, workers=args.workers)
        s = summarize(args.out)
        s["run"] = {"computed_chunks": len(res.computed), "skipped_chunks": res.skipped, "retried": res.retried,
                    "failed_chunks": {str(k): v for k, v in res.failed.items()}, "seconds": res.seconds,
                    "scheduler": res.scheduler, "chunk_shape": list(res.chunk_shape), "estimate": res.estimate}
        info(f"study: {len(res.computed)} chunks computed, {res.skipped} already done, "
             f"{res.chunks - res.skipped - len(res.computed)} left, in {res.seconds:.1f} s on {res.scheduler}")
        if args.json:
            emit_json(s)
        else:
            _print_summary(s, sys.stdout)
        if res.failed:
            first = next(iter(sorted(res.failed.items())))
            sys.stderr.write(f"foanalysis study: error: {len(res.failed)} chunk(s) failed after {study.retries} "
                             f"retries (see {os.path.join(args.out, 'failed.json')}); chunk {first[0]}: {first[1]}\n")
            return 1
        return 0
    s = summarize(args.dir)
    _report_damaged(s)
    if not args.no_figures:
        for path in _figures(args.dir, s, args.map, args.var, args.reduce):
            info(f"wrote {path}")
    if args.json:
        emit_json(s)
    else:
        _print_summary(s, sys.stdout)
    return 0

"""Run every benchmark and print one table (or JSON): ratios measured side by side in one process.

Usage::

    python benchmarks/run.py            # full run (about 1-3 min on a 2-core machine)
    python benchmarks/run.py --quick    # fewer repeats, extrapolated slow baselines (< ~40 s)
    python benchmarks/run.py --json     # the table as one JSON document on stdout
    python benchmarks/run.py --only gl,step
    python benchmarks/run.py --readme           # also write the table into benchmarks/README.md
    python benchmarks/run.py --blas-threads 0   # keep the environment's BLAS threading

Each job is a module ``benchmarks/bench_<job>.py`` with ``run(quick=False)`` returning a list of
row dicts (keys in ``_timing.ROW_KEYS``).  ``ratio = baseline_s / ours_s`` (> 1: ours faster).
A job whose module under test is missing or that fails is reported as a row with the error in
its note; the other jobs still run.  Progress goes to stderr.
"""
import argparse
import datetime
import glob
import importlib
import json
import os
import platform
import sys
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

from _timing import ROW_KEYS  # noqa: E402

__all__ = ["main", "discover", "run_jobs", "format_table"]

_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")

# Preferred order of the table; other bench_*.py files follow alphabetically.
ORDER = ["gl", "step", "sections", "exact", "bode", "fotf", "stability", "simulation", "cli", "quadruped", "studies"]


def discover():
    """Job names from the ``bench_<job>.py`` files present, in table order."""
    found = sorted(os.path.basename(p)[len("bench_"):-3] for p in glob.glob(os.path.join(HERE, "bench_*.py")))
    return [j for j in ORDER if j in found] + [j for j in found if j not in ORDER]


def _failed_row(job, exc):
    row = {k: None for k in ROW_KEYS}
    row.update(job=job, note=f"NOT MEASURED: {type(exc).__name__}: {' '.join(str(exc).split())[:300]}")
    return row


def run_jobs(jobs, quick=False, log=sys.stderr):
    """Run the named jobs; return ``(rows, seconds_per_job)``."""
    rows, spent = [], {}
    for job in jobs:
        t0 = time.perf_counter()
        log.write(f"[bench] {job} ...\n")
        log.flush()
        try:
            module = importlib.import_module(f"bench_{job}")
            out = module.run(quick=quick)
            for r in out:
                r.setdefault("bench", job)
            rows.extend(out)
        except Exception as exc:  # one failing job must not hide the others' numbers
            traceback.print_exc(file=log)
            rows.append(_failed_row(job, exc))
        spent[job] = time.perf_counter() - t0
        log.write(f"[bench] {job} done in {spent[job]:.1f} s\n")
    return rows, spent


def _fmt_s(v):
    if v is None:
        return "-"
    if v < 1e-3:
        return f"{v * 1e6:.2f} us"
    return f"{v * 1e3:.2f} ms" if v < 1.0 else f"{v:.2f} s"


def _fmt_e(v):
    return "-" if v is None else f"{v:.1e}"


def _fmt_ratio(r):
    if r.get("ratio") is None:
        return "-"
    s = f"{r['ratio']:.1f}x" if r["ratio"] >= 1 else f"{r['ratio']:.2f}x"
    if r.get("target") is not None:
        s += f" ({'met' if r['target_met'] else 'NOT met'}: >= {r['target']:g}x)"
    return s


def format_table(rows):
    """Markdown table: job | size | ours (s) | baseline (s) | ratio | our error | peer error."""
    head = ["job", "size", "ours", "ours (s)", "baseline", "baseline (s)", "ratio (baseline/ours)",
            "our error vs exact", "peer error vs exact"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    notes = []
    for i, r in enumerate(rows, 1):
        cells = [f"{r['job']} [{i}]", str(r.get("size") or "-"), str(r.get("ours") or "-"), _fmt_s(r.get("ours_s")),
                 str(r.get("baseline") or "-"), _fmt_s(r.get("baseline_s")), _fmt_ratio(r),
                 _fmt_e(r.get("our_err")), _fmt_e(r.get("peer_err"))]
        lines.append("| " + " | ".join(cells) + " |")
        extra = f"errors: {r['err_kind']}. " if r.get("err_kind") else ""
        notes.append(f"[{i}] {extra}{r.get('note') or ''}".rstrip())
    return "\n".join(lines + [""] + notes)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="benchmarks/run.py", description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats; slow baselines extrapolated")
    parser.add_argument("--json", action="store_true", help="print the table as one JSON document on stdout")
    parser.add_argument("--only", default=None, help="comma-separated job names (default: every bench_*.py)")
    parser.add_argument("--readme", action="store_true",
                        help="also write the table into benchmarks/README.md (between its table markers)")
    parser.add_argument("--blas-threads", type=int, default=1,
                        help="BLAS/OpenMP threads (default 1; 0 leaves the environment as it is)")
    args = parser.parse_args(argv)
    if args.blas_threads < 0:
        sys.stderr.write(f"benchmarks/run.py: error: --blas-threads must be >= 0, got {args.blas_threads}\n")
        return 2
    if args.blas_threads:
        # Must happen before numpy is imported (the bench modules import it inside run()).  A
        # threaded BLAS dot on a loaded 2-core machine spin-waits: the O(N^2) recursion baseline
        # then runs 2-50x slower and erratically, which would flatter our ratios.
        for var in _THREAD_VARS:
            os.environ[var] = str(args.blas_threads)
    jobs = discover()
    if args.only:
        wanted = [j.strip() for j in args.only.split(",") if j.strip()]
        unknown = [j for j in wanted if j not in jobs]
        if unknown:
            sys.stderr.write(f"benchmarks/run.py: error: unknown job {unknown[0]!r}; available: {', '.join(jobs)}\n")
            return 2
        jobs = wanted
    os.environ.setdefault("MPLBACKEND", "Agg")
    t0 = time.perf_counter()
    rows, spent = run_jobs(jobs, quick=args.quick)
    import numpy

    meta = {
        "command": "python benchmarks/run.py" + (" --quick" if args.quick else "") + (" --json" if args.json else "")
        + (f" --only {args.only}" if args.only else "") + (" --readme" if args.readme else ""),
        "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "python": platform.python_version(), "numpy": numpy.__version__, "cpus": os.cpu_count(),
        "machine": platform.machine(), "quick": args.quick, "total_s": time.perf_counter() - t0,
        "seconds_per_job": spent,
        "blas_threads": {v: os.environ.get(v) for v in _THREAD_VARS},
        "ratio": "baseline_s / ours_s (> 1: ours faster); medians of interleaved repeats in one process",
    }
    header = _header(meta)
    table = format_table(rows)
    if args.readme:
        _write_readme(header, table)
    if args.json:
        from foanalysis.cli.common import emit_json

        emit_json({"meta": meta, "rows": rows})
    else:
        print(header + "\n")
        print(table)
    return 0


def _header(meta):
    import importlib.metadata as md

    def ver(name):
        try:
            return md.version(name)
        except md.PackageNotFoundError:
            return "absent"

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return (f"Command: `{meta['command'].replace(' --readme', '')}`, {meta['date_utc']}, python {meta['python']}, "
            f"numpy {meta['numpy']}, python-control {ver('control')}, differint {ver('differint')}, "
            f"{meta['cpus']} cpus, BLAS threads {meta['blas_threads']['OPENBLAS_NUM_THREADS']}, "
            f"load average at the end {load:.1f}, total {meta['total_s']:.0f} s.")


_START, _END = "<!-- table:start -->", "<!-- table:end -->"


def _write_readme(header, table):
    path = os.path.join(HERE, "README.md")
    with open(path, encoding="utf-8") as fh:
        text = fh.read()
    if _START not in text or _END not in text:
        raise SystemExit(f"benchmarks/run.py: error: {path} has no {_START} ... {_END} markers")
    head, rest = text.split(_START, 1)
    _, tail = rest.split(_END, 1)
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(f"{head}{_START}\n{header}\n\n{table}\n{_END}{tail}")


if __name__ == "__main__":
    sys.exit(main())

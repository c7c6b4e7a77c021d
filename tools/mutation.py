"""Mutation testing of the core packages, on a sampled set of mutants (issue 29).

Plants small, realistic bugs (mutmut's mutants: a flipped comparison, a changed constant, a
swapped operator, a dropped argument, a changed string) one at a time in the core packages,
runs the tests that exercise the mutated function, and writes the kill rate per package to
``docs/mutation.md``.  It is run on demand by a developer, never in CI (it takes minutes)::

    pip install -e ".[test,mutation]"
    python tools/mutation.py --per-package 30 --fresh   # the committed table (docs/mutation.md says)
    python tools/mutation.py --per-package 10           # a quick look, in mutmut's forked children
    python tools/mutation.py --survivors          # also print the diff of every survivor

How it works
------------
1. The committed tree (``HEAD``; ``--worktree`` for the files as they are) is copied to a scratch
   folder (mutmut writes a ``mutants/`` tree beside the sources; the developer's tree is never
   touched).
2. ``mutmut run`` with a pattern that matches nothing generates every mutant of the packages
   in ``[tool.mutmut] only_mutate`` (``pyproject.toml``) and records which tests call which
   function (one instrumented run of the suite); it then stops on the empty selection.
3. A fixed-seed sample of ``--per-package`` mutants is drawn from each package of
   :data:`PACKAGES`, and ``mutmut run NAMES...`` runs exactly those: each mutant runs only the
   tests that call its function, in a forked process, stopping at the first failure.
   With ``--fresh`` each runs in a new interpreter instead (:func:`recheck`): a child forked from
   a process that has run the suite deadlocks in tests that start thread pools (the study store's,
   Dask's), and a deadlock would count as a timeout.  ``--recheck`` does that only for the mutants
   that timed out or did not run.
4. Mutants listed in ``tools/mutation_equivalent.toml`` (with the reason each one cannot be
   told apart from the original by any test) leave the denominator; the table lists them.

The kill rate is ``killed / (killed + survived + no tests)``; a mutant that no test reaches ("no
tests") or that survives counts against it.  Timeouts and mutants not run are reported in columns
of their own and leave the rate (see :func:`table`).
"""
from __future__ import annotations

import argparse
import fnmatch
import json
import random
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from datetime import datetime, timezone
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MUTMUT_VERSION = "3.8.1"

#: Core packages (the issue's list) and the files of each, as globs relative to the repo root.
PACKAGES = {
    "systems": ["foanalysis/systems/*.py"],
    "time": ["foanalysis/time/*.py"],
    "analysis": ["foanalysis/analysis/*.py"],
    "approx": ["foanalysis/approx/*.py"],
    "studies (store, summary)": ["foanalysis/studies/store.py", "foanalysis/studies/summary.py"],
    "paper claims": ["foanalysis/paper/claims.py"],
    "quadruped metrics": ["foanalysis/paper/quadruped/metrics.py"],
}

# mutmut's exit codes (mutmut.stats.status_by_exit_code), folded into the columns we report.
_STATUS = {1: "killed", 3: "killed", 0: "survived", 5: "no tests", 33: "no tests", 4: "not run",
           36: "timeout", 24: "timeout", -24: "timeout", 152: "timeout", 255: "timeout"}


def _check_mutmut():
    try:
        from importlib.metadata import version
        found = version("mutmut")
    except Exception:
        sys.exit("tools/mutation.py needs mutmut: pip install -e '.[mutation]'")
    if found != MUTMUT_VERSION:
        # the sampling reads mutmut's .meta files; their layout is that of the pinned version
        print(f"warning: mutmut {found} installed, the script was written for {MUTMUT_VERSION}",
              file=sys.stderr)


def copy_tree(dest, worktree=False):
    """Copy the committed tree (``HEAD``) into ``dest``; with ``worktree``, the working tree's files.

    The default measures a commit, which the table names; ``worktree`` takes the tracked and the
    untracked, not ignored, files as they are now (uncommitted edits included).
    """
    if not worktree:
        archive = subprocess.run(["git", "archive", "HEAD"], cwd=ROOT, check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
        return
    files = subprocess.run(["git", "ls-files", "-z", "-c", "-o", "--exclude-standard"], cwd=ROOT, check=True,
                           capture_output=True).stdout.decode().split("\0")
    for name in filter(None, files):
        src = ROOT / name
        if src.is_file():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)


def _select_tests(pyproject, folders):
    """Point the scratch copy's ``[tool.mutmut]`` test selection at ``folders``."""
    lines = pyproject.read_text().splitlines()
    out, skip = [], False
    for line in lines:
        if line.startswith("pytest_add_cli_args_test_selection"):
            out.append("pytest_add_cli_args_test_selection = " + json.dumps(folders))
            skip = not line.rstrip().endswith("]")
            continue
        if skip:
            skip = not line.rstrip().endswith("]")
            continue
        out.append(line)
    pyproject.write_text("\n".join(out) + "\n")


def _module_file(mutant):
    """``foanalysis/time/gl.py`` for a mutant name ``foanalysis.time.gl.x_func__mutmut_3``."""
    module = mutant.split(".x")[0] if ".x" in mutant else mutant.rsplit(".", 1)[0]
    return module.replace(".", "/") + ".py"


def package_of(mutant):
    path = _module_file(mutant)
    for name, globs in PACKAGES.items():
        if any(fnmatch.fnmatch(path, g) for g in globs):
            return name
    return None


def all_mutants(work):
    """Every generated mutant name, from the ``.meta`` files mutmut writes beside each module."""
    names = []
    for meta in sorted((work / "mutants").rglob("*.py.meta")):
        names += sorted(json.loads(meta.read_text())["exit_code_by_key"])
    return names


def results(work, names):
    """Exit code of each mutant in ``names`` after ``mutmut run``."""
    codes = {}
    for meta in (work / "mutants").rglob("*.py.meta"):
        codes.update(json.loads(meta.read_text())["exit_code_by_key"])
    return {n: codes.get(n) for n in names}


def sample(names, per_package, seed):
    """A fixed-seed sample of ``per_package`` mutants of each package (all of them if fewer)."""
    by_package = {p: [] for p in PACKAGES}
    for n in names:
        p = package_of(n)
        if p is not None:
            by_package[p].append(n)
    rng = random.Random(seed)
    return {p: sorted(rng.sample(v, min(per_package, len(v)))) for p, v in by_package.items()}


def load_equivalent():
    path = ROOT / "tools" / "mutation_equivalent.toml"
    if not path.exists():
        return {}
    return tomllib.loads(path.read_text()).get("equivalent", {})


def mutant_diff(work, name):
    out = subprocess.run(["mutmut", "show", name], cwd=work, capture_output=True, text=True).stdout
    return "\n".join(line for line in out.splitlines() if line[:1] in "+-" and line[:3] not in ("+++", "---"))


def recheck(work, names, jobs=2):
    """Run each of ``names`` in a fresh process (no fork): ``{name: exit code}``, also kept in the
    scratch folder's ``recheck.json``.

    mutmut runs each mutant in a child forked from a process that has run the suite; where a test
    starts a thread pool (the study store's, Dask's), the child can deadlock on a lock some thread
    of the parent held at the fork, and the mutant "times out" whatever it does.  Here a mutant runs
    as mutmut would run it (``MUTANT_UNDER_TEST``, the tests that call its function, fastest first,
    ``-x``), but in a new interpreter; the time limit is mutmut's (``timeout_multiplier`` times the
    tests' recorded time) plus 30 s for the interpreter's start.  Exit 152 stands for a timeout.
    """
    import os
    from concurrent.futures import ThreadPoolExecutor

    mutants = work / "mutants"
    stats = json.loads((mutants / "mutmut-stats.json").read_text())
    config = tomllib.loads((work / "pyproject.toml").read_text())["tool"]["mutmut"]
    store = work / "recheck.json"
    done = json.loads(store.read_text()) if store.exists() else {}

    def one(name):
        tests = stats["tests_by_mangled_function_name"].get(name.partition("__mutmut_")[0], [])
        if not tests:
            return name, 33
        tests = sorted(tests, key=lambda t: stats["duration_by_test"].get(t, 0.0))
        limit = config.get("timeout_multiplier", 15.0) * sum(stats["duration_by_test"].get(t, 1.0) for t in tests) + 30
        env = {**os.environ, "MUTANT_UNDER_TEST": name, "PYTHONPATH": str(mutants)}
        cmd = [sys.executable, "-m", "pytest", "-q", *config.get("pytest_add_cli_args", []), *tests]
        try:
            code = subprocess.run(cmd, cwd=mutants, env=env, capture_output=True, timeout=limit).returncode
            if code == 4:  # a test id pytest cannot take on the command line (a parameter with '::'): its files
                files = sorted({t.split("::")[0] for t in tests})
                code = subprocess.run(cmd[:-len(tests)] + files, cwd=mutants, env=env, capture_output=True,
                                      timeout=limit).returncode
        except subprocess.TimeoutExpired:
            code = 152
        return name, code

    todo = [n for n in names if done.get(n) in (None, 4)]
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for name, code in pool.map(one, todo):
            done[name] = code
            store.write_text(json.dumps(done, indent=1, sort_keys=True))
            print(f"  {name}: {_STATUS.get(code, 'survived')} (exit {code}, fresh process)", flush=True)
    return {n: done[n] for n in names}


def table(chosen, codes, equivalent, command, seconds, commit):
    """The markdown table of :func:`main`: per package, the sampled mutants by outcome and the kill rate.

    A timeout is its own column and leaves the kill rate's denominator: mutmut counts it as killed
    (an endless loop is a detected bug), but under mutmut's forked children a test that starts a
    thread pool can deadlock whatever the mutant (the study store's tests do), so a timeout does not
    say that a test caught the mutant.  Mutants that have not run (a run stopped early) are counted
    as such and leave it too.
    """
    rows = ["| package | sampled | killed | survived | no tests | equivalent | timed out | not run | kill rate |",
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    keys = ("sampled", "killed", "survived", "none", "eq", "timeout", "not_run")
    tot = dict.fromkeys(keys, 0)

    def rate(c):
        denom = c["killed"] + c["survived"] + c["none"]
        return f"{100 * c['killed'] / denom:.0f} %" if denom else "n/a"

    for p, names in chosen.items():
        c = dict.fromkeys(keys, 0)
        c["sampled"] = len(names)
        for n in names:
            if n in equivalent:
                c["eq"] += 1
                continue
            status = "not run" if codes[n] is None else _STATUS.get(codes[n], "survived")
            key = {"killed": "killed", "timeout": "timeout", "no tests": "none", "not run": "not_run"}.get(status,
                                                                                                       "survived")
            c[key] += 1
        for k in tot:
            tot[k] += c[k]
        rows.append(f"| {p} | {c['sampled']} | {c['killed']} | {c['survived']} | {c['none']} | {c['eq']} | "
                    f"{c['timeout']} | {c['not_run']} | {rate(c)} |")
    rows.append(f"| **all** | {tot['sampled']} | {tot['killed']} | {tot['survived']} | {tot['none']} | {tot['eq']} | "
                f"{tot['timeout']} | {tot['not_run']} | {rate(tot)} |")
    head = [
        "# Mutation testing of the core packages",
        "",
        "Generated by `tools/mutation.py` (do not edit by hand); regenerate with",
        "",
        f"    {command}",
        "",
        f"Commit {commit}, mutmut {MUTMUT_VERSION}, {datetime.now(timezone.utc):%Y-%m-%d}"
        + (f", {seconds / 60:.1f} min on this machine." if seconds is not None else "."),
        "Each package's mutants are a fixed-seed sample of all mutmut generates for its files; a",
        "mutant runs the tests that call its function and is *killed* when one fails.",
        "Kill rate = killed / (killed + survived + no tests): equivalent mutants (listed in",
        "`tools/mutation_equivalent.toml` with the reason no test can tell them apart), timeouts and",
        "mutants not run leave it (see `table` in `tools/mutation.py` for why a timeout is not a kill here).",
        "",
    ]
    return head + rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--per-package", type=int, default=40, help="mutants sampled per package (default 40)")
    ap.add_argument("--seed", type=int, default=29, help="sampling seed (default 29)")
    ap.add_argument("--workdir", type=Path, help="scratch folder to reuse (default: a new temporary one)")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "mutation.md")
    ap.add_argument("--survivors", action="store_true", help="print the diff of every surviving mutant")
    ap.add_argument("--max-children", type=int, default=2)
    ap.add_argument("--tests", nargs="+", metavar="DIR",
                    help="test folders to run (default: [tool.mutmut] pytest_add_cli_args_test_selection)")
    ap.add_argument("--worktree", action="store_true",
                    help="mutate the working tree as it is (default: the committed HEAD)")
    ap.add_argument("--recheck", action="store_true",
                    help="run the mutants that timed out or did not run again, each in a fresh process (no fork)")
    ap.add_argument("--fresh", action="store_true",
                    help="run every sampled mutant in a fresh process (--recheck's way) instead of mutmut's forked "
                         "children, which deadlock in tests that start thread pools")
    ap.add_argument("--report-only", action="store_true",
                    help="write the table from --workdir's results as they are (a run stopped early) without running")
    args = ap.parse_args(argv)
    if args.report_only and not args.workdir:
        ap.error("--report-only needs --workdir, the scratch folder of an earlier run")
    if args.per_package < 1:
        ap.error(f"--per-package must be an integer >= 1, got {args.per_package}")
    _check_mutmut()
    t0 = time.perf_counter()
    work = args.workdir or Path(tempfile.mkdtemp(prefix="foanalysis-mutation-"))
    work.mkdir(parents=True, exist_ok=True)
    stamp = work / ".mutation-commit"  # the commit the scratch copy was taken from
    if not (work / "pyproject.toml").exists():  # a reused scratch folder keeps its mutants and coverage
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                                text=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                               capture_output=True, text=True).stdout.strip()
        copy_tree(work, args.worktree)
        stamp.write_text(commit + (" plus the working tree's edits" if args.worktree and dirty else ""))
    if args.tests:
        _select_tests(work / "pyproject.toml", args.tests)
    run = ["mutmut", "run", "--max-children", str(args.max_children)]
    if not args.report_only:
        print(f"generating mutants and recording test coverage in {work} ...", flush=True)
        gen = subprocess.run(run + ["__no_such_mutant__"], cwd=work, capture_output=True, text=True)
    if not (work / "mutants" / "mutmut-stats.json").exists():
        sys.exit(f"mutmut could not record which tests call which function in {work}:\n"
                 + ("(no earlier run there)" if args.report_only else gen.stdout[-3000:]))
    names = all_mutants(work)
    if not names:
        sys.exit(f"mutmut generated no mutants in {work}; run `mutmut run` there to see why")
    chosen = sample(names, args.per_package, args.seed)
    flat = [n for v in chosen.values() for n in v]
    if not args.report_only and not args.fresh:
        print(f"{len(names)} mutants generated; running {len(flat)} sampled ...", flush=True)
        done = subprocess.run(run + flat, cwd=work, capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"mutmut run failed (exit {done.returncode}) in {work}:\n{done.stdout[-3000:]}{done.stderr[-3000:]}")
    codes = results(work, flat)
    equivalent = load_equivalent()
    rechecked = {}
    if args.fresh:
        print(f"{len(names)} mutants generated; running {len(flat)} sampled, each in a fresh process ...", flush=True)
    if args.recheck or args.fresh or (work / "recheck.json").exists():
        again = [n for n in flat if n not in equivalent and (codes[n] is None or _STATUS.get(codes[n]) == "timeout")]
        if args.recheck or args.fresh:
            print(f"rechecking {len(again)} mutants that timed out or did not run, each in a fresh process ...", flush=True)
            rechecked = recheck(work, again, args.max_children)
        else:
            kept = json.loads((work / "recheck.json").read_text())
            rechecked = {n: kept[n] for n in again if n in kept}
        codes.update(rechecked)
    seconds = None if args.report_only else time.perf_counter() - t0
    commit = stamp.read_text().strip() if stamp.exists() else "(unknown: a scratch folder of an older script)"
    command = "python tools/mutation.py" + (f" --per-package {args.per_package}" if args.per_package != 40 else "") \
        + (f" --seed {args.seed}" if args.seed != 29 else "") + (" --tests " + " ".join(args.tests) if args.tests else "") \
        + (" --fresh" if args.fresh else " --recheck" if rechecked else "")
    lines = table(chosen, codes, equivalent, command, seconds, commit)
    if rechecked and args.fresh:
        at = next(i for i, x in enumerate(lines) if x.startswith("Commit ")) + 1
        lines.insert(at, "Every mutant ran in a fresh process (`--fresh`, see `recheck`), not in mutmut's forked children.")
    elif rechecked:
        at = next(i for i, x in enumerate(lines) if x.startswith("Commit ")) + 1
        lines.insert(at, f"{len(rechecked)} mutants that timed out under mutmut's forked children or had not run were "
                     "run again each in a fresh process (`--recheck`, see `recheck`); their results are those.")
    if args.report_only:
        at = next(i for i, x in enumerate(lines) if x.startswith("Commit ")) + 1
        lines.insert(at, "(Written by `--report-only` from the scratch folder of that run.)")
    survivors = [n for n in flat if n not in equivalent and codes[n] is not None
                 and _STATUS.get(codes[n], "survived") in ("survived", "no tests")]
    lines += ["", "## Equivalent mutants", ""]
    lines += [f"- `{n}`: {equivalent[n]}" for n in flat if n in equivalent] or ["(none in this sample)"]
    lines += ["", "## Surviving mutants (tests to write)", ""]
    lines += [f"- `{n}` ({_STATUS.get(codes[n], 'survived')})" for n in survivors] or ["(none)"]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines[next(i for i, x in enumerate(lines) if x.startswith("| package")):]))
    if args.survivors:
        for n in survivors:
            print(f"\n### {n}\n{mutant_diff(work, n)}")
    print(f"\nwrote {args.out}; scratch folder {work}")


if __name__ == "__main__":
    main()

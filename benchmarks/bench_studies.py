"""Design studies: per-point cost of a study against its batched kernel called directly, and the
scaling from 1 to 2 Dask workers.

* overhead rows: the same points, chunked as the study chunks them (``chunk_points`` from the
  cost model), computed (a) by calling the analysis' kernel directly once per chunk (the
  baseline: ``foanalysis.studies.compute_chunk`` = one ``simulate_batch`` / ``spectral_radius`` +
  ``critical_sigma`` call) and (b) by ``run_study`` into a fresh zarr store, serially and on a
  1-worker local Dask cluster (``foanalysis.studies.local_cluster``, the one a study starts;
  startup not timed).  ``ratio = kernel / study`` (1 = no overhead; target >= 0.91, i.e. overhead
  under 10 %).  Two rows each:

  - *paired*: rounds of (kernel, study) back to back, in ABBA order (kernel first in even rounds,
    study first in odd ones) so that a drift of the machine's speed hits both sides alike; the
    row is the round whose ratio is the median.  On this shared VM identical runs of 3-6 s vary
    by up to 40 %, so a ratio of separately timed bests (the previous design) moved between 0.77
    and 1.00 from one full run to the next; a paired ratio does not need the load to stay put
    between runs, only within a round;
  - *share*: the kernel seconds inside the study's own runs (timed around ``compute_chunk``
    serially, the workers' compute intervals on Dask) over their wall time: what the study adds
    on top of its kernel calls, measured in one run;
  - *chunk by chunk* (serial): in the same runs every chunk's kernel call is paired with a direct
    call on the same columns, next to it (alternately before and after); the direct calls are
    taken out of the study's wall time, and the row is (direct calls) / (study wall), with the
    spread over the runs as a 95 % interval.  The two sides of a pair are under a second apart,
    so this is the estimate that the VM's drifting speed moves least.
* worker rows: the contact kernel on one chunk timed in this process and in a Dask worker process,
  alternately, chunk by chunk (paired), once on a cluster with Dask's default worker environment
  (``MALLOC_TRIM_THRESHOLD_=65536``) and once on ``local_cluster`` (without it), with the minor
  page faults of each call (``getrusage``; a count, which the VM's drifting speed does not move):
  the evidence for ``foanalysis.studies.execute.WORKER_MALLOC_TRIM``.
* composed row (Dask): direct/study = (kernel share of the Dask study's wall time) x (kernel in
  this process / kernel in a ``local_cluster`` worker, chunk by chunk): each factor from its own
  paired measurement, so the estimate needs no two runs seconds apart to see the same machine.
* scaling row: the contact study on a local cluster of 1 and of 2 single-threaded worker
  processes (``ratio = t_1 / t_2``, target >= 1.7), both clusters up at once and their runs
  alternated in ABBA rounds; the row is the median round, the note gives every round.  The
  machine is shared: when the host takes the second core the ratio falls toward 1.

* break-even rows (issue 28): the 96-point margins study (alpha 12 x k_e 8, one
  ``stability_margins`` call per point), each variant in a fresh interpreter as a user runs it,
  the variants alternated in ABBA rounds: a direct loop over the chunks (``compute_chunk``, the
  baseline), ``run_study`` serial, on a forced 2-worker local cluster, and with the default
  scheduler (``"auto"``); ``ratio = direct / study``.  Then the start-up a local cluster adds over
  a serial run (start 2 workers, import the analysis in each, close), measured in its own fresh
  process, and the per-point cost of the kernel: with 2 workers the cluster pays off when
  ``t_serial / 2 + start-up < t_serial``, i.e. ``t_serial > 2 x start-up``, which is
  ``foanalysis.studies.execute.SERIAL_BREAK_EVEN_S``.

Accuracy column: max |study value - kernel value| over every point (0 = identical numbers).
"""
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

from _timing import make_row, side_by_side

__all__ = ["run"]


def _contact(points_per_chunk, chunks, t_end):
    n_alpha = chunks
    return {"name": "bench", "analysis": "contact", "chunk_points": points_per_chunk, "seed": 1,
            "outputs": ["overshoot_N", "steady_state_error_N", "stable"],
            "fixed": {"t_end": t_end},
            "grid": {"alpha": {"linspace": [1.1, 1.9, n_alpha]}, "k_e": {"logspace": [2e3, 5e4, 8]}},
            "sample": {"m": {"dist": "uniform", "low": 0.64, "high": 0.96}},
            "samples": points_per_chunk // 8}


def _stability(points_per_chunk, chunks):
    return {"name": "bench", "analysis": "stability", "chunk_points": points_per_chunk,
            "grid": {"alpha": {"linspace": [1.05, 1.95, chunks]}, "sigma": {"logspace": [1e-3, 1.0, 500]},
                     "k_e": {"logspace": [2e3, 5e4, points_per_chunk // 500]}}}


def _direct(study):
    import numpy as np
    from foanalysis.studies import compute_chunk
    from foanalysis.studies.execute import chunk_blocks, plan_chunks

    cs = plan_chunks(study.shape, study.chunk_points)
    out = {o: np.full(study.shape, np.nan) for o in study.outputs}
    t0 = time.perf_counter()
    for b in chunk_blocks(study.shape, cs):
        cols = study.columns(b)
        res = compute_chunk(study.analysis, study.options, cols, study.outputs)
        for o in study.outputs:
            out[o][b] = res[o].reshape(tuple(s.stop - s.start for s in b))
    return time.perf_counter() - t0, out


def _study(desc, client=None, paired=False):
    """Wall time of ``run_study`` into a fresh store, its results, and the seconds its chunks spent
    in the batched kernel in that same run (serial: timed around ``compute_chunk``; on Dask: the
    workers' "compute" intervals from the task stream).

    With ``paired`` (serial only), every chunk's kernel call inside the study is paired with a
    direct call of the kernel on the same columns, right after it (odd chunks) or right before it
    (even ones); the direct calls are timed, returned as a fourth value, and taken out of the
    study's wall time: kernel inside the study and kernel called directly, chunk by chunk, less
    than a second apart.
    """
    import numpy as np
    from foanalysis.studies import execute, open_results, run_study

    tmp = tempfile.mkdtemp(prefix="bench_study_")
    inner = [0.0]
    direct = [0.0]
    plain = execute.compute_chunk

    calls = [0]

    def direct_call(args):
        t = time.perf_counter()
        plain(*args)
        direct[0] += time.perf_counter() - t

    def timed(*args):
        # paired: the direct call goes before the study's own call on every other chunk, after it
        # on the others, so that neither side always meets the caches (or the write in flight) first
        calls[0] += 1
        before = paired and calls[0] % 2 == 0
        if before:
            direct_call(args)
        t = time.perf_counter()
        try:
            return plain(*args)
        finally:
            inner[0] += time.perf_counter() - t
            if paired and not before:
                direct_call(args)

    try:
        if client is None:
            execute.compute_chunk = timed
            t0 = time.perf_counter()
            run_study(desc, os.path.join(tmp, "s"), scheduler="serial", progress=False)
            dt = time.perf_counter() - t0 - direct[0]
        else:
            from distributed import get_task_stream

            with get_task_stream(client) as ts:
                t0 = time.perf_counter()
                run_study(desc, os.path.join(tmp, "s"), client=client, progress=False)
                dt = time.perf_counter() - t0
            inner[0] = sum(ss["stop"] - ss["start"] for task in ts.data for ss in task["startstops"]
                           if ss["action"] == "compute")
        ds = open_results(os.path.join(tmp, "s"))
        out = {o: np.asarray(ds[o].values) for o in desc["outputs"]}
        return (dt, out, inner[0], direct[0]) if paired else (dt, out, inner[0])
    finally:
        execute.compute_chunk = plain
        shutil.rmtree(tmp, ignore_errors=True)


def _diff(a, b):
    import numpy as np

    return max(float(np.nanmax(np.abs(a[o] - b[o]))) if np.isfinite(a[o]).any() else 0.0 for o in b)


def _cluster(n, dask_default_env=False):
    """A local cluster of ``n`` workers: the study's own (``local_cluster``), or with Dask's default
    worker environment (``dask_default_env``)."""
    import logging

    from distributed import Client, LocalCluster
    from foanalysis.studies import local_cluster

    if dask_default_env:
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=logging.ERROR)
    else:
        cluster = local_cluster(n)
    client = Client(cluster)
    client.wait_for_workers(n)
    return cluster, client


def _paired(kernel, study, rounds):
    """``rounds`` rounds of (kernel, study) in ABBA order; ``study()`` returns (its own seconds,
    result) (its wall time less any paired direct calls), ``kernel()`` its result.  Returns
    [(t_kernel, t_study, {"k": result, "s": result})]."""
    out = []
    for r in range(rounds):
        t, res = {}, {}
        for name in (("k", "s") if r % 2 == 0 else ("s", "k")):
            if name == "k":
                t0 = time.perf_counter()
                res["k"] = kernel()
                t["k"] = time.perf_counter() - t0
            else:
                t["s"], res["s"] = study()
        out.append((t["k"], t["s"], res))
    return out


def _spread(xs):
    """``"mean m +- h (95 % CI, n runs)"`` of the values ``xs`` (Student t), or the one value."""
    import statistics

    from scipy.stats import t as student

    if len(xs) < 2:
        return f"{xs[0]:.3f} (1 run)"
    m, sd = statistics.mean(xs), statistics.stdev(xs)
    h = student.ppf(0.975, len(xs) - 1) * sd / len(xs) ** 0.5
    return f"mean {m:.3f} +- {h:.3f} (95 % CI, {len(xs)} runs)"


def _overhead_rows(label, st, desc, rounds, baseline, client=None, where="serial"):
    """The rows of one study: whole runs paired with the kernel (ABBA), the kernel seconds inside
    the study's own runs, and (serial) the kernel inside the study against direct calls chunk by
    chunk (module docstring)."""
    runs = []
    paired = client is None

    def study():
        r = _study(desc, client, paired=paired)
        runs.append(r[:1] + r[2:])
        return r[0], r[1]

    pairs = _paired(lambda: _direct(st)[1], study, rounds)
    ratios = [k / s_ for k, s_, _ in pairs]
    mid = sorted(range(rounds), key=lambda i: ratios[i])[rounds // 2]
    tk, ts, res = pairs[mid]
    P = st.points
    err = _diff(res["s"], res["k"])
    t_in, k_in = min(runs)[:2]
    shares = ", ".join(f"{r[1] / r[0]:.3f}" for r in runs)
    rows = [make_row(f"study {label}: per-point cost vs the batched kernel, whole runs paired ({where})",
                     f"{P} points", f"run_study, {where} (per point)",
                     "the kernel per chunk, called directly (per point)",
                     ts / P, tk / P, err, None, "max |study - kernel| over all points and outputs", target=0.91,
                     note=(f"median of {rounds} rounds (kernel run, study run; ABBA order): kernel {tk:.3f} s, "
                           f"study {ts:.3f} s; kernel/study per round {', '.join(f'{x:.3f}' for x in ratios)} "
                           f"({_spread(ratios)}): runs seconds apart, so a change of the VM's "
                           "speed between them moves a round's ratio")),
            make_row(f"study {label}: kernel share of the study's own wall time ({where})", f"{P} points",
                     f"run_study, {where} (per point)", f"{baseline} inside that run (per point)",
                     t_in / P, k_in / P, err, None, "max |study - kernel| over all points and outputs",
                     target=0.91,
                     note=(f"the fastest of those runs: wall {t_in:.3f} s, of which {k_in:.3f} s in the kernel; "
                           f"the rest is the study's own cost (chunk columns, store creation, zarr writes not "
                           f"hidden behind the next chunk, scheduling); kernel share per run {shares} "
                           f"({_spread([r[1] / r[0] for r in runs])})"))]
    if paired:
        chunk_ratios = sorted((r[2] / r[0], r) for r in runs)
        ratio, (wall, kin, kdir) = chunk_ratios[len(runs) // 2]
        rows.append(make_row(f"study {label}: per-point cost vs the batched kernel, paired chunk by chunk ({where})",
                             f"{P} points", f"run_study, {where} (per point)",
                             "the kernel called directly on each chunk's columns, next to the study's call "
                             "(per point)",
                             wall / P, kdir / P, err, None, "max |study - kernel| over all points and outputs",
                             target=0.91,
                             note=(f"median of {len(runs)} runs: study wall {wall:.3f} s (the direct calls taken "
                                   f"out), kernel inside it {kin:.3f} s, direct calls {kdir:.3f} s (direct/inside "
                                   f"{kdir / kin:.3f}); direct/study per run "
                                   f"{', '.join(f'{x:.3f}' for x, _ in chunk_ratios)} "
                                   f"({_spread([x for x, _ in chunk_ratios])}); direct/inside per run "
                                   f"{', '.join(f'{r[2] / r[1]:.3f}' for r in runs)}")))
    return rows, runs


def _worker_rows(st, rounds):
    """The contact kernel on each chunk, in this process then in the worker, alternately: once per
    worker environment (module docstring)."""
    import statistics

    from foanalysis.studies.execute import chunk_blocks, plan_chunks

    cols = [st.columns(b) for b in chunk_blocks(st.shape, plan_chunks(st.shape, st.chunk_points))]
    args = (st.analysis, st.options)
    rows, per_env = [], {}
    for default_env, name in ((True, "Dask's default worker environment (MALLOC_TRIM_THRESHOLD_=65536)"),
                              (False, "local_cluster (MALLOC_TRIM_THRESHOLD_ unset)")):
        cluster, client = _cluster(1, dask_default_env=default_env)
        try:
            env = next(iter(client.run(lambda: os.environ.get("MALLOC_TRIM_THRESHOLD_")).values()))
            client.submit(_kernel_seconds, *args, cols[0], st.outputs, pure=False).result()  # warm-up
            here, there = [], []
            for _ in range(rounds):
                for c in cols:
                    here.append(_kernel_seconds(*args, c, st.outputs))
                    there.append(client.submit(_kernel_seconds, *args, c, st.outputs, pure=False).result())
        finally:
            client.close()
            cluster.close()
        faults = (statistics.mean(f for _, f in here), statistics.mean(f for _, f in there))
        here, there = [t for t, _ in here], [t for t, _ in there]
        ratios = [h / w for h, w in zip(here, there)]
        per_env[default_env] = ratios
        med = statistics.median(ratios)
        rows.append(make_row(f"contact kernel in a Dask worker vs in this process, {name}",
                             f"{len(ratios)} chunks of {st.chunk_points} runs",
                             "compute_chunk in the worker (median chunk)", "compute_chunk in this process (median chunk)",
                             statistics.median(there), statistics.median(here), None, None, "", target=0.91,
                             note=(f"worker MALLOC_TRIM_THRESHOLD_={env}; minor page faults per chunk: "
                                   f"{faults[0]:.0f} here, {faults[1]:.0f} in the worker; per-chunk paired ratios "
                                   "here/worker: median "
                                   f"{med:.3f}, {_spread(ratios).replace('runs', 'chunks')} (the ratio column is the "
                                   "ratio of the medians)")))
    return rows, per_env


def _kernel_seconds(analysis, options, cols, outputs):
    """Seconds and minor page faults of one ``compute_chunk`` call in the calling process."""
    import resource

    from foanalysis.studies import compute_chunk

    f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    t0 = time.perf_counter()
    compute_chunk(analysis, options, cols, outputs)
    return time.perf_counter() - t0, resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0


def _scaling_row(desc, rounds, t_end):
    """1 -> 2 workers: both clusters up at once, runs alternated in ABBA rounds (module docstring)."""
    import statistics

    from foanalysis.studies import Study

    load0 = os.getloadavg()
    clusters = {n: _cluster(n) for n in (1, 2)}
    try:
        pairs = []
        for r in range(rounds):
            t = {}
            for n in ((1, 2) if r % 2 == 0 else (2, 1)):
                t[n] = _study(desc, clusters[n][1])[0]
            pairs.append((t[1], t[2]))
    finally:
        for cluster, client in clusters.values():
            client.close()
            cluster.close()
    load1 = os.getloadavg()
    ratios = [a / b for a, b in pairs]
    t1, t2 = pairs[sorted(range(rounds), key=lambda i: ratios[i])[rounds // 2]]
    pts = Study.from_dict(desc).points
    return make_row("study contact: scaling 1 -> 2 Dask workers", f"{pts} points",
                    "LocalCluster 2 worker processes", "LocalCluster 1 worker process", t2, t1, None, None, "",
                    target=1.7,
                    note=(f"{pts // 256} chunks of 256 runs of {t_end:g} s; median of {rounds} rounds (1 and 2 "
                          f"workers, both clusters up, ABBA order): 1 worker {t1:.2f} s, 2 workers {t2:.2f} s; "
                          f"t1/t2 per round {', '.join(f'{x:.2f}' for x in ratios)} ({_spread(ratios)}, "
                          f"best {max(ratios):.2f}, mean {statistics.mean(ratios):.2f}); {os.cpu_count()} cores, "
                          f"load average (1 min) {load0[0]:.2f} before, {load1[0]:.2f} after (the 2 workers "
                          "themselves make ~2)"))


def _composed_row(label, points, runs, here_over_worker):
    """Dask: direct/study = (kernel share of the study's wall) x (kernel here / kernel in a worker),
    each factor from its own paired measurement; ``runs`` are the Dask study's (wall, kernel) runs."""
    import statistics

    shares = [k / t for t, k in runs]
    share, hw = statistics.mean(shares), statistics.mean(here_over_worker)
    est = share * hw
    wall = statistics.median(t for t, _ in runs) / points
    return make_row(f"study {label}: per-point cost vs the batched kernel, composed (Dask, 1 worker process)",
                    f"{points} points", "run_study, Dask, 1 worker process (per point, median run)",
                    "the kernel called directly (per point, = study x the composed ratio)", wall, wall * est,
                    None, None, "", target=0.91,
                    note=(f"direct/study = kernel share {share:.3f} ({_spread(shares)}) x kernel here/in a worker "
                          f"{hw:.3f} ({_spread(here_over_worker).replace('runs', 'chunks')}) = {est:.3f}"))


MARGINS_96 = {"name": "bench-break-even", "analysis": "margins",
              "grid": {"alpha": {"linspace": [1.1, 1.9, 12]}, "k_e": {"logspace": [2e3, 5e4, 8]}}}

# Each variant is one fresh interpreter (imports included, as a user's run); it prints its own
# wall time from its first line and its results' checksum.
_VARIANT = """
import time; t0 = time.perf_counter()
import json, os, sys, tempfile
import numpy as np
desc = json.loads(sys.argv[1]); how = sys.argv[2]
if __name__ == "__main__":
    if how == "direct":
        from foanalysis.studies import Study, compute_chunk
        from foanalysis.studies.execute import chunk_blocks, default_chunk_points, plan_chunks
        st = Study.from_dict(desc)
        out = {o: np.full(st.shape, np.nan) for o in st.outputs}
        for b in chunk_blocks(st.shape, plan_chunks(st.shape, default_chunk_points(st, 1))):
            res = compute_chunk(st.analysis, st.options, st.columns(b), st.outputs)
            for o in st.outputs:
                out[o][b] = res[o].reshape(tuple(s.stop - s.start for s in b))
    else:
        import zarr
        from foanalysis.studies import run_study
        folder = os.path.join(tempfile.mkdtemp(prefix="bench_be_"), "s")
        kw = {"serial": {"scheduler": "serial"}, "local": {"scheduler": "local", "workers": 2},
              "auto": {}}[how]
        r = run_study(desc, folder, progress=False, **kw)
        g = zarr.open_group(os.path.join(folder, "study.zarr"), mode="r")
        with open(os.path.join(folder, "study.json")) as f:
            out = {o: np.asarray(g[o][...]) for o in json.load(f)["description"]["outputs"]}
        print("SCHEDULER", r.scheduler)
    wall = time.perf_counter() - t0
    print("RESULT", json.dumps({"wall": wall, "sum": {o: float(np.nansum(np.where(np.isinf(v), 0, v)))
                                                      for o, v in sorted(out.items())}}))
"""

_STARTUP = """
import time, json
if __name__ == "__main__":
    from distributed import Client
    from foanalysis.studies import local_cluster
    t0 = time.perf_counter()
    cluster = local_cluster(2)
    client = Client(cluster)
    client.wait_for_workers(2)
    t1 = time.perf_counter()
    # what a worker's first margins chunk imports before its first point
    def imports():
        import importlib
        for m in ("foanalysis.paper.studies", "foanalysis.analysis.margins"):
            importlib.import_module(m)
    client.run(imports)
    t2 = time.perf_counter()
    client.close(); cluster.close()
    t3 = time.perf_counter()
    print("RESULT", json.dumps({"start": t1 - t0, "imports": t2 - t1, "close": t3 - t2, "total": t3 - t0}))
"""


def _fresh(code, *args):
    """Run ``code`` in a fresh interpreter; its RESULT line (dict), its SCHEDULER line, and its
    wall time seen from outside (interpreter start included)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [os.path.dirname(os.path.dirname(os.path.abspath(__file__))), os.environ.get("PYTHONPATH", "")])}
    t0 = time.perf_counter()
    r = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, env=env, timeout=900)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        raise RuntimeError(f"fresh-process run failed: {r.stderr[-500:]}")
    lines = dict(ln.split(" ", 1) for ln in r.stdout.splitlines() if ln.startswith(("RESULT ", "SCHEDULER ")))
    return json.loads(lines["RESULT"]), lines.get("SCHEDULER", "-"), wall


def _break_even_rows(rounds):
    from foanalysis.studies import Study, get_analysis
    from foanalysis.studies.execute import SERIAL_BREAK_EVEN_S

    desc = json.dumps(MARGINS_96)
    names = ("direct", "serial", "local", "auto")
    walls = {n: [] for n in names}
    sched, sums = {}, {}
    for r in range(rounds):
        for n in (names if r % 2 == 0 else names[::-1]):
            res, sched[n], wall = _fresh(_VARIANT, desc, n)
            walls[n].append(wall)
            sums[n] = res["sum"]
    ups = [_fresh(_STARTUP)[0] for _ in range(rounds)]
    st = Study.from_dict(MARGINS_96)
    P = st.points
    err = max(abs(sums[n][o] - sums["direct"][o]) for n in names for o in sums["direct"])
    ratios = {n: [d / w for d, w in zip(walls["direct"], walls[n])] for n in names[1:]}
    rows = []
    for n, label in (("serial", "run_study serial"), ("local", "run_study on a forced 2-worker local cluster"),
                     ("auto", "run_study, default scheduler")):
        i = sorted(range(rounds), key=lambda k: ratios[n][k])[rounds // 2]
        rows.append(make_row(f"study margins, 96 points, fresh process: {label} vs a direct loop", f"{P} points",
                             f"{label} ({sched[n]})", "compute_chunk over the same chunks, direct loop",
                             walls[n][i], walls["direct"][i], err, None,
                             "max |checksum study - direct| over the outputs", target=0.91 if n != "local" else None,
                             note=(f"median of {rounds} ABBA rounds of fresh interpreters (imports included); "
                                   f"study/direct per round {', '.join(f'{1 / x:.2f}' for x in ratios[n])}")))
    start = statistics.median(u["total"] for u in ups)
    per_point = statistics.median(walls["direct"]) / P  # imports spread over the points: an upper bound
    cost = get_analysis("margins").cost(st.options)[0]
    rows.append(make_row("local cluster start-up over a serial run (2 workers: start, analysis imports, close)",
                         "2 workers", "local_cluster(2) + Client + imports + close", "-", start, None, None, None,
                         "", note=(f"median of {rounds} fresh processes: "
                                   + "; ".join(f"start {u['start']:.2f} s, imports {u['imports']:.2f} s, close "
                                               f"{u['close']:.2f} s" for u in ups)
                                   + f". Break-even (2 workers): t_serial > 2 x {start:.2f} = {2 * start:.1f} s; "
                                   f"SERIAL_BREAK_EVEN_S = {SERIAL_BREAK_EVEN_S:g} s; per point (direct loop, "
                                   f"imports included) {per_point * 1e3:.1f} ms, the cost model says "
                                   f"{cost * 1e3:.0f} ms: break-even at ~{2 * start / cost:.0f} margins points")))
    return rows


def run(quick=False):
    from foanalysis.studies import Study

    rows = []
    reps = 3 if quick else 5  # paired rounds (odd: the median is one round)
    # warm-up: imports of xarray/zarr/dask and the kernels' first calls are not a per-point cost
    _study(_contact(8, 1, 0.2))
    _study(_stability(1000, 1) | {"outputs": ["stable"]})
    # ---------------------------------------------------------------- contact: overhead
    chunks = 4 if quick else 8  # even: the chunk-by-chunk pairs put the direct call first on half of them
    t_end = 2.0 if quick else 4.0
    desc = _contact(256, chunks, t_end)
    st = Study.from_dict(desc)
    kernel = "simulate_batch + metrics per chunk"
    rows += _overhead_rows("contact", st, desc, reps, kernel)[0]
    cluster, client = _cluster(1)
    try:
        dask_rows, dask_runs = _overhead_rows("contact", st, desc, reps, kernel, client, "Dask, 1 worker process")
    finally:
        client.close()
        cluster.close()
    worker_rows, per_env = _worker_rows(st, 1 if quick else 2)
    rows += dask_rows + [_composed_row("contact", st.points, dask_runs, per_env[False])] + worker_rows
    # ---------------------------------------------------------------- stability: overhead
    sdesc = _stability(200_000, 2 if quick else 6)
    sdesc["outputs"] = ["stable", "spectral_radius", "critical_sigma", "sigma_margin"]
    sst = Study.from_dict(sdesc)
    rows += _overhead_rows("stability", sst, sdesc, reps, "spectral_radius + critical_sigma per chunk")[0]
    # ---------------------------------------------------------------- scaling 1 -> 2 workers
    rows.append(_scaling_row(_contact(256, 8 if quick else 16, t_end), reps, t_end))
    # ---------------------------------------------------------------- serial/Dask break-even
    rows += _break_even_rows(1 if quick else 3)
    return rows


if __name__ == "__main__":
    if sys.argv[1:] == ["break-even"]:  # these rows alone (about 2 minutes on 2 shared cores)
        print(json.dumps(_break_even_rows(3), indent=1))
    else:
        print(json.dumps(run(quick=True), indent=1))

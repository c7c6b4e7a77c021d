"""Design studies: per-point cost of a study against its batched kernel called directly, and the
scaling from 1 to 2 Dask workers.

* overhead rows: the same points, chunked as the study chunks them (``chunk_points`` from the
  cost model), computed (a) by calling the analysis' kernel directly once per chunk (the
  baseline: ``foanalysis.studies.compute_chunk`` = one ``simulate_batch`` / ``spectral_radius`` +
  ``critical_sigma`` call) and (b) by ``run_study`` into a fresh zarr store, serially and on a
  1-worker local Dask cluster (processes; startup not timed).  ``ratio = kernel / study`` (1 = no
  overhead; target >= 0.91, i.e. overhead under 10 %).  Two rows each: the kernel timed in separate
  runs (best of the repeats, interleaved), and the kernel seconds inside the study's own run (timed
  around ``compute_chunk`` serially, the workers' compute intervals on Dask): on a shared machine the
  second is the one that load drifting between runs cannot move.
* scaling row: the contact study on a local cluster of 1 and of 2 single-threaded worker
  processes (``ratio = t_1 / t_2``, target >= 1.7).  The machine is shared: the note gives the
  load average before and after, which bounds what 2 cores can show.

Accuracy column: max |study value - kernel value| over every point (0 = identical numbers).
"""
import os
import shutil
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


def _study(desc, client=None):
    """Wall time of ``run_study`` into a fresh store, its results, and the seconds its chunks spent
    in the batched kernel in that same run (serial: timed around ``compute_chunk``; on Dask: the
    workers' "compute" intervals from the task stream)."""
    import numpy as np
    from foanalysis.studies import execute, open_results, run_study

    tmp = tempfile.mkdtemp(prefix="bench_study_")
    inner = [0.0]
    plain = execute.compute_chunk

    def timed(*args):
        t = time.perf_counter()
        try:
            return plain(*args)
        finally:
            inner[0] += time.perf_counter() - t

    try:
        if client is None:
            execute.compute_chunk = timed
            t0 = time.perf_counter()
            run_study(desc, os.path.join(tmp, "s"), scheduler="serial", progress=False)
            dt = time.perf_counter() - t0
        else:
            from distributed import get_task_stream

            with get_task_stream(client) as ts:
                t0 = time.perf_counter()
                run_study(desc, os.path.join(tmp, "s"), client=client, progress=False)
                dt = time.perf_counter() - t0
            inner[0] = sum(ss["stop"] - ss["start"] for task in ts.data for ss in task["startstops"]
                           if ss["action"] == "compute")
        ds = open_results(os.path.join(tmp, "s"))
        return dt, {o: np.asarray(ds[o].values) for o in desc["outputs"]}, inner[0]
    finally:
        execute.compute_chunk = plain
        shutil.rmtree(tmp, ignore_errors=True)


def _diff(a, b):
    import numpy as np

    return max(float(np.nanmax(np.abs(a[o] - b[o]))) if np.isfinite(a[o]).any() else 0.0 for o in b)


def _cluster(n):
    import logging

    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=logging.ERROR)
    client = Client(cluster)
    client.wait_for_workers(n)
    return cluster, client


def _overhead_rows(label, st, desc, reps, baseline, client=None, where="serial"):
    """Two rows for one study: against the kernel timed separately (best of ``reps`` interleaved),
    and against the kernel seconds inside the same run (immune to load that drifts between runs)."""
    runs = []

    def study():
        dt, out, inner = _study(desc, client)
        runs.append((dt, inner))
        return out

    best, res = side_by_side({"kernel": lambda: _direct(st), "study": study}, reps, warmup=False, stat="min")
    P = st.points
    err = _diff(res["study"], res["kernel"][1])
    t_in, k_in = min(runs)
    share = k_in / t_in
    shares = ", ".join(f"{k / t:.3f}" for t, k in runs)
    rows = [make_row(f"study {label}: per-point cost vs the batched kernel ({where})", f"{P} points",
                     f"run_study, {where} (per point)", "the kernel per chunk, called directly (per point)",
                     best["study"] / P, best["kernel"] / P, err, None,
                     "max |study - kernel| over all points and outputs", target=0.91,
                     note=(f"best of {reps} interleaved: kernel {best['kernel']:.3f} s, study {best['study']:.3f} s "
                           "(separate runs: load that changes between them moves this ratio both ways)")),
            make_row(f"study {label}: kernel share of the study's own wall time ({where})", f"{P} points",
                     f"run_study, {where} (per point)", f"{baseline} inside that run (per point)",
                     t_in / P, k_in / P, err, None, "max |study - kernel| over all points and outputs",
                     target=0.91,
                     note=(f"the same runs: wall {t_in:.3f} s, of which {k_in:.3f} s in the kernel; the rest is the "
                           f"study's own cost (chunk columns, store creation, zarr writes, scheduling); kernel share "
                           f"per run {shares}"))]
    return rows


def run(quick=False):
    from foanalysis.studies import Study

    rows = []
    load0 = os.getloadavg()
    reps = 2 if quick else 5  # best of 5: separate runs of 5-8 s on this shared VM vary by up to 25 %
    # warm-up: imports of xarray/zarr/dask and the kernels' first calls are not a per-point cost
    _study(_contact(8, 1, 0.2))
    _study(_stability(1000, 1) | {"outputs": ["stable"]})
    # ---------------------------------------------------------------- contact: overhead
    chunks = 4 if quick else 8
    t_end = 2.0 if quick else 4.0
    desc = _contact(256, chunks, t_end)
    st = Study.from_dict(desc)
    kernel = "simulate_batch + metrics per chunk"
    rows += _overhead_rows("contact", st, desc, reps, kernel)
    cluster, client = _cluster(1)
    try:
        rows += _overhead_rows("contact", st, desc, reps, kernel, client, "Dask, 1 worker process")
    finally:
        client.close()
        cluster.close()
    # ---------------------------------------------------------------- stability: overhead
    sdesc = _stability(200_000, 2 if quick else 5)
    sdesc["outputs"] = ["stable", "spectral_radius", "critical_sigma", "sigma_margin"]
    sst = Study.from_dict(sdesc)
    rows += _overhead_rows("stability", sst, sdesc, reps, "spectral_radius + critical_sigma per chunk")
    # ---------------------------------------------------------------- scaling 1 -> 2 workers
    sc_desc = _contact(256, 8 if quick else 16, t_end)
    times = {}
    for n in (1, 2):
        cluster, client = _cluster(n)
        try:
            times[n] = min(_study(sc_desc, client)[0] for _ in range(reps))
        finally:
            client.close()
            cluster.close()
    load1 = os.getloadavg()
    pts = Study.from_dict(sc_desc).points
    rows.append(make_row("study contact: scaling 1 -> 2 Dask workers", f"{pts} points",
                         "LocalCluster 2 worker processes", "LocalCluster 1 worker process", times[2], times[1],
                         None, None, "", target=1.7,
                         note=(f"{pts // 256} chunks of 256 runs of {t_end:g} s, best of {reps}; 1 worker "
                               f"{times[1]:.2f} s, 2 workers {times[2]:.2f} s; {os.cpu_count()} cores, load average "
                               f"(1 min) {load0[0]:.2f} before, {load1[0]:.2f} after (shared machine: other "
                               "processes take cores from the 2 workers)")))
    return rows


if __name__ == "__main__":
    import json

    print(json.dumps(run(quick=True), indent=1))

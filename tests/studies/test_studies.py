"""Design studies: description validation, chunk values against direct kernel calls, identity of
Dask / serial / chunkings, resume by chunk counts, retries, the stored format, summaries, CLI."""
import json
import math
import os
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from foanalysis.errors import ParameterError, ParseError
from foanalysis.studies import (
    ANALYSES,
    Study,
    StudyError,
    get_analysis,
    histogram,
    load_study,
    open_results,
    plan_chunks,
    register_analysis,
    run_study,
    stability_map,
    summarize,
)
from foanalysis.studies.execute import chunk_blocks

STAB = {"analysis": "stability", "chunk_points": 40, "seed": 3,
        "grid": {"alpha": {"linspace": [1.1, 1.9, 5]}, "sigma": {"logspace": [1e-3, 1.0, 9]}},
        "sample": {"k_e": {"dist": "loguniform", "low": 2e3, "high": 5e4}}, "samples": 6}

CONTACT = {"analysis": "contact", "outputs": ["overshoot_N", "steady_state_error_N", "settling_time_s", "stable"],
           "chunk_points": 4, "seed": 1, "fixed": {"t_end": 1.0},
           "grid": {"alpha": [1.3, 1.7], "k_e": [4e3, 3.2e4]},  # k_e / 8000 exact: the oracle is bitwise
           "sample": {"m": {"dist": "uniform", "low": 0.64, "high": 0.96}}, "samples": 3}


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster, \
            Client(cluster) as c:
        yield c


def _values(folder, outputs):
    ds = open_results(folder)
    return {o: np.asarray(ds[o].values) for o in outputs}


# ------------------------------------------------------------------ description
BAD = [
    # the list goes on with analyses registered later (the paper's own): only its start is fixed
    ({"analysis": "nope"}, ParameterError, "analysis must be one of system, stability, contact, margins, quadruped.*, got 'nope'"),
    ({**STAB, "grid": {"gamma": [1, 2]}}, ParameterError, "gamma is not a parameter of the stability analysis"),
    ({**STAB, "sample": {"k_e": {"dist": "cauchy", "low": 1, "high": 2}}}, ParameterError,
     "dist must be one of uniform, normal, loguniform, got 'cauchy'"),
    ({**STAB, "grid": {"alpha": {"linspace": [1.3, 1.3, 4]}}}, ParameterError, r"range is empty \(start = stop = 1.3\)"),
    ({**STAB, "grid": {"alpha": {"linspace": [1.1, 1.3, 0]}}}, ParameterError, r"count must be an integer in \[1, inf\]"),
    ({**STAB, "grid": {"alpha": []}}, ParameterError, "values must be a non-empty list"),
    ({**STAB, "grid": {"alpha": [1.2, 2.4]}}, ParameterError, r"alpha must be in \(1, 2\), got 2.4 \(grid alpha\)"),
    ({**STAB, "samples": 0}, ParameterError, r"samples must be an integer in \[1, inf\], got 0"),
    ({"analysis": "stability", "samples": 5}, ParameterError, r"samples = 5 needs sampled parameters in \[sample\]"),
    ({**STAB, "sample": {"k_e": {"dist": "uniform", "low": 5e4, "high": 2e3}}}, ParameterError,
     "the range is empty: low must be < high"),
    ({**STAB, "sample": {"k_e": {"dist": "normal", "mean": 8e3, "std": 0}}}, ParameterError, r"std must be in \(0, inf\)"),
    ({**STAB, "sample": {"k_e": {"dist": "normal", "mean": 100.0, "std": 1e3}}}, ParameterError,
     r"k_e must be in \(0, inf\), got -.* \(sample k_e: normal draw; truncate it with low/high\)"),
    ({**STAB, "outputs": ["overshoot_N"]}, ParameterError, "'overshoot_N' is not an output of the stability analysis"),
    ({**STAB, "colour": 1}, ParseError, "unknown key 'colour'"),
    ({**STAB, "fixed": {"alpha": 1.3}}, ParameterError, r"alpha is both in \[fixed\] and \[grid\]"),
    ({**CONTACT, "fixed": {"controller": "pid"}}, ParameterError, "controller must be one of io-ic"),
    ({**CONTACT, "sample": {**CONTACT["sample"], "samples": 4}}, ParameterError,
     r"samples is not a parameter of the contact analysis.*top-level keys go before the first \[table\]"),
    ({**CONTACT, "fixed": {"t_end": -1.0}}, ParameterError, r"t_end must be in \(0, inf\), got -1"),
]


@pytest.mark.parametrize("desc, exc, match", BAD)
def test_bad_descriptions_name_the_parameter(desc, exc, match):
    with pytest.raises(exc, match=match):
        Study.from_dict(desc)


def test_toml_file_and_its_errors(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('analysis = "stability"\nsamples = 4\nseed = 9\n[grid]\nalpha = { linspace = [1.1, 1.9, 3] }\n'
                 '[sample]\nk_e = { dist = "uniform", low = 2e3, high = 5e4 }\n')
    st = load_study(str(p))
    assert st.dims == ("alpha", "sample") and st.shape == (3, 4) and st.points == 12
    # the sample is numpy's default_rng(seed) in the order of [sample]: an independent draw agrees
    np.testing.assert_array_equal(st.sample_values()["k_e"], np.random.default_rng(9).uniform(2e3, 5e4, 4))
    p.write_text('analysis = "stability"\n[grid\n')
    with pytest.raises(ParseError, match=r"s.toml is not valid TOML: .*line 2"):
        load_study(str(p))


def test_normal_truncation_keeps_the_range():
    st = Study.from_dict({**STAB, "sample": {"k_e": {"dist": "normal", "mean": 100.0, "std": 1e3, "low": 1.0}},
                          "samples": 200})
    v = st.sample_values()["k_e"]
    assert v.min() >= 1.0 and v.size == 200 and np.unique(v).size == 200


def test_chunks_tile_the_index_space():
    shape = (5, 9, 6)
    cs = plan_chunks(shape, 40)
    assert cs == (1, 6, 6)
    cover = np.zeros(shape, int)
    for b in chunk_blocks(shape, cs):
        cover[b] += 1
    assert np.all(cover == 1)


# ------------------------------------------------------------------ values against the kernels
def test_stability_chunks_equal_direct_kernel_calls(tmp_path):
    from foanalysis.paper.bounds import sigma_bound_printed
    from foanalysis.paper.sampled_data import critical_sigma, spectral_radius

    st = Study.from_dict(STAB)
    run_study(st, str(tmp_path / "s"), scheduler="serial", progress=False)
    got = _values(str(tmp_path / "s"), st.outputs)
    ds = open_results(str(tmp_path / "s"))
    a, s, k = np.meshgrid(ds.alpha.values, ds.sigma.values, ds.k_e.values, indexing="ij")
    rho = spectral_radius(s, a - 1, 0.004, 1.0, 44.0, k)
    np.testing.assert_array_equal(got["spectral_radius"], rho)
    np.testing.assert_array_equal(got["stable"], (rho < 1).astype(float))
    np.testing.assert_array_equal(got["critical_sigma"], critical_sigma(a - 1, 0.004, 1.0, 44.0, k))
    np.testing.assert_array_equal(got["printed_bound"], sigma_bound_printed(a - 1, 0.004, 1.0, 44.0))
    # the paper's point: sigma = 0.05 at alpha = 1.3, k_e = 8000 is stable with critical 0.1901
    assert round(float(critical_sigma(0.3, 0.004, 1, 44, 8000)), 4) == 0.1901


def test_contact_chunk_equals_the_scenario_api(tmp_path):
    """Each point of the study equals one simulate_contact run with that point's scenario."""
    from foanalysis.paper.params import ContactScenario
    from foanalysis.paper.simulation import simulate_contact

    st = Study.from_dict(CONTACT)
    run_study(st, str(tmp_path / "c"), scheduler="serial", progress=False)
    ds = open_results(str(tmp_path / "c"))
    for i, a in enumerate(ds.alpha.values):
        for j, k in enumerate(ds.k_e.values):
            for n, m in enumerate(ds.m.values):
                sc = ContactScenario(k_e=k, k_e_amplitude=800.0 * k / 8000.0, m=m)
                with _quiet():
                    r = simulate_contact("fo-aic", 0.05, alpha=a, t_end=1.0, scenario=sc)
                for o in ("overshoot_N", "steady_state_error_N", "settling_time_s", "stable"):
                    np.testing.assert_array_equal(ds[o].values[i, j, n], r.metrics[o][0], err_msg=o)
    assert set(np.unique(ds["stable"].values)) == {0.0, 1.0}  # both kinds of run are compared


class _quiet:
    def __enter__(self):
        import warnings

        self.w = warnings.catch_warnings()
        self.w.__enter__()
        warnings.simplefilter("ignore")

    def __exit__(self, *a):
        self.w.__exit__(*a)


def test_write_chunk_writes_its_block_and_marks_it_done(tmp_path):
    # oracle: the zarr arrays read directly, against values placed by hand
    import zarr

    from foanalysis.studies.store import STORE_NAME, done_chunks, write_chunk

    folder = str(tmp_path / "w")
    run_study(STAB, folder, scheduler="serial", progress=False, stop_after=1)
    with open(os.path.join(folder, "study.json")) as f:
        rec = json.load(f)
    st = Study.from_dict(STAB)
    blocks = chunk_blocks(st.shape, tuple(rec["chunk_shape"]))
    cid = next(i for i, d in enumerate(done_chunks(folder)) if not d)
    block = blocks[cid]
    shape = tuple(b.stop - b.start for b in block)
    values = {o: np.arange(math.prod(shape), dtype=float).reshape(shape) + k for k, o in enumerate(st.outputs)}
    before = done_chunks(folder)
    write_chunk(folder, cid, block, values, st.outputs)
    g = zarr.open_group(os.path.join(folder, STORE_NAME), mode="r")
    for o in st.outputs:
        np.testing.assert_array_equal(np.asarray(g[o][block]), values[o])
    after = done_chunks(folder)
    assert after[cid] and not before[cid] and np.array_equal(np.delete(after, cid), np.delete(before, cid))
    untouched = blocks[next(i for i, d in enumerate(after) if not d)]
    assert np.all(np.isnan(np.asarray(g[st.outputs[0]][untouched])))


def test_per_run_parameters_equal_separate_scenarios():
    from foanalysis.paper.params import ContactScenario, ImpedanceParams
    from foanalysis.paper.simulation.api import run_group
    from foanalysis.paper.simulation.loop import simulate_batch

    cases = [(8000.0, 0.8, 1.0, 1.0, 3.0), (20000.0, 0.7, 1.2, 0.5, 2.0), (4000.0, 0.9, 1.0, 1.5, 4.0)]
    k, m, md, cv, fc = (np.array(c) for c in zip(*cases))
    g = [run_group("fo-aic", [0.05, 0.05, 0.02], [1.3, 1.5, 1.3], 0.0, "gl")]
    r = simulate_batch(g, t_end=1.0, per_run={"k_e": k, "m": m, "m_d": md, "c_v": cv, "F_c": fc})
    for i in range(3):
        gi = [run_group("fo-aic", r.sigma_param[i], r.alpha[i], 0.0, "gl")]
        sc = ContactScenario(k_e=k[i], k_e_amplitude=0.1 * k[i], m=m[i], c_v=cv[i], F_c=fc[i])
        ri = simulate_batch(gi, t_end=1.0, scenario=sc, params=ImpedanceParams(m_d=md[i]))
        np.testing.assert_allclose(r.force[i], ri.force[0], rtol=1e-12, atol=1e-10)
    with pytest.raises(ParameterError, match=r"per_run\['m'\] must have one value per run, shape \(3,\)"):
        simulate_batch(g, t_end=0.1, per_run={"m": [1.0, 2.0]})
    with pytest.raises(ParameterError, match=r"m must be in \(0, inf\), got -1"):
        simulate_batch(g, t_end=0.1, per_run={"m": [1.0, -1.0, 1.0]})


# ------------------------------------------------------------------ identity
def test_dask_and_chunkings_are_identical_to_serial(tmp_path, client):
    outs = CONTACT["outputs"]
    run_study(CONTACT, str(tmp_path / "serial"), scheduler="serial", progress=False)
    ref = _values(str(tmp_path / "serial"), outs)
    assert np.isfinite(ref["overshoot_N"]).all() and set(np.unique(ref["stable"])) == {0.0, 1.0}
    for name, desc in (("dask", CONTACT), ("one", {**CONTACT, "chunk_points": 1}),
                       ("all", {**CONTACT, "chunk_points": 12})):
        run_study(desc, str(tmp_path / name), client=client if name != "all" else None,
                  scheduler="serial", progress=False)
        got = _values(str(tmp_path / name), outs)
        for o in outs:
            np.testing.assert_array_equal(got[o], ref[o], err_msg=f"{name} {o}")


# ------------------------------------------------------------------ resume, retries
@pytest.fixture
def counting():
    """A stability analysis that counts its chunk calls and can be told to fail."""
    base = get_analysis("stability")
    state = {"calls": 0, "fail": {}, "raise": RuntimeError}

    def compute(options, cols):
        state["calls"] += 1
        key = round(float(cols["alpha"][0]), 6), round(float(cols["sigma"][0]), 9)
        left = state["fail"].get(key, 0)
        if left:
            state["fail"][key] = left - 1
            raise state["raise"](f"injected failure at alpha={key[0]}")
        return base.compute(options, cols)

    register_analysis(replace(base, name="counting", compute=compute))
    yield state
    ANALYSES.pop("counting")


def _counting(**kw):
    return {**STAB, "analysis": "counting", **kw}


def _blocks(desc):
    st = Study.from_dict(desc)
    return chunk_blocks(st.shape, plan_chunks(st.shape, st.chunk_points))


def _size(block):
    return int(np.prod([b.stop - b.start for b in block]))


@pytest.mark.parametrize("use_dask", [False, True])
def test_resume_computes_only_missing_chunks(tmp_path, counting, client, use_dask):
    desc = _counting()
    st = Study.from_dict(desc)
    blocks = _blocks(desc)
    n = len(blocks)
    assert n == 10  # (1, 6, 6) chunks of the (5, 9, 6) study
    kw = {"client": client} if use_dask else {"scheduler": "serial"}
    r1 = run_study(desc, str(tmp_path / "r"), progress=False, stop_after=4, **kw)
    assert len(r1.computed) == 4 and counting["calls"] == 4 and not r1.complete
    s = summarize(str(tmp_path / "r"))
    assert s["chunks_done"] == 4 and s["points"] == st.points
    assert s["completed"] == sum(_size(blocks[i]) for i in r1.computed) == 108
    r2 = run_study(desc, str(tmp_path / "r"), progress=False, **kw)
    assert r2.skipped == 4 and len(r2.computed) == n - 4 and counting["calls"] == n and r2.complete
    assert set(r1.computed).isdisjoint(r2.computed)
    r3 = run_study({**desc, "chunk_points": 7}, str(tmp_path / "r"), progress=False, **kw)
    assert r3.computed == [] and counting["calls"] == n and r3.chunk_shape == (1, 6, 6)  # the stored chunking
    run_study({**desc, "analysis": "stability"}, str(tmp_path / "ref"), scheduler="serial", progress=False)
    for o in st.outputs:
        np.testing.assert_array_equal(_values(str(tmp_path / "r"), [o])[o], _values(str(tmp_path / "ref"), [o])[o])


def test_interrupted_run_resumes(tmp_path, counting):
    """A run killed in the middle (KeyboardInterrupt inside a chunk) keeps its finished chunks."""
    desc = _counting()
    counting["fail"][(1.3, 0.001)] = 1
    counting["raise"] = KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        run_study(desc, str(tmp_path / "k"), scheduler="serial", progress=False)
    done_before = summarize(str(tmp_path / "k"))["chunks_done"]
    assert done_before == 2  # chunks 0, 1 (alpha = 1.1), then the first of alpha = 1.3 was interrupted
    calls = counting["calls"]
    r = run_study(desc, str(tmp_path / "k"), scheduler="serial", progress=False)
    assert r.skipped == done_before and counting["calls"] - calls == 10 - done_before and r.complete


def test_failed_background_write_is_raised_not_dropped(tmp_path, monkeypatch):
    """Serial runs write a chunk on a background thread while the next one computes: a write that
    fails surfaces as the run's error, and its chunk is not marked done (the rerun computes it)."""
    from foanalysis.studies import store

    plain = store.Writer.write

    def write(self, cid, block, results, outputs):
        if cid == 3:
            raise OSError("disk full (injected)")
        return plain(self, cid, block, results, outputs)

    monkeypatch.setattr(store.Writer, "write", write)
    with pytest.raises(OSError, match="disk full"):
        run_study(STAB, str(tmp_path / "w"), scheduler="serial", progress=False)
    done = store.done_chunks(str(tmp_path / "w"))
    assert not done[3] and done[:3].all() and not done[5:].any()  # chunk 4 computed, its write never started
    monkeypatch.setattr(store.Writer, "write", plain)
    r = run_study(STAB, str(tmp_path / "w"), scheduler="serial", progress=False)
    assert sorted(r.computed) == [i for i in range(10) if not done[i]] and r.complete


@pytest.mark.parametrize("use_dask", [False, True])
def test_failing_chunk_is_retried_then_reported(tmp_path, counting, client, use_dask, capsys):
    kw = {"client": client} if use_dask else {"scheduler": "serial"}
    counting["fail"][(1.1, 0.001)] = 1          # fails once: the retry succeeds
    counting["fail"][(1.5, 0.001)] = 99         # always fails
    desc = _counting(retries=2)
    r = run_study(desc, str(tmp_path / "f"), progress=False, **kw)
    bad = 4  # alpha index 2 (1.5), first sigma block
    assert _blocks(desc)[bad][:2] == (slice(2, 3), slice(0, 6))
    assert r.retried == 1 + 2 and list(r.failed) == [bad] and "injected failure at alpha=1.5" in r.failed[bad]
    assert sorted(r.computed) == [i for i in range(10) if i != bad] and not r.complete
    err = capsys.readouterr().err
    assert f"chunk {bad} failed after 2 retries" in err and "retry 1/2" in err
    s = summarize(str(tmp_path / "f"))
    assert s["failed_chunks"] == {str(bad): r.failed[bad]} and s["completed"] == s["points"] - 36
    with open(tmp_path / "f" / "failed.json") as f:
        assert json.load(f) == {str(bad): r.failed[bad]}
    # the failed chunk's points are not in the statistics: they are NaN in the store
    assert np.isnan(open_results(str(tmp_path / "f"))["spectral_radius"].sel(alpha=1.5).values[:5]).all()
    counting["fail"].clear()
    r2 = run_study(desc, str(tmp_path / "f"), progress=False, **kw)
    assert r2.computed == [bad] and r2.complete and not (tmp_path / "f" / "failed.json").exists()


# ------------------------------------------------------------------ the stored format
def test_store_reads_back_with_coordinates_and_record(tmp_path):
    import xarray as xr
    import foanalysis

    st = Study.from_dict(STAB)
    run_study(st, str(tmp_path / "s"), scheduler="serial", progress=False)
    ds = xr.open_zarr(str(tmp_path / "s" / "study.zarr"), consolidated=False)
    assert ds["spectral_radius"].dims == ("alpha", "sample", "sigma")[:0] + ("alpha", "sigma", "sample")
    np.testing.assert_allclose(ds.alpha.values, np.linspace(1.1, 1.9, 5))
    np.testing.assert_allclose(ds.sigma.values, np.geomspace(1e-3, 1.0, 9))
    rng = np.random.default_rng(3)
    np.testing.assert_array_equal(ds.k_e.values, np.exp(rng.uniform(math.log(2e3), math.log(5e4), 6)))
    assert ds.k_e.dims == ("sample",)
    assert json.loads(ds.attrs["study_description"])["grid"]["sigma"] == {"logspace": [1e-3, 1.0, 9]}
    assert ds.attrs["foanalysis_version"] == foanalysis.__version__ and ds.attrs["seed"] == 3
    assert ds["spectral_radius"].encoding["chunks"] == (1, 9, 6)[:0] + tuple(ds.attrs["chunk_shape"])
    # label-based slicing works as a user expects
    one = ds["stable"].sel(alpha=1.3, sigma=1e-3, method="nearest").values
    assert one.shape == (6,) and np.all(one == 1.0)


def test_other_study_in_the_folder_is_refused(tmp_path):
    run_study(STAB, str(tmp_path / "s"), scheduler="serial", progress=False, stop_after=1)
    with pytest.raises(StudyError, match="holds a different study"):
        run_study({**STAB, "seed": 4}, str(tmp_path / "s"), scheduler="serial", progress=False)
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "x.txt").write_text("x")
    with pytest.raises(StudyError, match="exists and is not a study folder"):
        run_study(STAB, str(tmp_path / "junk"), scheduler="serial", progress=False)


def test_estimates_refuse_before_work(tmp_path):
    # 1e6 ten-second contact runs: ~20 ms each on this machine, about 10 h on one worker
    big = {"analysis": "contact", "fixed": {"t_end": 10.0}, "samples": 10000, "max_hours": 2.0,
           "grid": {"alpha": {"linspace": [1.1, 1.9, 100]}},
           "sample": {"m": {"dist": "uniform", "low": 0.6, "high": 1.0}}}
    with pytest.raises(StudyError, match=r"estimated at ([5-9]|1[0-9])\.?[0-9]* h on 1 worker\(s\) \(1000000 points.*max_hours is 2:"):
        # stop_after=0: were the estimate to pass, nothing would be computed (and the store would exist)
        run_study(big, str(tmp_path / "big"), scheduler="serial", workers=1, progress=False, stop_after=0)
    assert not (tmp_path / "big").exists()
    with pytest.raises(StudyError, match=r"needs an estimated .* GB .* 1e-06 GB is available"):
        run_study({**STAB, "max_memory_gb": 1e-6}, str(tmp_path / "mem"), scheduler="serial", progress=False,
                  stop_after=0)
    assert not (tmp_path / "mem").exists()


def test_local_cluster_workers_run_without_malloc_trim(monkeypatch):
    """The study's local cluster spawns its workers without MALLOC_TRIM_THRESHOLD_, even when an
    earlier Dask nanny left it in os.environ, and puts this process' value back."""
    from distributed import Client

    from foanalysis.studies import local_cluster

    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "65536")
    cluster = local_cluster(1)
    try:
        with Client(cluster) as c:
            env = c.run(lambda: __import__("os").environ.get("MALLOC_TRIM_THRESHOLD_"))
    finally:
        cluster.close()
    assert list(env.values()) == [None]
    assert os.environ["MALLOC_TRIM_THRESHOLD_"] == "65536"


def test_unreachable_scheduler_is_one_error(tmp_path):
    with pytest.raises(StudyError, match=r"scheduler 'tcp://127.0.0.1:1' is unreachable"):
        run_study(STAB, str(tmp_path / "u"), scheduler="tcp://127.0.0.1:1", timeout=0.5, progress=False)


# ------------------------------------------------------------------ summaries and figures
def test_summary_numbers_against_numpy(tmp_path):
    from foanalysis.paper.sampled_data import spectral_radius

    run_study(STAB, str(tmp_path / "s"), scheduler="serial", progress=False)
    s = summarize(str(tmp_path / "s"))
    ds = open_results(str(tmp_path / "s"))
    a, sg, k = np.meshgrid(ds.alpha.values, ds.sigma.values, ds.k_e.values, indexing="ij")
    rho = spectral_radius(sg, a - 1, 0.004, 1.0, 44.0, k)
    assert s["points"] == s["completed"] == rho.size
    assert s["stable_fraction"] == pytest.approx(np.mean(rho < 1), abs=0)
    m = s["metrics"]["spectral_radius"]
    assert (m["min"], m["max"]) == (rho.min(), rho.max())
    assert m["p05"] == pytest.approx(np.percentile(rho, 5)) and m["p95"] == pytest.approx(np.percentile(rho, 95))
    row = s["per_parameter"]["sigma"][-1]
    assert row["value"] == 1.0 and row["stable_fraction"] == pytest.approx(np.mean(rho[:, -1] < 1))
    assert row["spectral_radius"]["worst"] == rho[:, -1].max()
    assert 0 < s["stable_fraction"] < 1


def test_stability_map_and_histogram(tmp_path):
    from foanalysis.plotting.studies import plot_study_histogram, plot_study_map
    from foanalysis.paper.sampled_data import spectral_radius

    run_study(STAB, str(tmp_path / "s"), scheduler="serial", progress=False)
    ds = open_results(str(tmp_path / "s"))
    a, sg, k = np.meshgrid(ds.alpha.values, ds.sigma.values, ds.k_e.values, indexing="ij")
    stable = spectral_radius(sg, a - 1, 0.004, 1.0, 44.0, k) < 1
    m = stability_map(str(tmp_path / "s"), "sigma", "alpha", reduce="min")
    np.testing.assert_array_equal(m.values, stable.min(axis=2).astype(float))
    assert m.reduced_over == ("sample",)
    fig = plot_study_map(m)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "sigma" and ax.get_ylabel() == "alpha" and ax.get_xscale() == "log"
    np.testing.assert_array_equal(np.asarray(ax.collections[0].get_array()).reshape(m.values.shape), m.values)
    h = histogram(str(tmp_path / "s"), "spectral_radius", bins=10)
    assert h.counts.sum() == stable.size and h.nan == 0
    fig = plot_study_histogram(h)
    assert fig.axes[0].get_xlabel() == "spectral_radius"
    # the results' own .plot() delegates to the same functions
    ax = m.plot().axes[0]
    np.testing.assert_array_equal(np.asarray(ax.collections[0].get_array()).reshape(m.values.shape), m.values)
    assert h.plot().axes[0].get_xlabel() == "spectral_radius"
    with pytest.raises(ParameterError, match="map x must be one of the grid parameters alpha, sigma, got 'k_e'"):
        stability_map(str(tmp_path / "s"), "k_e", "alpha")
    with pytest.raises(ParameterError, match="reduce must be one of mean, min, max, got 'median'"):
        stability_map(str(tmp_path / "s"), "sigma", "alpha", reduce="median")


# ------------------------------------------------------------------ CLI
def _cli(capsys, *args):
    from foanalysis.cli import main

    capsys.readouterr()
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_cli_run_show_json_and_errors(tmp_path, capsys):
    f = tmp_path / "s.toml"
    f.write_text('analysis = "stability"\nchunk_points = 20\n[grid]\nalpha = { linspace = [1.1, 1.9, 4] }\n'
                 'sigma = { logspace = [1e-3, 1.0, 10] }\n')
    # the real entry point once, as a user runs it
    env = {**os.environ, "PYTHONPATH": os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))}
    r = subprocess.run([sys.executable, "-m", "foanalysis", "study", "run", str(f), "--out", str(tmp_path / "o"),
                        "--scheduler", "serial", "--json"], capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["points"] == doc["completed"] == 40 and 0 < doc["stable_fraction"] < 1
    assert set(doc["metrics"]["spectral_radius"]) >= {"min", "max", "mean", "p05", "p95"}
    assert doc["run"]["computed_chunks"] == 2 and "study [" in r.stderr
    code, out, err = _cli(capsys, "study", "show", str(tmp_path / "o"), "--json", "--reduce", "min")
    assert code == 0, err
    assert json.loads(out)["stable_fraction"] == doc["stable_fraction"]
    assert os.path.exists(tmp_path / "o" / "figures" / "map_stable_alpha_sigma_min.png")
    code, out, err = _cli(capsys, "study", "show", str(tmp_path / "o"), "--no-figures")
    assert "stable fraction" in out and "per sigma:" in out
    bad = tmp_path / "bad.toml"
    for text, msg in (('analysis = "stability"\n[grid]\nalpha = [1.2, 2.5]\n', "alpha must be in (1, 2), got 2.5"),
                      ('analysis = "contact"\nsamples = 2\n[sample]\nm = { dist = "gamma", low = 1, high = 2 }\n',
                       "dist must be one of uniform, normal, loguniform"),
                      ('analysis = "margin"\n', "analysis must be one of system, stability, contact, margins, quadruped")):
        bad.write_text(text)
        code, out, err = _cli(capsys, "study", "run", str(bad), "--out", str(tmp_path / "b"), "--scheduler", "serial")
        assert code == 2 and msg in err and len(err.strip().splitlines()) == 1, err
    code, out, err = _cli(capsys, "study", "run", str(f), "--out", str(tmp_path / "u"),
                          "--scheduler", "tcp://127.0.0.1:1", "--timeout", "0.5")
    assert code == 2 and "unreachable" in err and len(err.strip().splitlines()) == 1, err
    code, out, err = _cli(capsys, "study", "show", str(tmp_path / "nothing"))
    assert code == 2 and "no study.zarr" in err


def test_margins_chunk_equals_direct_calls(tmp_path):
    from foanalysis.analysis.margins import stability_margins
    from foanalysis.paper.impedance import fo_admittance_system
    from foanalysis.paper.params import ImpedanceParams

    desc = {"analysis": "margins", "grid": {"alpha": [1.3, 1.8]}, "fixed": {"k_e": 2e4}}
    run_study(desc, str(tmp_path / "m"), scheduler="serial", progress=False)
    ds = open_results(str(tmp_path / "m"))
    for i, a in enumerate((1.3, 1.8)):
        r = stability_margins(2e4 * fo_admittance_system(ImpedanceParams(alpha=a)))
        assert ds["phase_margin_deg"].values[i] == r.phase_margin_deg
        assert ds["peak_complementary_sensitivity"].values[i] == r.peak_complementary_sensitivity
        assert ds["stable"].values[i] == float(r.stable)
    assert ds["phase_margin_deg"].values[0] > ds["phase_margin_deg"].values[1]  # less damping at alpha -> 2


def test_example_studies_parse():
    root = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "studies")
    small = load_study(os.path.join(root, "fo_aic_robustness.toml"))
    full = load_study(os.path.join(root, "fo_aic_robustness_full.toml"))
    assert small.analysis == full.analysis == "contact" and small.options["controller"] == "fo-aic"
    assert small.grid["k_e"][0] == 2e3 and small.grid["k_e"][-1] == pytest.approx(5e4)
    assert full.points > 50 * small.points
    assert load_study(os.path.join(root, "sigma_bound_map.toml")).analysis == "stability"
    own = load_study(os.path.join(root, "own_system_margins.toml"))
    assert own.analysis == "system" and own.dims == ("k", "a", "L") and own.points == 96
    quad = load_study(os.path.join(root, "quadruped_contact_softness.toml"))
    assert quad.analysis == "quadruped" and quad.dims == ("alpha", "sample") and quad.points == 12

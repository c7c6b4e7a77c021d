"""Studies under bad input and accidents (issue 28): limits checked from the description's sizes
before anything is built, argument validation, damaged, partial and half-created folders, a crash
in the middle of a chunk's write, Ctrl-C under a local Dask cluster, the serial/Dask default."""
import json
import math
import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from foanalysis.errors import ParameterError
from foanalysis.studies import Study, StudyError, open_results, run_study, summarize
from foanalysis.studies import cluster, execute, spec, store

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# 5 x 4 x 3 = 60 points in 10 chunks of (1, 2, 3): small, but several chunks per output
STAB = {"analysis": "stability", "chunk_points": 6, "seed": 3,
        "grid": {"alpha": {"linspace": [1.1, 1.9, 5]}, "sigma": {"logspace": [1e-3, 1.0, 4]}},
        "sample": {"k_e": {"dist": "loguniform", "low": 2e3, "high": 5e4}}, "samples": 3}
N_CHUNKS = 10


def _toml(path, text):
    path.write_text(text)
    return str(path)


def _values(folder):
    ds = open_results(folder)
    return {o: np.asarray(ds[o].values) for o in Study.from_dict(STAB).outputs}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """An uninterrupted serial run: the arrays every repaired folder must end up with."""
    folder = str(tmp_path_factory.mktemp("ref") / "s")
    run_study(STAB, folder, scheduler="serial", progress=False)
    return _values(folder)


def _assert_equal(folder, reference):
    got = _values(folder)
    for o, v in reference.items():
        np.testing.assert_array_equal(got[o], v, err_msg=o)
    s = summarize(folder)
    assert s["completed"] == s["points"] == 60 and s["chunks_done"] == N_CHUNKS and not s["damaged_chunks"]


def _one_line(err):
    return len(err.strip().splitlines()) == 1 and "Traceback" not in err


# ------------------------------------------------------------------ limits before allocation
@pytest.mark.parametrize("desc, match", [
    ({"analysis": "stability", "grid": {"alpha": {"linspace": [1.1, 1.9, 10**12]}}},
     r"the study has 1e\+12 points \(alpha=1000000000000\); at most 1e\+09"),
    ({"analysis": "stability", "grid": {"alpha": {"linspace": [1.1, 1.9, 10**6]},
                                        "sigma": {"logspace": [1e-3, 1.0, 10**6]}}},
     r"1e\+12 points \(alpha=1000000 x sigma=1000000\)"),
    ({"analysis": "stability", "grid": {"alpha": [1.3]}, "samples": 10**12,
      "sample": {"k_e": {"dist": "uniform", "low": 2e3, "high": 5e4}}},
     r"1e\+12 points \(alpha=1 x samples=1000000000000\)"),
    # under the point cap, but its coordinates (and the draw's temporaries) are beyond the limit
    ({"analysis": "stability", "grid": {"alpha": [1.3]}, "samples": 10**8, "max_memory_gb": 0.5,
      "sample": {"k_e": {"dist": "uniform", "low": 2e3, "high": 5e4}}},
     r"coordinates need about 3\.2 GB .* 0\.5 GB is available"),
])
def test_sizes_are_checked_before_anything_is_built(desc, match, monkeypatch):
    def refuse(*a, **k):
        raise AssertionError("an array was built before the size check")

    for name in ("linspace", "geomspace"):
        monkeypatch.setattr(spec.np, name, refuse)
    monkeypatch.setattr(spec, "_draw", refuse)
    with pytest.raises(ParameterError, match=match):
        Study.from_dict(desc)


def test_cli_refuses_a_huge_grid_in_one_line(tmp_path, run_cli):
    f = _toml(tmp_path / "big.toml",
              'analysis = "stability"\n[grid]\nalpha = { linspace = [1.1, 1.9, 1000000000000] }\n')
    code, out, err = run_cli(["study", "run", f, "--out", str(tmp_path / "o"), "--scheduler", "serial"])
    assert code == 2 and _one_line(err) and "1e+12 points" in err and "at most 1e+09" in err, err
    assert not (tmp_path / "o").exists()


def test_chunk_count_is_capped_before_the_plan_is_built(tmp_path, monkeypatch):
    # 2e6 one-point chunks, under the time limit (max_hours raised): refused before chunk_blocks runs
    def refuse(*a, **k):
        raise AssertionError("the chunk plan was built before the chunk count was checked")

    monkeypatch.setattr(execute, "chunk_blocks", refuse)
    desc = {"analysis": "stability", "chunk_points": 1, "max_hours": 1e6,
            "grid": {"alpha": {"linspace": [1.1, 1.9, 1000]}, "sigma": {"logspace": [1e-3, 1.0, 2000]}}}
    with pytest.raises(StudyError, match=r"the study has 2e\+06 chunks of 1 point\(s\); at most 1e\+06"):
        run_study(desc, str(tmp_path / "c"), scheduler="serial", progress=False)
    assert not (tmp_path / "c").exists()


# ------------------------------------------------------------------ arguments
@pytest.mark.parametrize("value", [math.nan, math.inf, -1.0, 0.0])
def test_timeout_must_be_positive_and_finite(value, tmp_path):
    with pytest.raises(ParameterError, match=r"timeout must be a number of seconds in \(0, inf\), got "):
        run_study(STAB, str(tmp_path / "t"), scheduler="tcp://127.0.0.1:1", timeout=value, progress=False)
    assert not (tmp_path / "t").exists()


@pytest.mark.parametrize("flags, msg", [
    (["--timeout", "nan"], "--timeout must be a number of seconds in (0, inf), got nan"),
    (["--timeout", "inf"], "--timeout must be a number of seconds in (0, inf), got inf"),
    (["--timeout", "-2"], "--timeout must be a number of seconds in (0, inf), got -2"),
    (["--workers", "0"], "--workers must be an integer in [1, inf), got 0"),
    (["--stop-after", "-1"], "--stop-after must be an integer in [0, inf), got -1"),
])
def test_cli_flags_are_validated(flags, msg, tmp_path, run_cli):
    f = _toml(tmp_path / "s.toml", 'analysis = "stability"\n[grid]\nalpha = [1.3]\n')
    code, out, err = run_cli(["study", "run", f, "--out", str(tmp_path / "o"), "--scheduler", "tcp://127.0.0.1:1",
                              *flags])
    assert code == 2 and _one_line(err) and msg in err, err


def test_workers_argument_is_validated(tmp_path):
    with pytest.raises(ParameterError, match=r"workers must be an integer in \[1, inf\), got 0"):
        run_study(STAB, str(tmp_path / "w"), workers=0, progress=False)


# ------------------------------------------------------------------ damaged and missing data
def _data_file(folder, output, cid):
    st = Study.from_dict(STAB)
    rec = store.read_record(folder)
    grid = [-(-n // c) for n, c in zip(st.shape, rec["chunk_shape"])]
    return os.path.join(folder, store.STORE_NAME, output, "c", *map(str, np.unravel_index(cid, grid)))


def test_deleted_chunk_file_is_reported_and_recomputed(tmp_path, reference, run_cli):
    folder = str(tmp_path / "d")
    run_study(STAB, folder, scheduler="serial", progress=False)
    os.remove(_data_file(folder, "spectral_radius", 7))
    s = summarize(folder)
    # the mark alone said "done"; the data say otherwise
    assert store.done_chunks(folder).all()
    assert list(s["damaged_chunks"]) == ["7"] and "spectral_radius/c/" in s["damaged_chunks"]["7"]
    assert "is missing" in s["damaged_chunks"]["7"]
    assert s["chunks_done"] == N_CHUNKS - 1 and s["completed"] == 60 - 6
    code, out, err = run_cli(["study", "show", folder, "--no-figures"])
    assert code == 0 and "1 chunk(s) marked done have missing or damaged data" in err and "chunk 7" in err, err
    assert "completed 54 (9/10 chunks)" in out
    r = run_study(STAB, folder, scheduler="serial", progress=False)
    assert r.computed == [7] and r.skipped == N_CHUNKS - 1 and r.complete
    _assert_equal(folder, reference)


def test_all_nan_chunk_is_written_and_not_taken_for_a_missing_one(tmp_path, monkeypatch):
    """zarr skips (or deletes) a chunk equal to its fill value (NaN): an output that is NaN over
    a whole chunk must still leave its file, or the chunk could not be told from lost data."""
    plain = execute.compute_chunk

    def nan_chunk(analysis, options, columns, outputs):
        res = plain(analysis, options, columns, outputs)
        return {o: np.full_like(v, np.nan) for o, v in res.items()}

    monkeypatch.setattr(execute, "compute_chunk", nan_chunk)
    folder = str(tmp_path / "n")
    run_study(STAB, folder, scheduler="serial", progress=False)
    s = summarize(folder)
    assert s["chunks_done"] == N_CHUNKS and not s["damaged_chunks"]
    assert s["metrics"]["spectral_radius"]["nan"] == 60
    assert run_study(STAB, folder, scheduler="serial", progress=False).computed == []


def test_truncated_chunk_is_reported_and_recomputed(tmp_path, reference, run_cli):
    folder = str(tmp_path / "t")
    run_study(STAB, folder, scheduler="serial", progress=False)
    p = _data_file(folder, "stable", 2)
    with open(p, "rb") as f:
        data = f.read()
    with open(p, "wb") as f:
        f.write(data[: len(data) // 2])
    s = summarize(folder)
    assert list(s["damaged_chunks"]) == ["2"] and "stable/c/" in s["damaged_chunks"]["2"]
    assert "is damaged" in s["damaged_chunks"]["2"] and s["completed"] == 54
    code, out, err = run_cli(["study", "show", folder, "--json", "--no-figures"])
    assert code == 0 and "chunk 2" in err and json.loads(out)["damaged_chunks"] == s["damaged_chunks"]
    r = run_study(STAB, folder, scheduler="serial", progress=False)
    assert r.computed == [2] and r.complete
    _assert_equal(folder, reference)


@pytest.mark.parametrize("damage", ["{not json", "", "[1, 2]", '{"description": {}}'])
def test_damaged_record_is_one_line_and_rebuilt_on_resume(damage, tmp_path, reference, run_cli):
    folder = str(tmp_path / "j")
    run_study(STAB, folder, scheduler="serial", progress=False, stop_after=4)
    path = os.path.join(folder, "study.json")
    with open(path) as f:
        original = json.load(f)
    with open(path, "w") as f:
        f.write(damage)
    with pytest.raises(StudyError, match=re.escape(path) + r" is damaged \("):
        summarize(folder)
    code, out, err = run_cli(["study", "show", folder, "--no-figures"])
    assert code == 2 and _one_line(err) and f"{path} is damaged" in err, err
    r = run_study(STAB, folder, scheduler="serial", progress=False)
    assert r.skipped == 4 and len(r.computed) == N_CHUNKS - 4
    with open(path) as f:
        assert json.load(f) == original  # the store's attributes repeat the record
    _assert_equal(folder, reference)


def test_damaged_store_metadata_is_one_line(tmp_path, run_cli):
    folder = str(tmp_path / "m")
    run_study(STAB, folder, scheduler="serial", progress=False, stop_after=1)
    with open(os.path.join(folder, store.STORE_NAME, "chunk_done", "zarr.json"), "w") as f:
        f.write("{")
    code, out, err = run_cli(["study", "show", folder, "--no-figures"])
    assert code == 2 and _one_line(err) and "study.zarr" in err and "is damaged" in err, err


# ------------------------------------------------------------------ crashes while writing
class _Crash(Exception):
    """Stands for the process dying at that instant (nothing after it runs)."""


@pytest.mark.parametrize("crash_at", [1, 2, 3, 4, 5, 6, 7])
def test_resume_after_a_crash_in_a_write_equals_an_uninterrupted_run(crash_at, tmp_path, reference, monkeypatch):
    """The run dies at the ``crash_at``-th array write (a chunk's four outputs, then its mark):
    no chunk is then marked done without all its data, and the resumed folder holds exactly the
    uninterrupted run's arrays.  A writer that marked a chunk before writing its data fails here."""
    writes = []
    plain_get = store.Writer._get

    class Watched:
        def __init__(self, arr, name):
            self.arr, self.name = arr, name

        def __setitem__(self, key, value):
            writes.append(self.name)
            if len(writes) == crash_at:
                raise _Crash(f"write {crash_at} ({self.name})")
            self.arr[key] = value

    monkeypatch.setattr(store.Writer, "_get", lambda self, name: Watched(plain_get(self, name), name))
    folder = str(tmp_path / "c")
    with pytest.raises(_Crash):
        run_study(STAB, folder, scheduler="serial", progress=False)
    monkeypatch.setattr(store.Writer, "_get", plain_get)
    marked = store.done_chunks(folder)
    st = Study.from_dict(STAB)
    for cid in np.flatnonzero(marked):  # every marked chunk has every output's file on disk
        for o in st.outputs:
            assert os.path.exists(_data_file(folder, o, cid)), (cid, o, writes)
    assert marked.sum() == (crash_at - 1) // (len(st.outputs) + 1)
    r = run_study(STAB, folder, scheduler="serial", progress=False)
    assert r.complete and r.skipped == marked.sum()
    _assert_equal(folder, reference)


def test_deleted_mark_is_recomputed_to_the_same_numbers(tmp_path, reference):
    folder = str(tmp_path / "k")
    run_study(STAB, folder, scheduler="serial", progress=False)
    store.Writer(folder).unmark([0, 5])
    r = run_study(STAB, folder, scheduler="serial", progress=False)
    assert sorted(r.computed) == [0, 5]
    _assert_equal(folder, reference)


@pytest.mark.parametrize("stage", ["store", "record"])
def test_half_created_folder_is_reported_and_rebuilt(stage, tmp_path, reference, monkeypatch, run_cli):
    """A run killed while it creates the folder: before the store is in place, or before its
    record is (the last step).  ``show`` says so in one line; the next run rebuilds it."""
    folder = str(tmp_path / "h")
    plain_replace, plain_record = os.replace, store.write_record

    def die_replace(src, dst):
        raise _Crash("killed")

    def die_record(folder, record):
        with open(os.path.join(folder, "study.json.partial"), "w") as f:
            f.write('{"descr')  # half a record under its temporary name
        raise _Crash("killed")

    if stage == "store":
        monkeypatch.setattr(store.os, "replace", die_replace)
    else:
        monkeypatch.setattr(store, "write_record", die_record)
    with pytest.raises(_Crash):
        run_study(STAB, folder, scheduler="serial", progress=False)
    monkeypatch.setattr(store.os, "replace", plain_replace)
    monkeypatch.setattr(store, "write_record", plain_record)
    assert store.folder_state(folder) == "partial"
    with pytest.raises(StudyError, match="is a half-created study folder"):
        summarize(folder)
    code, out, err = run_cli(["study", "show", folder, "--no-figures"])
    assert code == 2 and _one_line(err) and "half-created" in err, err
    r = run_study(STAB, folder, scheduler="serial", progress=False)
    assert r.complete and r.skipped == 0
    assert sorted(os.listdir(folder)) == ["study.json", "study.zarr"]
    _assert_equal(folder, reference)


def test_a_users_files_are_never_taken_for_a_half_created_folder(tmp_path):
    folder = tmp_path / "u"
    (folder / "study.zarr").mkdir(parents=True)
    (folder / "notes.txt").write_text("mine")
    assert store.folder_state(str(folder)) == "foreign"
    with pytest.raises(StudyError, match="exists and is not a study folder"):
        run_study(STAB, str(folder), scheduler="serial", progress=False)
    assert (folder / "notes.txt").read_text() == "mine" and (folder / "study.zarr").is_dir()


def test_sigkill_right_after_start_leaves_a_resumable_folder(tmp_path, reference):
    """The real thing: the CLI killed with SIGKILL as soon as the folder appears."""
    f = tmp_path / "s.toml"
    f.write_text(json_to_toml(STAB))
    folder = tmp_path / "kill"
    env = {**os.environ, "PYTHONPATH": ROOT}
    p = subprocess.Popen([sys.executable, "-m", "foanalysis", "study", "run", str(f), "--out", str(folder),
                          "--scheduler", "serial", "--quiet"], env=env, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL)
    try:
        t0 = time.monotonic()
        while not folder.exists() and p.poll() is None and time.monotonic() - t0 < 120:
            time.sleep(0.005)
        p.kill()
    finally:
        p.wait(timeout=60)
    state = store.folder_state(str(folder))
    assert state in ("new", "partial", "study")  # wherever the kill landed, never "foreign"
    r = run_study(STAB, str(folder), scheduler="serial", progress=False)
    assert r.complete
    _assert_equal(str(folder), reference)


def json_to_toml(d):
    """The small TOML of STAB-like descriptions (top-level scalars, [grid], [sample])."""
    def val(v):
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {val(x)}" for k, x in v.items()) + " }"
        if isinstance(v, list):
            return "[" + ", ".join(val(x) for x in v) + "]"
        return json.dumps(v)

    lines = [f"{k} = {val(v)}" for k, v in d.items() if not isinstance(v, dict)]
    for table in ("grid", "sample", "fixed"):
        if table in d:
            lines += [f"[{table}]"] + [f"{k} = {val(v)}" for k, v in d[table].items()]
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ Ctrl-C under Dask
def test_ctrl_c_under_the_local_cluster_is_one_line(tmp_path):
    """SIGINT to the whole process group, as a terminal's Ctrl-C does, once chunks are done: exit
    130 with the one line "interrupted", no worker traceback; the folder resumes."""
    pytest.importorskip("distributed")
    f = tmp_path / "c.toml"
    # 200 one-point chunks: the signal comes at 10 %, with 180 Dask tasks (a second at least) to go
    f.write_text('analysis = "stability"\nchunk_points = 1\n[grid]\nalpha = { linspace = [1.1, 1.9, 10] }\n'
                 'sigma = { logspace = [1e-3, 1.0, 20] }\n')
    env = {**os.environ, "PYTHONPATH": ROOT}
    p = subprocess.Popen([sys.executable, "-m", "foanalysis", "study", "run", str(f), "--out", str(tmp_path / "o"),
                          "--scheduler", "local", "--workers", "2"], env=env, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, start_new_session=True)
    lines = []
    try:
        for line in p.stderr:  # progress lines: one per 10 % when stderr is not a terminal
            lines.append(line)
            if re.search(r"\] [1-9][0-9]*/200 chunks", line):
                break
        os.killpg(p.pid, signal.SIGINT)
        _, rest = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    err = "".join(lines) + rest
    other = [ln for ln in err.splitlines() if not ln.startswith("study [")]
    assert p.returncode == 130 and other == ["interrupted"], err
    s = summarize(str(tmp_path / "o"))
    assert 0 < s["chunks_done"] < 200 and not s["damaged_chunks"]


# ------------------------------------------------------------------ serial below the break-even
def test_default_scheduler_is_serial_below_the_break_even(monkeypatch, tmp_path):
    monkeypatch.setattr(cluster.os, "cpu_count", lambda: 2)
    st = Study.from_dict({"analysis": "margins", "grid": {"alpha": {"linspace": [1.1, 1.9, 8]}}})
    per_point, per_chunk, _ = execute.get_analysis("margins").cost(st.options)
    # the rule by hand: serial seconds = points x per point + chunks x per chunk, against the constant
    n = 1 + int(execute.SERIAL_BREAK_EVEN_S // per_point)
    for points, chunks in ((8, 1), (n, 1), (n // 2, 1)):
        want = "serial" if points * per_point + chunks * per_chunk < execute.SERIAL_BREAK_EVEN_S else "local"
        big = Study.from_dict({"analysis": "margins", "grid": {"alpha": {"linspace": [1.1, 1.9, points]}}})
        assert execute.choose_scheduler(big, chunks, points) == want
    assert execute.choose_scheduler(st, 1, 8) == "serial"
    big = Study.from_dict({"analysis": "margins", "grid": {"alpha": {"linspace": [1.1, 1.9, n]}}})
    assert execute.choose_scheduler(big, 1, n) == "local"
    assert execute.choose_scheduler(big, 1, n, workers=1) == "serial"   # forced
    assert execute.choose_scheduler(st, 1, 8, workers=2) == "local"     # forced
    monkeypatch.setattr(cluster.os, "cpu_count", lambda: 1)
    assert execute.choose_scheduler(big, 1, n) == "serial"              # one core: nothing to gain
    monkeypatch.setattr(cluster.os, "cpu_count", lambda: 2)
    started = []
    monkeypatch.setattr(cluster, "local_cluster", lambda *a, **k: started.append(1) or 1 / 0)
    r = run_study(STAB, str(tmp_path / "a"), progress=False)  # default scheduler, a tiny study
    assert r.scheduler == "serial" and r.complete and not started


# ------------------------------------------------------------------ the store without xarray
@pytest.mark.parametrize("desc", [
    {**STAB, "sample": {**STAB["sample"], "m_d": {"dist": "uniform", "low": 0.5, "high": 2.0}}},
    {"analysis": "stability", "grid": {"sigma": [0.01, 0.1]}},
    {"analysis": "stability"},
])
def test_store_layout_is_the_one_xarray_writes(desc, tmp_path):
    """The skeleton written with zarr alone against ``xarray.Dataset.to_zarr`` of the same dataset:
    the same nodes, the same metadata and coordinate bytes, an identical dataset read back."""
    import xarray as xr

    from foanalysis.studies.execute import chunk_blocks, plan_chunks

    st = Study.from_dict(desc)
    cs = plan_chunks(st.shape, 7)
    n = len(chunk_blocks(st.shape, cs))
    rec = {"description": st.describe(), "fingerprint": st.fingerprint(), "analysis": st.analysis,
           "dims": list(st.dims), "shape": list(st.shape)}
    ours, theirs = tmp_path / "ours", tmp_path / "xr"
    store.create_store(str(ours), st, cs, n, rec)
    theirs.mkdir()
    store._create_store_xarray(str(theirs), st, cs, n, rec)

    def files(root):
        base = root / store.STORE_NAME
        return {str(p.relative_to(base)): p for p in base.rglob("*") if p.is_file()}

    a, b = files(ours), files(theirs)
    assert sorted(a) == sorted(b)
    for key in a:
        x, y = a[key].read_bytes(), b[key].read_bytes()
        if key.endswith("zarr.json"):
            x, y = json.loads(x), json.loads(y)
        assert x == y, key
    xr.testing.assert_identical(xr.open_zarr(str(ours / store.STORE_NAME), consolidated=False),
                                xr.open_zarr(str(theirs / store.STORE_NAME), consolidated=False))


def test_serial_run_and_summary_import_neither_xarray_nor_dask_array(tmp_path):
    code = ("import sys, json; from foanalysis.studies import run_study, summarize; "
            f"d = json.loads({json.dumps(json.dumps(STAB))}); "
            f"run_study(d, {str(tmp_path / 's')!r}, scheduler='serial', progress=False); "
            f"summarize({str(tmp_path / 's')!r}); "
            "print(sorted(m for m in ('xarray', 'dask.array', 'distributed') if m in sys.modules))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                       env={**os.environ, "PYTHONPATH": ROOT})
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "[]"

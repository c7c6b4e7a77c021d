"""Issue 29: surviving mutants of studies/summary.py and studies/store.py (set e).

A planted analysis returns values known in advance; the expected numbers come from numpy on the
same values, and the damaged-store messages from the documented one-line form
``<path> is damaged (<ExceptionType>: <text>)``.
"""
import json
import math
import os
from dataclasses import replace

import numpy as np
import pytest

from foanalysis.studies import get_analysis, register_analysis, run_study, summarize
from foanalysis.studies import store
from foanalysis.studies.folder import StudyError
from foanalysis.studies.analyses import ANALYSES, Output, Param
from foanalysis.studies.summary import histogram

X = np.arange(1.0, 5.0)  # the grid: 4 x 10 points
Y = np.arange(1.0, 11.0)
NAME = "planted29e"


def _cost(x, y):
    # higher is worse; x == 2 holds +inf at y == 3 (an unstable loop's norm)
    return np.where((x == 2.0) & (y == 3.0), np.inf, x ** 2 * y)


def _margin(x, y):
    # lower is worse; x == 3 holds -inf at y == 5
    return np.where((x == 3.0) & (y == 5.0), -np.inf, 10.0 - 0.25 * x * y ** 1.5)


def _grid():
    return np.meshgrid(X, Y, indexing="ij")


@pytest.fixture
def planted():
    base = get_analysis("stability")

    def compute(options, cols):
        x, y = np.asarray(cols["x"], float), np.asarray(cols["y"], float)
        return {"cost": _cost(x, y), "margin": _margin(x, y), "level": x + y,
                "diverged": (x * y > 20).astype(float), "void": np.full(x.shape, np.nan)}

    an = replace(base, name=NAME, params={"x": Param("x", 1.0, 0.0), "y": Param("y", 1.0, 0.0)}, options={},
                 outputs={"cost": Output("cost", "max"), "margin": Output("margin", "min"),
                          "level": Output("level", ""),  # no worst case
                          "diverged": Output("diverged", "max", flag=True),  # a flag
                          "void": Output("void", "max")},
                 compute=compute, cost=lambda options: (1e-6, 1e-3, 64), chunk_points=5,
                 default_outputs=(), specialise=None, check_values=None, takes_outputs=False)
    register_analysis(an)
    yield
    ANALYSES.pop(NAME)


def _run(tmp_path):
    folder = str(tmp_path / "s")
    desc = {"analysis": NAME, "chunk_points": 5, "grid": {"x": [float(v) for v in X], "y": [float(v) for v in Y]}}
    run_study(desc, folder, scheduler="serial", progress=False)
    return folder


def test_per_parameter_leaves_out_flags_and_outputs_without_a_worse_side(tmp_path, planted):
    # mutant 20 (flag and not worse): the documented per-parameter keys are stable_fraction and
    # each metric's worst/mean/p95|p05; a flag and an output with worse="" have none
    s = summarize(_run(tmp_path))
    for row in s["per_parameter"]["x"] + s["per_parameter"]["y"]:
        assert "level" not in row and "diverged" not in row
        assert "cost" in row and "margin" in row
    # the flag is still summarised as its fraction over the finished points
    x, y = _grid()
    assert s["metrics"]["diverged"]["fraction"] == pytest.approx(np.mean(x * y > 20), rel=1e-15)


def test_per_parameter_worst_is_inf_when_an_infinite_value_is_on_the_worse_side(tmp_path, planted):
    # mutants 34 (bad_inf = None) and 55 (worst never inf)
    s = summarize(_run(tmp_path))
    x, y = _grid()
    c, m = _cost(x, y), _margin(x, y)
    for i, row in enumerate(s["per_parameter"]["x"]):
        assert row["value"] == X[i]
        cf, mf = c[i][np.isfinite(c[i])], m[i][np.isfinite(m[i])]
        want_c = math.inf if np.isposinf(c[i]).any() else cf.max()
        assert row["cost"]["worst"] == want_c
        if np.isneginf(m[i]).any():
            # lower is worse: the worst of a sample holding -inf is -inf (it was +inf before 2026-12-24)
            assert row["margin"]["worst"] == -math.inf
        else:
            assert row["margin"]["worst"] == mf.min()
        # the other statistics are over the finite values: never inf
        assert row["cost"]["mean"] == pytest.approx(cf.mean(), rel=1e-15)
        assert row["cost"]["p95"] == pytest.approx(np.percentile(cf, 95), rel=1e-15)
        assert row["margin"]["mean"] == pytest.approx(mf.mean(), rel=1e-15)
        assert row["margin"]["p05"] == pytest.approx(np.percentile(mf, 5), rel=1e-15)
    assert s["per_parameter"]["x"][1]["cost"]["worst"] == math.inf
    assert s["per_parameter"]["x"][2]["margin"]["worst"] == -math.inf


def test_histogram_equals_numpys_and_empty_counts_are_ints(tmp_path, planted):
    folder = _run(tmp_path)
    x, y = _grid()
    lv = (x + y).ravel()
    h = histogram(folder, "level", bins=5)
    counts, edges = np.histogram(lv, bins=5)
    assert list(h.counts) == list(counts) and np.allclose(h.edges, edges) and h.nan == 0
    # mutant 31: no finite value -> zero counts, integers (the JSON users read says 0, not 0.0)
    h = histogram(folder, "void", bins=4)
    assert h.nan == 40 and h.counts.dtype.kind == "i"
    assert json.dumps(h.counts.tolist()) == "[0, 0, 0, 0]"
    # histogram mutant 39: the empty histogram still has bins + 1 edges, numpy's own for no data
    np.testing.assert_array_equal(h.edges, np.histogram(np.array([]), bins=4)[1])


def test_per_parameter_row_of_an_output_without_a_finite_value_keeps_its_keys(tmp_path, planted):
    # _group_stats mutant 55 ("worst" renamed in the no-finite-value branch): every row still has the
    # documented keys worst, mean, p95 (all None: no value, and no +inf on the worse side)
    s = summarize(_run(tmp_path))
    for row in s["per_parameter"]["x"]:
        assert row["void"] == {"worst": None, "mean": None, "p95": None}


def test_histogram_of_a_folder_without_a_study_is_the_not_a_study_error(tmp_path):
    # mutant 4 (rec is not None): the documented "not a study folder" ParameterError
    from foanalysis.errors import ParameterError
    with pytest.raises(ParameterError, match="must be a folder written by 'foanalysis study run'"):
        histogram(str(tmp_path), "level")


# ------------------------------------------------------------------ damaged stores (store.py)
def _garble(path):
    with open(path, "wb") as f:
        f.write(b"\x00 not a zarr chunk \xff" * 3)


def test_done_chunks_names_the_full_path_of_a_damaged_chunk_done(tmp_path, planted):
    # mutant 20: the message names <store>/chunk_done, not a bare "chunk_done"
    folder = _run(tmp_path)
    _garble(os.path.join(store.store_path(folder), "chunk_done", "c", "0"))
    with pytest.raises(StudyError) as err:
        store.done_chunks(folder)
    msg = str(err.value)
    assert msg.startswith(os.path.join(store.store_path(folder), "chunk_done") + " is damaged ("), msg


def test_read_coords_message_names_the_exception_type_and_text(tmp_path, planted):
    # mutant 16: "<store>/x is damaged (<ExceptionType>: <text>)", not "(None)"
    folder = _run(tmp_path)
    _garble(os.path.join(store.store_path(folder), "x", "c", "0"))
    import zarr
    try:  # the oracle: what zarr itself raises reading the garbled coordinate
        zarr.open_group(store.store_path(folder), mode="r")["x"][...]
    except Exception as exc:  # noqa: BLE001
        want = type(exc).__name__, " ".join(str(exc).split())[:40]
    else:
        pytest.fail("zarr read the garbled chunk")
    with pytest.raises(StudyError) as err:
        store.read_coords(folder, ["x", "y"])
    msg = str(err.value)
    assert msg.startswith(os.path.join(store.store_path(folder), "x") + " is damaged (" + want[0] + ": "), msg
    assert want[1] in msg and "(None)" not in msg


def test_open_results_message_keeps_the_exceptions_words_single_spaced(tmp_path, planted):
    # mutant 17: the words of the exception text are joined by single spaces, not "XX XX"
    folder = _run(tmp_path)
    with open(os.path.join(store.store_path(folder), "cost", "zarr.json"), "w") as f:
        f.write("{")
    import xarray as xr
    try:  # the oracle: what xarray itself raises opening the damaged store
        xr.open_zarr(store.store_path(folder), consolidated=False)
    except Exception as exc:  # noqa: BLE001
        words = str(exc).split()
        want = type(exc).__name__ + ": " + " ".join(words[:3])
    else:
        pytest.fail("xarray opened the damaged store")
    assert len(words) >= 3
    with pytest.raises(StudyError) as err:
        store.open_results(folder)
    msg = str(err.value)
    assert msg.startswith(store.store_path(folder) + " is damaged (" + want), msg
    assert "XX" not in msg

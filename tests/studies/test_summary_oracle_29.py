"""The study summary against numpy on a known sample (issue 29: planted bugs that survived).

A planted analysis returns values known in advance (a cost where higher is worse, a margin where
lower is worse, some of them infinite); ``summarize`` must give numpy's statistics of the finite
values, count the infinite ones apart, and put the worse-side percentile on the worse side.
"""
import math
from dataclasses import replace

import numpy as np
import pytest

from foanalysis.studies import get_analysis, register_analysis, run_study, summarize
from foanalysis.studies.analyses import ANALYSES, Output, Param

X = np.arange(1.0, 5.0)  # the grid: 4 x 10 points
Y = np.arange(1.0, 11.0)


def _cost(x, y):
    return x ** 2 * y  # higher is worse


def _margin(x, y):
    # lower is worse; one point has an infinite margin (an integer-order loop without crossover)
    return np.where(x * y == 40.0, np.inf, 10.0 - 0.25 * x * y ** 1.5)


def _grid():
    return np.meshgrid(X, Y, indexing="ij")


@pytest.fixture
def planted():
    base = get_analysis("stability")

    def compute(options, cols):
        x, y = np.asarray(cols["x"], float), np.asarray(cols["y"], float)
        return {"cost": _cost(x, y), "margin": _margin(x, y)}

    an = replace(base, name="planted29", params={"x": Param("x", 1.0, 0.0), "y": Param("y", 1.0, 0.0)}, options={},
                 outputs={"cost": Output("cost", "max"), "margin": Output("margin", "min")},
                 compute=compute, cost=lambda options: (1e-6, 1e-3, 64), chunk_points=5,
                 default_outputs=(), specialise=None, check_values=None, takes_outputs=False)
    register_analysis(an)
    yield
    ANALYSES.pop("planted29")


def _summary(tmp_path):
    desc = {"analysis": "planted29", "chunk_points": 5, "grid": {"x": [float(v) for v in X], "y": [float(v) for v in Y]}}
    run_study(desc, str(tmp_path / "s"), scheduler="serial", progress=False)
    return summarize(str(tmp_path / "s"))


def test_summary_metrics_are_numpys_statistics_of_the_finite_values(tmp_path, planted):
    s = _summary(tmp_path)
    c = _cost(*_grid()).ravel()
    got = s["metrics"]["cost"]
    assert got["count"] == 40 and got["inf"] == 0 and got["nan"] == 0
    assert got["min"] == c.min() and got["max"] == c.max()
    assert got["mean"] == pytest.approx(c.mean(), rel=1e-15)
    assert got["p05"] == pytest.approx(np.percentile(c, 5), rel=1e-15)
    assert got["p95"] == pytest.approx(np.percentile(c, 95), rel=1e-15)
    m = _margin(*_grid()).ravel()
    f = m[np.isfinite(m)]
    got = s["metrics"]["margin"]
    # the infinite margin is counted apart: it must not turn mean, max and p95 into inf
    assert got["inf"] == 1 and got["count"] == 39
    assert all(math.isfinite(got[k]) for k in ("min", "max", "mean", "p05", "p95"))
    assert got["max"] == f.max() and got["mean"] == pytest.approx(f.mean(), rel=1e-15)
    assert got["p95"] == pytest.approx(np.percentile(f, 95), rel=1e-15)
    assert got["p05"] == pytest.approx(np.percentile(f, 5), rel=1e-15)


def test_per_parameter_worst_side_percentile(tmp_path, planted):
    # each grid value of x holds the 10 points of y: the worse-side percentile of the group is
    # numpy's p95 for a cost (higher is worse) and p05 for a margin (lower is worse)
    s = _summary(tmp_path)
    rows = s["per_parameter"]["x"]
    assert [r["value"] for r in rows] == list(X)
    for r, x in zip(rows, X):
        c, m = _cost(x, Y), _margin(x, Y)
        assert r["cost"]["worst"] == c.max() and "p05" not in r["cost"]
        assert r["cost"]["p95"] == pytest.approx(np.percentile(c, 95), rel=1e-15)
        f = m[np.isfinite(m)]
        assert r["margin"]["worst"] == f.min() and "p95" not in r["margin"]
        assert r["margin"]["p05"] == pytest.approx(np.percentile(f, 5), rel=1e-15)
        assert r["margin"]["mean"] == pytest.approx(f.mean(), rel=1e-15)

"""Issue 29: surviving mutants of the quadruped metrics and the study summary, killed on
synthetic arrays whose right answer is known by construction (no simulator run)."""
import numpy as np
import pytest

from foanalysis.paper.quadruped.metrics import gait_checks, landing_metrics, moving_average
from foanalysis.paper.quadruped.model import LEGS

# ---------------------------------------------------------------- gait_checks: window edges


def _gait(stance, on):
    # 21 samples, dt = 1 s, period 10 s: two whole cycles, window = samples 0..19
    n = stance.shape[0]
    t = np.arange(n, dtype=float)
    fz = np.where(on, 100.0, 0.0)
    return gait_checks(t, fz, 0.0, 10.0, 100.0, stance)


def test_stance_starting_at_the_first_window_sample_is_cut_by_the_edge():
    stance = np.zeros((21, 4), bool)
    stance[0:5, 0] = True  # cut by the window start: not counted
    stance[10:15, 0] = True  # whole: counted, one contact
    out = _gait(stance, stance.copy())
    assert out["stances"] == 1
    assert out["contacts_per_stance"] == 1.0 and out["contacts_per_stance_max"] == 1


def test_stance_starting_at_the_second_window_sample_is_counted():
    stance = np.zeros((21, 4), bool)
    stance[1:5, 1] = True  # starts inside the window: counted
    on = np.zeros((21, 4), bool)
    on[1:2, 1] = True  # two contact episodes in it
    on[3:5, 1] = True
    out = _gait(stance, on)
    assert out["stances"] == 1
    assert out["contacts_per_stance"] == 2.0 and out["contacts_per_stance_max"] == 2


# ---------------------------------------------------------------- landing_metrics

KEYS = {"touchdown_s", "landing_peak_N", "landing_peak_per_leg_N", "landing_peak_total_N",
        "landing_settle_time_s", "landing_oscillation_peaks", "landing_decay_ratio"}


def test_landing_keys_without_landing():
    t = np.arange(10) * 0.01
    out = landing_metrics(t, np.zeros((10, 4)), 100.0, 1.0, 0.01)
    assert set(out) == KEYS
    assert out["landing_peak_N"] is None and out["landing_peak_total_N"] is None
    assert out["landing_peak_per_leg_N"] is None and out["landing_oscillation_peaks"] == 0


def test_landing_keys_and_per_leg_peaks_over_time():
    # 7 samples (!= 4 legs); each leg has its own peak at its own time
    dt = 0.01
    t = np.arange(7) * dt
    fz = np.full((7, 4), 25.0)
    peaks = [90.0, 70.0, 50.0, 30.0]
    for j, p in enumerate(peaks):
        fz[j + 1, j] = p
    out = landing_metrics(t, fz, 100.0, 1.0, dt)
    assert set(out) == KEYS
    assert out["landing_peak_N"] == 90.0
    assert out["landing_peak_total_N"] == fz.sum(axis=1).max()
    assert out["landing_peak_per_leg_N"] == dict(zip(LEGS, peaks))


def test_landing_settle_time_uses_the_20ms_moving_average():
    # total force = weight except a one-sample spike of 5 W at sample 50; dt = 1 ms, so the
    # 20-sample centred average [i-10, i+10) holds the spike for i = 41..60 with an excess of
    # 4 W / 20 = 0.2 W > 0.1 W: last sample out of band is 60, settle time 61 dt
    # (unsmoothed it would be 51 dt)
    dt, w, n = 1e-3, 100.0, 200
    t = np.arange(n) * dt
    fz = np.full((n, 4), w / 4)
    fz[50, :] = 5 * w / 4
    total = fz.sum(axis=1)
    k = 20
    csum = np.convolve(total, np.ones(k))  # same centred definition, edges included
    i = np.arange(n)
    lo, hi = np.clip(i - k // 2, 0, n), np.clip(i - k // 2 + k, 0, n)
    sm = np.array([total[a:b].mean() for a, b in zip(lo, hi)])
    assert csum.size == n + k - 1
    last_out = np.nonzero(np.abs(sm - w) > 0.1 * w)[0][-1]
    assert last_out == 60
    out = landing_metrics(t, fz, w, 1.0, dt)
    assert out["landing_settle_time_s"] == pytest.approx(61 * dt, rel=1e-12)


# ---------------------------------------------------------------- moving_average


def test_moving_average_of_two_samples():
    x = np.array([1.0, 5.0, 2.0, 8.0, 3.0])
    # centred window of 2 = [i-1, i+1): the previous and the current sample; the first edge
    # uses the one available sample
    s = np.convolve(x, np.ones(2))[: x.size]
    c = np.convolve(np.ones_like(x), np.ones(2))[: x.size]
    want = s / c
    assert np.allclose(want, [1.0, 3.0, 3.5, 5.0, 5.5])
    assert np.allclose(moving_average(x, 2), want, rtol=0, atol=1e-14)


# ---------------------------------------------------------------- study summary and histogram

X = np.arange(1.0, 5.0)  # a 4 x 5 grid
Y = np.arange(1.0, 6.0)


def _cost(x, y):
    return x ** 2 * y + 0.5 * y


def _stable(x, y):
    return ((x + y) % 3 != 0).astype(float)  # stable on some points only


@pytest.fixture
def planted_f(tmp_path):
    from dataclasses import replace

    from foanalysis.studies import get_analysis, register_analysis, run_study
    from foanalysis.studies.analyses import ANALYSES, Output, Param

    base = get_analysis("stability")

    def compute(options, cols):
        x, y = np.asarray(cols["x"], float), np.asarray(cols["y"], float)
        return {"cost": _cost(x, y), "stable": _stable(x, y)}

    an = replace(base, name="planted29f", params={"x": Param("x", 1.0, 0.0), "y": Param("y", 1.0, 0.0)},
                 options={}, outputs={"cost": Output("cost", "max"), "stable": Output("stable", "", flag=True)},
                 compute=compute, cost=lambda options: (1e-6, 1e-3, 64), chunk_points=5,
                 default_outputs=(), specialise=None, check_values=None, takes_outputs=False)
    register_analysis(an)
    desc = {"analysis": "planted29f", "chunk_points": 5,
            "grid": {"x": [float(v) for v in X], "y": [float(v) for v in Y]}}
    folder = str(tmp_path / "s")
    run_study(desc, folder, scheduler="serial", progress=False)
    yield folder
    ANALYSES.pop("planted29f")


def test_summary_metrics_stable_are_numpys_statistics_over_the_stable_points(planted_f):
    from foanalysis.studies import summarize

    xg, yg = np.meshgrid(X, Y, indexing="ij")
    c, s = _cost(xg, yg).ravel(), _stable(xg, yg).ravel()
    assert 0 < s.sum() < s.size
    cs = c[s == 1.0]
    got = summarize(planted_f)["metrics_stable"]["cost"]
    assert got["count"] == cs.size and got["nan"] == 0 and got["inf"] == 0
    assert got["min"] == cs.min() and got["max"] == cs.max()
    assert got["mean"] == pytest.approx(cs.mean(), rel=1e-14)
    assert got["p05"] == pytest.approx(np.percentile(cs, 5), rel=1e-14)
    assert got["p95"] == pytest.approx(np.percentile(cs, 95), rel=1e-14)


def test_histogram_edges_are_numpys(planted_f):
    from foanalysis.studies import histogram

    xg, yg = np.meshgrid(X, Y, indexing="ij")
    c = _cost(xg, yg).ravel()
    h = histogram(planted_f, "cost", bins=6)
    counts, edges = np.histogram(c, bins=6)
    assert np.array_equal(np.asarray(h.counts), counts)
    assert np.allclose(np.asarray(h.edges, float), edges, rtol=1e-14, atol=0)

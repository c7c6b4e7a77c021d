"""Growth-rate estimator and window statistics of foanalysis.paper.simulation.metrics (issue 13)."""
import math

import numpy as np
import pytest

from foanalysis.paper import sampled_data as stability
from foanalysis.paper.simulation import simulate_contact, sweep_stability
from foanalysis.paper.simulation.metrics import envelope_growth_rate, force_metrics, settle_after, window_stats

T = 0.004


def _t(t_end):
    return np.arange(int(round(t_end / T)) + 1) * T


@pytest.mark.parametrize("lam", [-20.0, -3.0, -0.2, 0.5, 4.0])
def test_envelope_rate_of_a_damped_or_growing_oscillation(lam):
    t = _t(6.0)
    dev = 5.0 * np.exp(lam * t) * np.cos(2 * math.pi * 7.3 * t)
    rate, used = envelope_growth_rate(t, dev[None, :], np.ones((1, t.size), bool))
    assert rate[0] == pytest.approx(lam, rel=0.03, abs=0.03) and used[0] >= 3


def test_round_off_below_the_floor_is_not_fitted():
    # decays at -20/s from 5 N into a round-off floor of 1e-13 N: the old two-window ratio read ~log(1e-300)/2
    t = _t(8.0)
    dev = 5.0 * np.exp(-20.0 * t) * np.cos(2 * math.pi * 9.0 * t) + 1e-13 * np.sin(2 * math.pi * 61.0 * t)
    rate, _ = envelope_growth_rate(t, dev[None, :], np.ones((1, t.size), bool), floor=1e-9)
    assert rate[0] == pytest.approx(-20.0, rel=0.03)


def test_saturated_samples_are_not_fitted():
    t = _t(4.0)
    dev = np.exp(3.0 * t) * np.cos(2 * math.pi * 5.0 * t)
    clipped = np.minimum(dev, 20.0)  # a clamp after ~1 s changes the envelope's slope
    valid = (np.abs(dev) < 20.0)[None, :]
    rate, _ = envelope_growth_rate(t, clipped[None, :], valid)
    assert rate[0] == pytest.approx(3.0, rel=0.05)


def test_too_few_measurable_blocks_is_nan():
    t = _t(4.0)
    rate, used = envelope_growth_rate(t, np.ones((1, t.size)), np.zeros((1, t.size), bool))
    assert math.isnan(rate[0]) and used[0] == 0


def test_frozen_trace_of_a_diverged_run_is_not_read_as_steady():
    # grows at 2/s from 30 N, stopped at t = 2 s and held (what the loop does): rate from before the stop
    t = _t(6.0)
    f = 30.0 + 3.0 * np.exp(2.0 * t) * np.sin(2 * math.pi * 6.0 * t)
    stop = int(2.0 / T)
    f[stop:] = f[stop]
    m = force_metrics(t, f[None, :], 30.0, diverged=np.array([True]))
    assert m["growth_rate"][0] == pytest.approx(2.0, rel=0.1)


# measured agreement 2.4e-8, 4.6e-7, 8.6e-4, 5.6e-4: where the second mode's rate is near the dominant one
# (sigma 0.12, 0.2) it has not died out within the 8 s, so the fitted rate keeps a trace of it
@pytest.mark.parametrize("sigma,rel", [(0.02, 1e-6), (0.03, 1e-5), (0.12, 2e-3), (0.2, 2e-3)])
def test_simulated_rate_is_the_modal_rate_of_the_exact_loop(sigma, rel):
    # the ideal-tracking eq. 10 loop is linear: its deviation decays or grows at log(spectral radius)/T
    res = simulate_contact("fo-aic", sigma, realisation="eq10", environment="constant", t_end=8.0,
                           ideal_tracking=True, friction=False, unilateral=False)
    rho = float(stability.spectral_radius(sigma, 0.3, T, 1.0, 44.0, 8000.0))
    assert res.metrics["growth_rate"][0] == pytest.approx(math.log(rho) / T, rel=rel)


def test_sweep_rates_are_not_saturated():
    values = np.array([0.02, 0.03, 0.25, 0.3])
    sw = sweep_stability("sigma", values, t_end=8.0, modes=("ideal",))
    g = np.asarray(sw.modes["ideal"]["growth_rate"], float)
    pred = np.asarray(sw.predicted["growth_rate"], float)
    assert np.all(np.isfinite(g)) and np.all(np.abs(g) < 50.0)  # the old estimator gave about +-330 1/s here
    np.testing.assert_allclose(g, pred, rtol=0.15)
    assert list(sw.modes["ideal"]["stable"]) == [True, True, False, False]


def test_window_stats_detrended_peak_to_peak():
    t = _t(4.0)
    f = 30.0 + 2.0 * t + 0.5 * np.sin(2 * math.pi * 3.0 * t)
    st = window_stats(t, f[None, :], 30.0, (1.0, 3.0))
    assert st["p2p_N"][0] > 4.0  # the drift of 4 N over the window dominates the raw peak-to-peak
    # oracle: an independent least-squares detrend of the same window (np.polyfit, degree 1)
    sel = (t >= 1.0) & (t <= 3.0)
    resid = f[sel] - np.polyval(np.polyfit(t[sel], f[sel], 1), t[sel])
    assert st["p2p_detrended_N"][0] == pytest.approx(float(np.ptp(resid)), rel=1e-9)
    assert 0.85 < st["p2p_detrended_N"][0] < 1.15  # the ripple's 1 N, the line slightly tilted by it
    line = window_stats(t, (30.0 + 2.0 * t)[None, :], 30.0, (1.0, 3.0))
    assert line["p2p_detrended_N"][0] == pytest.approx(0.0, abs=1e-9) and line["p2p_N"][0] == pytest.approx(4.0)
    assert st["rms_N"][0] == pytest.approx(float(np.sqrt(np.mean((f[sel] - 30.0) ** 2))))


def test_settle_after_needs_a_dwell():
    t = _t(3.0)
    dev = np.where(t < 1.5, 5.0, 0.1)[None, :]
    assert settle_after(t, dev, 1.0, 3.0, band=1.0)[0] == pytest.approx(0.5, abs=T)
    assert math.isnan(settle_after(t, dev, 1.0, 1.6, band=1.0, dwell=0.2)[0])

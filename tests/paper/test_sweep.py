"""Batched stability sweeps against the exact sampled-data bound of foanalysis.paper.sampled_data."""
import json

import numpy as np
import pytest

from foanalysis.errors import ParameterError
from foanalysis.paper.simulation import sweep_stability

from foanalysis.paper import sampled_data as stability  # noqa: E402


def test_sigma_sweep_brackets_the_exact_critical_sigma():
    crit = stability.critical_sigma(0.3, 0.004, 1.0, 44.0, 8000.0)
    values = [0.0, 0.1, 0.17, 0.18, 0.2, 0.21, 0.3]  # avoid the marginal neighbourhood of crit
    res = sweep_stability("sigma", values, t_end=6.0, modes=("ideal",))
    d = res.modes["ideal"]
    assert d["last_stable"] < crit < d["first_unstable"]
    # every run is classified as the exact model predicts
    np.testing.assert_array_equal(d["stable"], np.asarray(values) < crit)
    assert float(res.predicted["exact"]) == pytest.approx(crit)
    # the printed eq. 20 bound (0.042) is far below where the simulated loop loses stability
    assert float(res.predicted["printed"]) < 0.25 * d["first_unstable"]


def test_measured_growth_rates_follow_the_spectral_radius():
    values = np.array([0.1, 0.15, 0.2, 0.21])
    res = sweep_stability("sigma", values, t_end=4.0, modes=("ideal",))
    pred = np.log(stability.spectral_radius(values, 0.3, 0.004, 1.0, 44.0, 8000.0)) / 0.004
    # measured agreement 2e-3 to 5.6e-3 over the 4 s runs (the non-dominant modes not yet gone)
    np.testing.assert_allclose(res.modes["ideal"]["growth_rate"], pred, rtol=1e-2)
    np.testing.assert_allclose(res.predicted["growth_rate"], pred, rtol=1e-12)


def test_beta_sweep_follows_the_exact_bound():
    betas = np.array([0.1, 0.2, 0.5, 0.7])
    sigma = 0.2
    crit = stability.critical_sigma(betas, 0.004, 1.0, 44.0, 8000.0)
    res = sweep_stability("beta", betas, sigma=sigma, t_end=6.0, modes=("ideal",))
    np.testing.assert_array_equal(res.modes["ideal"]["stable"], sigma < crit)
    assert res.modes["ideal"]["stable"].any() and not res.modes["ideal"]["stable"].all()


def test_full_loop_sweep_runs_batched_and_flags_instability():
    res = sweep_stability("sigma", [0.05, 0.4], t_end=3.0, modes=("full",))
    assert list(res.modes["full"]["stable"]) == [True, False]
    ax = res.plot().axes[0]  # SweepResult.plot -> plotting.simulation.plot_sweep
    assert ax.get_xlabel() == "sigma [-]"  # a dimensionless parameter, with its unit
    marks = [ln for ln in ax.get_lines() if ln.get_label() == "diverged, stopped (full)"]
    if marks:  # the unstable run was stopped: marked at its sigma
        assert list(marks[0].get_xdata()) == [0.4]
    np.testing.assert_allclose(
        [ln for ln in ax.get_lines() if ln.get_color() == "k"][0].get_ydata(), res.predicted["growth_rate"])


@pytest.mark.parametrize("kwargs, match", [
    ({"param": "k_e"}, r"param must be one of sigma, beta, got 'k_e'"),
    ({"values": [-0.1, 0.1]}, r"sigma must be in \[0, inf\), got -0.1"),
    ({"param": "beta", "values": [0.0, 0.5]}, r"beta must be in \(0, 1\), got 0"),
    ({"values": []}, r"values must be a non-empty list"),
    ({"modes": ("fast",)}, r"modes must be ideal and/or full, got 'fast'"),
])
def test_bad_input(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        sweep_stability(**{"t_end": 0.1, **kwargs})


def test_cli_sweep_json(capsys):
    from foanalysis.cli import main

    assert main(["simulate", "sweep", "--param", "sigma", "--range", "0.1", "0.3", "--points", "3",
                 "--t-end", "3", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["param"] == "sigma" and doc["values"] == [0.1, 0.2, 0.3]
    assert set(doc["modes"]) == {"ideal", "full"}
    assert doc["predicted"]["printed"] == pytest.approx(44 * 0.004 * 0.21 / (0.7 + 44 * 0.004))
    assert doc["modes"]["ideal"]["stable"] == [True, False, False]


def test_cli_sweep_bad_range(capsys):
    from foanalysis.cli import main

    assert main(["simulate", "sweep", "--range", "0.3", "0.1"]) == 2
    assert "range must be A B with B > A" in capsys.readouterr().err


def test_sweep_rejects_non_adaptive_controller():
    from foanalysis.errors import ParameterError
    from foanalysis.paper.simulation import sweep_stability

    with pytest.raises(ParameterError, match="controller must be an adaptive one"):
        sweep_stability("sigma", [0.0, 0.1], controller="io-ic", t_end=1.0)


def test_cli_unknown_defuzz_is_one_line_exit_2(capsys):
    from foanalysis.cli import main

    assert main(["simulate", "--defuzz", "foo", "--t-end", "0.1"]) == 2
    err = capsys.readouterr().err
    assert "defuzz must be one of centroid, weighted" in err and len(err.strip().splitlines()) == 1

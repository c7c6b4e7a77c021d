"""One name per idea (README "Names"): every old spelling still works, warns, and gives the same result.

Old spellings a user could depend on: keyword arguments (``T``, ``h``, ``wb``/``wh``/``N``,
``oustaloup_band``/``oustaloup_N``), the realisation ``beta``, the model key ``eq10_implied``, CLI flags
(``--T``, ``--x T``, ``--realisation beta``) and JSON keys (``"T"``, ``"eq10_implied"``, ``"beta"``).
"""
import json
import warnings

import numpy as np
import pytest

from foanalysis.deprecation import AliasDict, with_old_keys
from foanalysis.paper.params import ContactScenario


def _same_warning(call):
    with pytest.warns(DeprecationWarning, match="deprecated, use"):
        return call()


# ------------------------------------------------------------------ the helpers
def test_alias_dict_answers_old_keys_with_a_warning_and_lists_only_new_ones():
    d = AliasDict({"eq10": 1}, {"eq10_implied": "eq10"})
    assert list(d) == ["eq10"] and "eq10_implied" not in d
    assert _same_warning(lambda: d["eq10_implied"]) == 1
    with pytest.raises(KeyError):
        d["nope"]
    assert with_old_keys(d, {"eq10_implied": "eq10", "absent": "missing"}) == {"eq10": 1, "eq10_implied": 1}


# ------------------------------------------------------------------ sample period: dt
def test_contact_scenario_T_is_a_deprecated_dt():
    new = ContactScenario(dt=0.002)
    assert _same_warning(lambda: ContactScenario(T=0.002)) == new
    assert _same_warning(lambda: new.T) == 0.002
    assert _same_warning(lambda: new.replace(T=0.001)).dt == 0.001
    with pytest.raises(TypeError, match="both 'T'"):
        ContactScenario(T=0.002, dt=0.002)
    assert ContactScenario(0.8, 1.0, 1.0, 3.0, 0.002).dt == 0.002  # positional order unchanged


def test_simulate_contact_T_keyword_warns_and_equals_dt():
    from foanalysis.paper.simulation import simulate_contact

    old = _same_warning(lambda: simulate_contact("fo-aic", T=0.002, t_end=0.02))
    new = simulate_contact("fo-aic", dt=0.002, t_end=0.02)
    np.testing.assert_array_equal(old.force, new.force)
    assert new.settings["dt"] == new.settings["T"] == 0.002  # the JSON key "T" kept beside "dt"


@pytest.mark.parametrize("func,args", [("critical_sigma", (0.3,)), ("spectral_radius", (0.05, 0.3))])
def test_stability_functions_take_T_as_a_deprecated_dt(func, args):
    import foanalysis.paper.sampled_data as S

    f = getattr(S, func)
    kw = dict(m_d=1.0, b_d=44.0, k_e=8000.0)
    assert _same_warning(lambda: f(*args, T=0.004, **kw)) == f(*args, dt=0.004, **kw) == f(*args, 0.004, **kw)


@pytest.mark.parametrize("name", ["sigma_bound_printed", "sigma_bound_derived", "sigma_bound_laurent",
                                  "sigma_bound_integral_law"])
def test_bounds_take_T_as_a_deprecated_dt(name):
    import foanalysis.paper.bounds as B

    f = getattr(B, name)
    assert _same_warning(lambda: f(0.3, T=0.004, m_d=1.0, b_d=44.0)) == f(0.3, dt=0.004, m_d=1.0, b_d=44.0)


def test_regions_accept_T_as_a_deprecated_dt():
    from foanalysis.paper.regions import s_domain_bounds, sigma_bounds, stability_region

    assert _same_warning(lambda: sigma_bounds(T=0.002)).as_dict() == sigma_bounds(dt=0.002).as_dict()
    assert sigma_bounds().as_dict()["params"]["T"] == 0.004  # deprecated JSON key beside "dt"
    assert _same_warning(lambda: s_domain_bounds(0.3, T=0.004, m_d=1.0, b_d=44.0)) == s_domain_bounds(0.3, 0.004, 1, 44)
    old = _same_warning(lambda: stability_region("T", "sigma", points=5))
    new = stability_region("dt", "sigma", points=5)
    assert old.x_name == "dt"
    np.testing.assert_array_equal(old.spectral_radius, new.spectral_radius)
    fixed = _same_warning(lambda: stability_region(points=5, T=0.002))
    assert fixed.fixed["dt"] == 0.002


def test_make_filter_old_keywords():
    from foanalysis.paper.simulation import make_filter

    a = _same_warning(lambda: make_filter("oustaloup", 1.0, 44.0, 0.0, 1.3, T=0.004, n_steps=10, N=3))
    b = make_filter("oustaloup", 1.0, 44.0, 0.0, 1.3, dt=0.004, n_steps=10, order=3)
    for _ in range(3):
        a.update(np.ones(1))
        b.update(np.ones(1))
    np.testing.assert_array_equal(a.output(), b.output())


# ------------------------------------------------------------------ Oustaloup settings: band, order
def test_simulate_batch_oustaloup_band_and_N_are_deprecated_band_and_order():
    from foanalysis.paper.simulation import simulate_contact

    old = _same_warning(lambda: simulate_contact("fo-aic", realisation="oustaloup", t_end=0.1,
                                                 oustaloup_band=(1e-1, 1e2), oustaloup_N=3))
    new = simulate_contact("fo-aic", realisation="oustaloup", t_end=0.1, band=(1e-1, 1e2), order=3)
    default = simulate_contact("fo-aic", realisation="oustaloup", t_end=0.1)
    np.testing.assert_array_equal(old.force, new.force)
    assert not np.array_equal(new.force, default.force)  # the settings do reach the filter


def test_approximate_admittance_old_keywords():
    from foanalysis.paper.impedance import approximate_admittance

    old = _same_warning(lambda: approximate_admittance(method="oustaloup", wb=1e-1, wh=1e2, N=3))
    new = approximate_admittance(method="oustaloup", band=(1e-1, 1e2), order=3)
    np.testing.assert_array_equal(old.poles, new.poles)


# ------------------------------------------------------------------ model names: beta_mapped, eq10
def test_realisation_beta_is_a_deprecated_beta_mapped():
    from foanalysis.paper.simulation import simulate_contact

    old = _same_warning(lambda: simulate_contact("fo-aic", realisation="beta", t_end=0.1))
    new = simulate_contact("fo-aic", realisation="beta_mapped", t_end=0.1)
    assert old.realisation == new.realisation == ["beta_mapped"]
    np.testing.assert_array_equal(old.force, new.force)


def test_frequency_model_eq10_implied_is_a_deprecated_eq10():
    from foanalysis.paper.comparison import compare_bode

    comp = compare_bode(omega=[1.0, 10.0])
    assert "eq10" in comp.models and "eq10_implied" not in list(comp.models)
    assert _same_warning(lambda: comp.models["eq10_implied"]) is comp.models["eq10"]
    assert _same_warning(lambda: comp.max_error()["eq10_implied"]) == comp.max_error()["eq10"]
    doc = comp.as_dict()
    for key in ("models", "max_error", "rms_error", "within_tolerance"):
        assert doc[key]["eq10_implied"] == doc[key]["eq10"]


# ------------------------------------------------------------------ the CLI: old flags work and say so
def _cli(capsys, *argv):
    from foanalysis.cli import main

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_simulate_T_and_realisation_beta_still_work_with_a_note(capsys):
    code, out, err = _cli(capsys, "simulate", "--T", "0.002", "--t-end", "0.02", "--realisation", "beta", "--json")
    assert code == 0
    assert "--T is deprecated, use --dt" in err and "--realisation beta is deprecated" in err
    old = json.loads(out)
    code, out, err = _cli(capsys, "simulate", "--dt", "0.002", "--t-end", "0.02", "--realisation", "beta_mapped",
                          "--json")
    assert code == 0 and "deprecated" not in err
    assert json.loads(out) == old and old[0]["realisation"] == "beta_mapped"
    assert len(old[0]["t"]) == 11  # 0.02 s at dt = 2 ms


def test_cli_stability_T_flag_and_axis_still_work_with_a_note(capsys):
    code, out, err = _cli(capsys, "stability", "--T", "0.002", "--json")
    assert code == 0 and "--T is deprecated, use --dt" in err
    doc = json.loads(out)
    assert doc["params"]["dt"] == doc["params"]["T"] == 0.002
    code, out2, _ = _cli(capsys, "stability", "--dt", "0.002", "--json")
    assert json.loads(out2)["sigma_bound"] == doc["sigma_bound"]
    code, out, err = _cli(capsys, "stability", "region", "--x", "T", "--y", "sigma", "--points", "4", "--no-plot",
                          "--json")
    assert code == 0 and "--x T is deprecated, use --x dt" in err
    assert json.loads(out)["region"]["x"]["name"] == "dt"


def test_cli_sweep_json_keeps_the_T_key(capsys):
    code, out, err = _cli(capsys, "simulate", "sweep", "--points", "2", "--t-end", "0.1", "--json")
    assert code == 0
    fixed = json.loads(out)["fixed"]
    assert fixed["dt"] == fixed["T"] == 0.004


def test_quadruped_fo_impedance_h_and_control_period_are_deprecated_dt():
    from foanalysis.paper.quadruped.controllers import FO_PARAMS, FOImpedance
    from foanalysis.paper.quadruped.run import check_scenario
    from foanalysis.paper.params import QUADRUPED_IMPEDANCE

    assert FO_PARAMS == {"m_d": 1.0, "b_d": 50.0, "k_d": 1000.0, "alpha": 1.7}  # Sec. 4.2
    assert QUADRUPED_IMPEDANCE.alpha == FO_PARAMS["alpha"]
    old = _same_warning(lambda: FOImpedance(h=0.01, n_steps=5, n_channels=1))
    new = FOImpedance(dt=0.01, n_steps=5, n_channels=1)
    assert old.dt == new.dt == 0.01
    e = np.linspace(0.0, 1.0, 5)
    np.testing.assert_array_equal([old.force(x, 0.0) for x in e], [new.force(x, 0.0) for x in e])
    assert _same_warning(lambda: check_scenario(1.0, 0.1, control_period=0.01)) == check_scenario(1.0, 0.1, dt=0.01)


@pytest.mark.parametrize("module,name,args", [
    ("foanalysis.time.online", "system_sequence", ([(2.0, 0.5), (1.0, 0.0)], 6)),
    ("foanalysis.time.gl", "gl_system_sequence", ("s^0.5 + 1", 6)),
    ("foanalysis.time.lubich", "lubich_system_sequence", ("s^0.5 + 1", 6)),
])
def test_time_stepping_kernels_take_h_as_a_deprecated_dt(module, name, args):
    import importlib

    f = getattr(importlib.import_module(module), name)
    extra = {"order": 2} if name.startswith("lubich") else {}
    old = _same_warning(lambda: f(*args, h=0.1, **extra))
    np.testing.assert_array_equal(old, f(*args, dt=0.1, **extra))


def test_warnings_of_simulate_contact_still_point_at_the_caller():
    from foanalysis.errors import StabilityWarning
    from foanalysis.paper.simulation import simulate_contact

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        simulate_contact("fo-aic", 0.25, realisation="eq10", t_end=0.04, T=0.004)
    kinds = {w.category for w in caught}
    assert {DeprecationWarning, StabilityWarning} <= kinds
    assert all(w.filename == __file__ for w in caught if w.category in (DeprecationWarning, StabilityWarning))

"""The parameter sets of foanalysis.paper.params are the one source: every field changes what it should.

Each test changes one field of ``ImpedanceParams`` / ``ContactScenario`` away from the paper's value
and checks the simulated (or computed) result against a closed form or a hand derivation, so a
module that ignores the field (or writes its own constant) fails here.
"""
import numpy as np
import pytest

from foanalysis.errors import ParameterError
from foanalysis.paper.params import PAPER_DEFAULT, PAPER_SCENARIO, ContactScenario, ImpedanceParams
from foanalysis.paper.simulation import compare_controllers, fig9_scenario, kd_sweep, simulate_contact

_IDEAL = dict(environment="constant", ideal_tracking=True, friction=False)


def _eq4_force(k_d, k_e=8000.0, F_d=30.0):
    """Eq. 4 (ideal tracking, constant k_e, reference on the surface): f_ss = k_e F_d / (k_e + k_d)."""
    return k_e * F_d / (k_e + k_d)


def test_paper_default_k_d_is_the_critically_damped_value():
    # b_d^2 / (4 m_d): the double root of m_d s^2 + b_d s + k_d, the paper's m_d = 1, b_d = 44
    assert PAPER_DEFAULT.k_d == 44.0**2 / 4.0 == 484.0
    disc = PAPER_DEFAULT.b_d**2 - 4 * PAPER_DEFAULT.m_d * PAPER_DEFAULT.k_d
    assert disc == 0.0


@pytest.mark.parametrize("controller", ["io-ic", "fo-ic"])
@pytest.mark.parametrize("k_d", [150.0, 3000.0])
def test_params_k_d_reaches_the_simulator(controller, k_d):
    res = simulate_contact(controller, params=ImpedanceParams(k_d=k_d), t_end=6.0, **_IDEAL)
    assert res.k_d[0] == k_d
    assert res.force[0, -1] == pytest.approx(_eq4_force(k_d), rel=1e-4)


def test_explicit_k_d_overrides_params_and_defaults_to_484():
    default = simulate_contact("io-ic", t_end=6.0, **_IDEAL)
    assert default.k_d[0] == 484.0 and default.force[0, -1] == pytest.approx(_eq4_force(484.0), rel=1e-4)
    res = simulate_contact("io-ic", k_d=1000.0, params=ImpedanceParams(k_d=150.0), t_end=6.0, **_IDEAL)
    assert res.force[0, -1] == pytest.approx(_eq4_force(1000.0), rel=1e-4)


def test_compare_controllers_reads_k_d_and_alpha_from_params():
    res = compare_controllers(controllers=("io-ic", "fo-ic"), params=ImpedanceParams(k_d=250.0, alpha=1.6),
                              t_end=6.0, **_IDEAL)
    np.testing.assert_array_equal(res.k_d, [250.0, 250.0])
    assert list(res.alpha) == [2.0, 1.6]
    np.testing.assert_allclose(res.force[:, -1], _eq4_force(250.0), rtol=1e-4)


def test_kd_sweep_and_fig9_read_alpha_and_k_d_from_params():
    p = ImpedanceParams(alpha=1.6, k_d=200.0)
    res = kd_sweep((100.0, 2000.0), params=p, t_end=6.0, **_IDEAL)
    assert list(res.alpha) == [2.0, 2.0, 1.6, 1.6]
    np.testing.assert_allclose(res.force[:, -1], _eq4_force(res.k_d), rtol=1e-4)
    # default sweep values include params.k_d
    assert 200.0 in kd_sweep(params=p, t_end=0.04, **_IDEAL).k_d
    out = fig9_scenario(params=p, t_end=0.04)
    for r in out.values():
        assert r.controller == ["io-ic", "fuzzy-io-aic", "fo-ic", "fuzzy-fo-aic"]
        assert list(r.alpha) == [2.0, 2.0, 1.6, 1.6]
        assert list(r.k_d) == [200.0, 0.0, 200.0, 0.0]  # only the -ic controllers carry k_d


def test_sigma_max_is_the_default_update_rate():
    res = simulate_contact("fo-aic", scenario=ContactScenario(sigma_max=0.03), t_end=0.2)
    assert res.sigma_param[0] == 0.03
    assert np.all(res.sigma[0] == 0.03)
    assert simulate_contact("fo-aic", t_end=0.04).sigma_param[0] == PAPER_SCENARIO.sigma_max == 0.05


def test_sigma_min_and_sigma_max_bound_the_fuzzy_schedule():
    lo, hi = 0.02, 0.04
    res = simulate_contact("fuzzy-fo-aic", scenario=ContactScenario(sigma_min=lo, sigma_max=hi), t_end=2.0)
    s = res.sigma[0]
    assert np.all((s >= lo) & (s <= hi)) and s.min() < lo + 0.2 * (hi - lo) and s.max() > hi - 0.2 * (hi - lo)
    # first sample by hand: at rest on the surface e_f = 0 - 30 N -> x = -10 (NB alone), de_f = 0 (ZO alone);
    # Table 1 row NB, column ZO concludes PM; the centroid of PM is its centre 20/3 (up to the 201-point
    # grid), mapped by sigma = lo + (hi - lo)(s* + 10)/20 = lo + (hi - lo) 5/6
    assert s[0] == pytest.approx(lo + (hi - lo) * 5.0 / 6.0, abs=1e-4 * (hi - lo))
    # the same run with sigma_min = 0: the first sample is hi * 5/6
    s0 = simulate_contact("fuzzy-fo-aic", scenario=ContactScenario(sigma_max=hi), t_end=0.04).sigma[0]
    assert s0[0] == pytest.approx(hi * 5.0 / 6.0, abs=1e-4 * hi)


def test_fuzzy_sigma_below_sigma_min_is_refused():
    with pytest.raises(ParameterError, match=r"sigma must be in \[sigma_min=0.02, inf\) for fuzzy-fo-aic.*got 0.01"):
        simulate_contact("fuzzy-fo-aic", 0.01, scenario=ContactScenario(sigma_min=0.02), t_end=0.04)
    with pytest.raises(ParameterError, match="fuzzy_options must not hold sigma_min"):
        simulate_contact("fuzzy-fo-aic", fuzzy_options={"sigma_min": 0.01}, t_end=0.04)


def test_scenario_dt_reaches_the_simulator():
    res = simulate_contact("fo-aic", scenario=ContactScenario(dt=0.002), t_end=0.02)
    np.testing.assert_allclose(np.diff(res.t), 0.002)
    assert res.settings["dt"] == 0.002 and res.settings["scenario"]["dt"] == 0.002


def test_defaults_elsewhere_are_read_from_the_parameter_sets():
    from foanalysis.cli import build_parser
    from foanalysis.cli.stability import _MODEL_DEFAULTS
    from foanalysis.paper.regions import DEFAULTS, sigma_bounds
    from foanalysis.paper.simulation.controllers import CONTROLLER_NAMES, DEFAULT_K_D

    expected = {"sigma": PAPER_SCENARIO.sigma_max, "beta": PAPER_DEFAULT.beta, "dt": PAPER_SCENARIO.dt,
                "m_d": PAPER_DEFAULT.m_d, "b_d": PAPER_DEFAULT.b_d, "k_e": PAPER_SCENARIO.k_e}
    assert DEFAULTS == expected
    assert {k: v for k, v in _MODEL_DEFAULTS.items() if k != "sigma"} == {k: v for k, v in expected.items()
                                                                          if k != "sigma"}
    assert DEFAULT_K_D == PAPER_DEFAULT.k_d
    sim = next(a for a in build_parser()._subparsers._group_actions[0].choices["simulate"]._actions
               if "--controller" in a.option_strings)
    assert sim.help.startswith(f"one of {', '.join(CONTROLLER_NAMES)} or 'all'")
    b = sigma_bounds()
    assert b.params == {"beta": PAPER_DEFAULT.beta, "dt": PAPER_SCENARIO.dt, "m_d": 1.0, "b_d": 44.0, "k_e": 8000.0}


# Paper defaults and the toolkit's Oustaloup filter, by parameter name: a module that writes one of these
# as a literal default (instead of reading params) fails the scan below.
_READ_FROM_PARAMS = {"m_d", "b_d", "beta", "alpha", "dt", "T", "k_e", "F_d", "X_ef", "X_def", "sigma_max", "band",
                     "order"}
_SCANNED = ["paper/derivation/model.py", "paper/measures.py", "paper/claims.py", "paper/simulation/fuzzy.py",
            "paper/simulation/loop.py", "paper/simulation/impedance_filters.py", "paper/simulation/sweep.py",
            "approx/oustaloup.py", "approx/realise.py", "paper/impedance.py", "paper/comparison.py", "paper/studies.py",
            "analysis/bode.py", "report/stability_section.py",
            "report/study_section.py", "report/frequency_section.py", "cli/bode.py"]
_MODULE_CONSTANTS = {"DEFAULTS", "K_E_VALUES", "SIGMA_RANGE", "F_D_N", "BAND"}
_OTHER_MEANING = {("laurent_S", "order"), ("io_admittance", "order")}  # a series order, the IO model's order 2
_PAPER_NUMBERS = {0.05, 0.3, 1.3, 44.0, 0.004, 8000.0, 30.0}


def _literal_copies(path):
    """(line, what) of paper values written as literals in ``path``: defaults, module constants, comparisons."""
    import ast

    def numbers_in(node):
        return [n.value for n in ast.walk(node) if isinstance(n, ast.Constant) and isinstance(n.value, (int, float))
                and not isinstance(n.value, bool)]

    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            args = node.args.args + node.args.kwonlyargs
            defaults = [None] * (len(node.args.args) - len(node.args.defaults)) + node.args.defaults \
                + node.args.kw_defaults
            out += [(d.lineno, f"{node.name}({a.arg}=...)") for a, d in zip(args, defaults)
                    if d is not None and a.arg in _READ_FROM_PARAMS and (node.name, a.arg) not in _OTHER_MEANING
                    and numbers_in(d)]
        elif isinstance(node, ast.Compare) and "report" in path.parts:
            out += [(node.lineno, f"comparison with {v}") for v in numbers_in(node) if v in _PAPER_NUMBERS]
        elif isinstance(node, ast.keyword) and node.arg == "operating_point" and numbers_in(node.value):
            out.append((node.value.lineno, "operating_point literal"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id in _MODULE_CONSTANTS
                                                for t in node.targets) and numbers_in(node.value):
            out.append((node.lineno, f"{node.targets[0].id} = literal"))
    return out


def test_defaults_elsewhere_are_not_literal_copies():
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[2] / "foanalysis"
    bad = [f"{rel}:{line}: {what}" for rel in _SCANNED for line, what in _literal_copies(root / rel)]
    assert not bad, "paper defaults written again instead of read from foanalysis.paper.params:\n" + "\n".join(bad)


def test_the_literal_scan_finds_planted_copies(tmp_path):
    planted = tmp_path / "report" / "x.py"
    planted.parent.mkdir()
    planted.write_text("DEFAULTS = {'m_d': 1.0}\nBAND = (1e-2, 1e3)\n"
                       "def f(w, m_d=1.0, band=(1e-2, 1e3), order=5, other=2.0):\n    return w > 0.05\n"
                       "g(operating_point=(0.05, 0.3))\n")
    found = {what for _, what in _literal_copies(planted)}
    assert found == {"DEFAULTS = literal", "BAND = literal", "f(m_d=...)", "f(band=...)", "f(order=...)",
                     "comparison with 0.05", "operating_point literal"}


def test_plot_labels_are_the_controller_specs_labels():
    from foanalysis.plotting.simulation import plot_contact_force
    from foanalysis.paper.simulation.controllers import CONTROLLERS

    res = compare_controllers(t_end=0.04)
    fig = plot_contact_force(res)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels[:len(res)] == [CONTROLLERS[c].label for c in res.controller]  # then the f_d line


@pytest.mark.parametrize("field,value", [("F_d", 20.0), ("k_e", 12000.0)])
def test_scenario_force_and_stiffness_reach_the_simulator(field, value):
    # eq. 4 again, with the changed field: f_ss = k_e F_d / (k_e + k_d)
    sc = ContactScenario(**{field: value})
    res = simulate_contact("io-ic", scenario=sc, t_end=6.0, **_IDEAL)
    assert res.force[0, -1] == pytest.approx(_eq4_force(484.0, k_e=sc.k_e, F_d=sc.F_d), rel=1e-4)


def test_scenario_force_step_sets_the_fuzzy_input_scales():
    # X_ef = |F_d|, X_def = 10 |F_d| / s (simulation.fuzzy): a scenario with F_d = 20 N schedules as a
    # scheduler given X_ef = 20, X_def = 200 by hand, and not as the paper's 30, 300
    sc = ContactScenario(F_d=20.0)
    res = simulate_contact("fuzzy-fo-aic", scenario=sc, t_end=1.0)
    by_hand = simulate_contact("fuzzy-fo-aic", scenario=sc, t_end=1.0, fuzzy_options={"X_ef": 20.0, "X_def": 200.0})
    paper = simulate_contact("fuzzy-fo-aic", scenario=sc, t_end=1.0, fuzzy_options={"X_ef": 30.0, "X_def": 300.0})
    assert res.settings["fuzzy"] == {"X_ef": 20.0, "X_def": 200.0, "defuzz": "centroid"}
    np.testing.assert_array_equal(res.sigma, by_hand.sigma)
    assert np.max(np.abs(res.sigma - paper.sigma)) > 1e-3
    assert simulate_contact("fuzzy-fo-aic", t_end=0.04).settings["fuzzy"] == {"X_ef": 30.0, "X_def": 300.0,
                                                                              "defuzz": "centroid"}
    with pytest.raises(ParameterError, match="fuzzy_options must give X_ef and X_def when scenario.F_d = 0"):
        simulate_contact("fuzzy-fo-aic", scenario=ContactScenario(F_d=0.0), t_end=0.04)


def test_scenario_stiffness_ripple_reaches_the_simulator():
    res = simulate_contact("fo-aic", scenario=ContactScenario(k_e=9000.0, k_e_amplitude=300.0), t_end=3.0)
    # k_e(t) = k_e + A sin(pi t / 2) (Sec. 4.1): 9300 at t = 1 s, 8700 at t = 3 s
    np.testing.assert_allclose(res.k_e[[0, 250, 750]], [9000.0, 9300.0, 8700.0], rtol=1e-12)


@pytest.mark.parametrize("field,value", [("m", 1.2), ("m_hat", 0.7), ("c_v", 20.0), ("F_c", 10.0)])
def test_plant_fields_change_the_full_plant_run(field, value):
    # no closed form through the servo and friction: the field must at least change the run
    base = simulate_contact("fo-aic", t_end=0.4)
    res = simulate_contact("fo-aic", scenario=ContactScenario(**{field: value}), t_end=0.4)
    assert np.max(np.abs(res.force - base.force)) > 1e-3


@pytest.mark.parametrize("field,value", [("m_d", 3.0), ("b_d", 120.0)])
def test_impedance_mass_and_damping_reach_the_simulator(field, value):
    # the IO-IC filter m_d e'' + b_d e' + k_d e = e_f against k_e: a damping ratio
    # b_d / (2 sqrt(m_d (k_d + k_e))) that falls with m_d and rises with b_d moves the overshoot that way
    base = simulate_contact("io-ic", t_end=2.0, **_IDEAL).metrics["overshoot_N"][0]
    res = simulate_contact("io-ic", params=ImpedanceParams(**{field: value}), t_end=2.0, **_IDEAL)
    over = res.metrics["overshoot_N"][0]
    assert (over > base) if field == "m_d" else (over < base)


def test_rho_is_not_used_by_the_simulator_and_says_so():
    with pytest.warns(UserWarning, match="rho = 1 is not used by the contact simulator"):
        simulate_contact("fo-aic", params=ImpedanceParams(rho=1.0), t_end=0.04)

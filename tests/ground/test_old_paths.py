"""Every import path and name that shipped before the layered layout still answers, warning once.

The tables below are the shipped API, written down from the last release before the move (each
old module's ``__all__``, or its public names), and the new places are written here by hand: they
are the oracle for :data:`foanalysis.deprecation.MOVED_MODULES`, not read from it.
"""
import importlib
import sys
import warnings

import pytest

import foanalysis

# old module -> its public names when it shipped
SHIPPED = {
    'foanalysis.fopoly': ('FOPoly', 'exact_order', 'fraction_gcd', 'parse_fo_poly'),
    'foanalysis.fostability': ('ArgumentPrincipleResult', 'FOStabilityResult', 'MatignonResult', 'argument_principle_count', 'argument_principle_test', 'fo_stability', 'matignon_test'),
    'foanalysis.fostability_results': ('ArgumentPrincipleResult', 'FOStabilityResult', 'MatignonResult'),
    'foanalysis.fractional': ('DEFAULT_BAND', 'DEFAULT_ORDER', 'check_band', 'fractional_power', 'gl_derivative', 'gl_weights', 'oustaloup', 'oustaloup_zpk', 'refined_oustaloup', 'refined_oustaloup_zpk', 'split_order', 'zpk_response'),
    'foanalysis.systems.approx': ('Approximation', 'METHODS', 'approximate', 'pseudo_rational_roots', 'second_order_sections', 'zpk_to_ss'),
    'foanalysis.systems.exact': ('PoleCircle', 'check_times', 'exact_response'),
    'foanalysis.systems.timeresp': ('SystemTimeResponse', 'system_response'),
    'foanalysis.fotime': ('FOTimeResponse', 'MAX_SAMPLES', 'causal_convolve', 'check_time', 'check_time_grid', 'forced_response', 'gl_system_sequence', 'series_inverse', 'step_response', 'toeplitz_solve'),
    'foanalysis.lubich': ('ORDERS', 'STARTING_CORRECTION', 'lubich_solve', 'lubich_system_sequence', 'lubich_weights'),
    'foanalysis.online': ('OnlineToeplitz', 'SCHEMES', 'system_sequence'),
    'foanalysis.mittag_leffler': ('mittag_leffler',),
    'foanalysis.symbolic': ('RouthResult', 'routh_conditions', 'routh_table'),
    'foanalysis.params': ('ContactScenario', 'DEFAULT_BAND', 'DEFAULT_ORDER', 'ImpedanceParams', 'PAPER_DEFAULT', 'PAPER_SCENARIO', 'QUADRUPED_IMPEDANCE', 'SWEEP_RANGES'),
    'foanalysis.impedance': ('ApproximateAdmittance', 'approximate_admittance', 'beta_mapped_admittance', 'contact_loop', 'effective_damping', 'effective_mass', 'effective_stiffness', 'eq10_admittance', 'fo_admittance', 'fo_admittance_response', 'fo_admittance_system', 'fo_impedance', 'fo_impedance_response', 'fo_impedance_system', 'io_admittance', 'paper_effective_damping', 'paper_effective_mass'),
    'foanalysis.frequency': ('BodeComparison', 'ErrorAtlas', 'MODELS', 'ModelResponse', 'compare_bode', 'error_atlas', 'frequency_grid'),
    'foanalysis.bounds': ('check_loop_params', 'exact_s_root_shift', 'sigma_bound_derived', 'sigma_bound_eq19_as_printed', 'sigma_bound_integral_law', 'sigma_bound_laurent', 'sigma_bound_printed'),
    'foanalysis.stability': ('METHODS', 'SIGMA_MAX', 'UPDATES', 'characteristic_polynomial', 'critical_sigma', 'mass_damping', 'spectral_radius', 'state_matrix', 'validate_model_args', 'zoh_matrices'),
    'foanalysis.regions': ('DEFAULTS', 'DEFAULT_RANGES', 'SDomainBounds', 'SigmaBounds', 'StabilityRegion', 'UNITS', 'VARIABLES', 's_domain_bounds', 'sigma_bounds', 'stability_region', 'variant_key'),
    'foanalysis.derivation': ('derivation_markdown', 'derivation_result', 'derivation_step', 'derivation_steps'),
    'foanalysis.derivation.chain': ('CHAIN', 'DERIVED_BOUND', 'DERIVED_EQ17', 'DERIVED_ROWS', 'S_EXACT', 'S_LAURENT', 'S_PAPER', 'chain_steps', 'characteristic', 'derived_bound', 'derived_routh_rows', 'laurent_S_exact', 'printed_eq17', 'printed_eq18', 'printed_eq19', 'printed_eq20'),
    'foanalysis.derivation.model': ('DEFAULTS', 'K_E_VALUES', 'SYM', 'Step', 'delay_sum', 'is_zero', 'laplace_image', 'same_equation'),
    'foanalysis.derivation.prelim': ('PRELIM', 'admittance_eq10', 'admittance_eq9', 'eq1', 'eq2', 'eq3', 'eq4', 'eq5', 'eq6', 'eq7', 'eq8', 'eq9', 'prelim_steps'),
    'foanalysis.derivation.render': ('derivation_markdown', 'derivation_result', 'derivation_steps'),
    'foanalysis.derivation.variants': ('DerivedBounds', 'bound_entry', 'grid_boundary', 'sigma_bounds'),
    'foanalysis.simulation': ('Approach', 'CONTROLLERS', 'CONTROLLER_NAMES', 'ContactResult', 'DEFAULT_K_D', 'FuzzyScheduler', 'InnerLoop', 'PAPER_NUMBERS', 'REALISATIONS', 'SweepResult', 'compare_controllers', 'fig3_scenario', 'fig9_scenario', 'force_metrics', 'kd_sweep', 'make_filter', 'paper_numbers', 'simulate_batch', 'simulate_contact', 'sweep_stability'),
    'foanalysis.simulation.api': ('compare_controllers', 'fig3_scenario', 'fig9_scenario', 'kd_sweep', 'run_group', 'simulate_contact'),
    'foanalysis.simulation.controllers': ('ADAPTIVE_NAMES', 'CONTROLLERS', 'CONTROLLER_NAMES', 'ControllerSpec', 'DEFAULT_K_D', 'PAPER_NUMBERS', 'get_controller'),
    'foanalysis.simulation.environment': ('FORCE_PROFILES', 'STIFFNESS_PROFILES', 'force_profile', 'stiffness_profile'),
    'foanalysis.simulation.fuzzy': ('CENTRES', 'DEFAULT_DEFUZZ', 'FuzzyScheduler', 'LABELS', 'RULE_TABLE', 'input_scales', 'memberships'),
    'foanalysis.simulation.impedance_filters': ('GLFilter', 'LinearFilter', 'REALISATIONS', 'make_filter', 'zoh_discretise'),
    'foanalysis.simulation.loop': ('Approach', 'ContactResult', 'InnerLoop', 'PER_RUN_KEYS', 'RunGroup', 'simulate_batch'),
    'foanalysis.simulation.metrics': ('METRIC_KEYS', 'envelope_growth_rate', 'force_metrics', 'settle_after', 'window_stats'),
    'foanalysis.simulation.sweep': ('SWEEP_PARAMS', 'SWEEP_RANGES', 'SweepResult', 'sweep_stability'),
    'foanalysis.quadruped': (),
    'foanalysis.quadruped.cartesian': ('CartesianLegControl', 'POSTURE_GAINS', 'ROLL_ANGLE_PLACEMENT', 'ROLL_PLACEMENT'),
    'foanalysis.quadruped.contacts': ('FALL_HEIGHT', 'FALL_PITCH', 'FALL_ROLL', 'fall_reason', 'foot_forces', 'foot_lookup'),
    'foanalysis.quadruped.controllers': ('FOAdmittance', 'FOImpedance', 'FOVelocityImpedance', 'FO_PARAMS', 'PD_KD', 'PD_KP', 'direct_fo_torques', 'sampled_pd_torque', 'stance_torques'),
    'foanalysis.quadruped.gait': ('LOAD_RAMP', 'TrotGait', 'bezier_blend'),
    'foanalysis.quadruped.metrics': ('BOUNCE_CLEARANCE_M', 'CONTACT_THRESHOLD_N', 'SANE_PEAK_FACTOR', 'SANE_ROLL_RAD', 'contact_episodes', 'gait_checks', 'landing_metrics', 'moving_average', 'torque_metrics', 'tracking_rms', 'walk_failures', 'walking_metrics'),
    'foanalysis.quadruped.model': ('DIMS', 'LEGS', 'LegIndex', 'MODELS', 'MODEL_FILE', 'QuadrupedDims', 'leg_fk', 'leg_ik', 'leg_index', 'load_model', 'set_foot_impedance', 'set_servo_gains', 'set_trunk_height', 'trunk_state'),
    'foanalysis.quadruped.render': ('gl_available', 'render_frames', 'render_result_frames'),
    'foanalysis.quadruped.result': ('QuadrupedResult',),
    'foanalysis.quadruped.run': ('DEFAULT_SOLIMP', 'DEFAULT_SOLREF', 'PAPER_CLAIMS', 'QuadrupedResult', 'check_scenario', 'contact_sensitivity', 'run_quadruped'),
    'foanalysis.quadruped.study': ('DEFAULT_SETTINGS', 'HOLDS_FRACTION', 'NOT_HOLDS_FRACTION', 'QuadrupedStudy', 'matched_tuning', 'sensitivity_study', 'study_verdict'),
}

# old module (or package) -> where its names live now, in lookup order
NEW_PLACES = {
    "foanalysis.fopoly": ("foanalysis.systems.fopoly",),
    "foanalysis.fostability": ("foanalysis.systems.stability",),
    "foanalysis.fostability_results": ("foanalysis.systems.stability_results",),
    "foanalysis.fractional": ("foanalysis.approx.oustaloup", "foanalysis.time.weights", "foanalysis.time.gl",
                              "foanalysis.systems.frequency"),
    "foanalysis.systems.approx": ("foanalysis.approx.realise",),
    "foanalysis.systems.exact": ("foanalysis.time.exact",),
    "foanalysis.systems.timeresp": ("foanalysis.time.responses",),
    "foanalysis.fotime": ("foanalysis.time.gl", "foanalysis.time.convolution"),
    "foanalysis.lubich": ("foanalysis.time.lubich",),
    "foanalysis.online": ("foanalysis.time.online",),
    "foanalysis.mittag_leffler": ("foanalysis.time.mittag_leffler",),
    "foanalysis.symbolic": ("foanalysis.analysis.routh",),
    "foanalysis.params": ("foanalysis.paper.params",),
    "foanalysis.impedance": ("foanalysis.paper.impedance",),
    "foanalysis.frequency": ("foanalysis.paper.comparison",),
    "foanalysis.bounds": ("foanalysis.paper.bounds",),
    "foanalysis.stability": ("foanalysis.paper.sampled_data",),
    "foanalysis.regions": ("foanalysis.paper.regions",),
    "foanalysis.derivation": ("foanalysis.paper.derivation",),
    "foanalysis.simulation": ("foanalysis.paper.simulation",),
    "foanalysis.quadruped": ("foanalysis.paper.quadruped",),
}

# the lazy names of ``foanalysis`` when it shipped
SHIPPED_ROOT_NAMES = ('Approximation', 'ArgumentPrincipleResult', 'BodeComparison', 'CONTROLLERS', 'ContactScenario', 'ErrorAtlas', 'FOAnalysisError', 'FOPoly', 'FOStabilityResult', 'FOTF', 'FOTimeResponse', 'FuzzyScheduler', 'ImpedanceParams', 'MarginsResult', 'MatignonResult', 'PAPER_DEFAULT', 'PAPER_SCENARIO', 'ParameterError', 'ParseError', 'QuadrupedResult', 'RouthResult', 'SDomainBounds', 'SigmaBounds', 'StabilityRegion', 'StabilityWarning', 'Study', 'approximate', 'approximate_admittance', 'beta_mapped_admittance', 'build_report', 'characteristic_polynomial', 'compare_bode', 'compare_controllers', 'contact_sensitivity', 'critical_sigma', 'derivation_markdown', 'derivation_result', 'derivation_steps', 'effective_damping', 'effective_mass', 'eq10_admittance', 'error_atlas', 'exact_s_root_shift', 'feedback', 'fig3_scenario', 'fig9_scenario', 'fo_admittance', 'fo_admittance_response', 'fo_impedance', 'fo_impedance_response', 'fo_stability', 'forced_response', 'fotf', 'fractional_power', 'frequency_grid', 'gl_derivative', 'gl_weights', 'h2_norm', 'hinf_norm', 'io_admittance', 'kd_sweep', 'load_study', 'mittag_leffler', 'open_results', 'oustaloup', 'oustaloup_zpk', 'parallel', 'parse_fo_poly', 'parse_system', 'plot_quadruped_forces', 'plot_region', 'refined_oustaloup', 'refined_oustaloup_zpk', 'render_quadruped_frames', 'routh_conditions', 'routh_table', 'run_quadruped', 'run_study', 's_domain_bounds', 'series', 'sigma_bound_derived', 'sigma_bound_eq19_as_printed', 'sigma_bound_integral_law', 'sigma_bound_laurent', 'sigma_bound_printed', 'sigma_bounds', 'simulate_contact', 'spectral_radius', 'stability_margins', 'stability_region', 'state_matrix', 'step_response', 'summarize', 'sweep_stability', 'system_norms', 'zpk_response')


def _new_places(old):
    if old in NEW_PLACES:
        return NEW_PLACES[old]
    package, _, sub = old.rpartition(".")
    return tuple(f"{p}.{sub}" for p in NEW_PLACES[package])


def _fresh_import(old):
    """Import ``old`` as a first import would (the alias entries of earlier imports dropped)."""
    for name in [n for n in sys.modules if n in SHIPPED]:
        del sys.modules[name]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        module = importlib.import_module(old)
    return module, [str(w.message) for w in caught if issubclass(w.category, DeprecationWarning)]


@pytest.fixture(autouse=True)
def _restore_modules():
    # an import of a submodule sets it as an attribute of its parent: foanalysis.mittag_leffler
    # (the module) would then hide the function of that name for the rest of the session
    saved = {n: m for n, m in sys.modules.items() if n in SHIPPED}
    parents = {n: dict(vars(m)) for n, m in sys.modules.items() if n == "foanalysis" or n.startswith("foanalysis.")}
    yield
    for n in [n for n in sys.modules if n in SHIPPED]:
        del sys.modules[n]
    sys.modules.update(saved)
    for n, before in parents.items():
        attrs = vars(sys.modules[n])
        for key in [k for k in attrs if k not in before]:
            del attrs[key]
        attrs.update(before)


@pytest.mark.parametrize("old", sorted(SHIPPED))
def test_old_path_warns_once_naming_the_new_place_and_returns_the_same_objects(old):
    places = _new_places(old)
    module, messages = _fresh_import(old)
    assert len(messages) == 1, messages
    assert old in messages[0] and all(p in messages[0] for p in places), messages[0]
    new_modules = [importlib.import_module(p) for p in places]
    for name in SHIPPED[old]:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)
            obj = getattr(module, name)
        owners = [m for m in new_modules if hasattr(m, name)]
        assert owners, f"{old}.{name} is in none of {places}"
        assert obj is getattr(owners[0], name), f"{old}.{name} is not {owners[0].__name__}.{name}"


def test_an_old_module_path_is_the_new_module_itself():
    # not a copy: monkeypatching or isinstance checks through the old path see the new module
    module, _ = _fresh_import("foanalysis.lubich")
    assert module is importlib.import_module("foanalysis.time.lubich")
    module, _ = _fresh_import("foanalysis.quadruped.run")
    assert module is importlib.import_module("foanalysis.paper.quadruped.run")
    assert module.__spec__.name == "foanalysis.paper.quadruped.run"


def test_from_import_of_an_old_path_works():
    with pytest.warns(DeprecationWarning, match="foanalysis.time.gl"):
        for name in [n for n in sys.modules if n in SHIPPED]:
            del sys.modules[name]
        from foanalysis.fotime import step_response
    from foanalysis.time.gl import step_response as new

    assert step_response is new


@pytest.mark.parametrize("name", SHIPPED_ROOT_NAMES)
def test_every_shipped_root_name_still_answers(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)  # a deprecated name says so itself
        obj = getattr(foanalysis, name)
    home = getattr(obj, "__module__", None)
    if home and home.startswith("foanalysis.") and hasattr(obj, "__qualname__") and "." not in obj.__qualname__:
        # a function or class: the object defined in its (new) module, not a copy
        assert getattr(importlib.import_module(home), obj.__name__) is obj
    assert name in dir(foanalysis)


def _fresh_python(code):
    import subprocess

    return subprocess.run([sys.executable, "-W", "always", "-c", code], capture_output=True, text=True, timeout=120)


def test_an_old_module_never_hides_the_root_name_it_shares():
    # foanalysis.mittag_leffler is a function and was a module: importing the module path must
    # not replace the function on the package (the import system sets submodules on their parent)
    p = _fresh_python("import foanalysis.mittag_leffler, foanalysis, math\n"
                      "v = foanalysis.mittag_leffler(1.0, 1.0)\n"
                      "print(abs(complex(v) - math.e) < 1e-12)")
    assert p.returncode == 0 and p.stdout.strip() == "True", p.stderr


def test_patching_a_name_of_a_split_module_patches_where_it_lives():
    from unittest import mock

    for name in [n for n in sys.modules if n in SHIPPED]:
        del sys.modules[name]
    with pytest.warns(DeprecationWarning):
        old = importlib.import_module("foanalysis.fotime")
    gl = importlib.import_module("foanalysis.time.gl")
    real = gl.step_response
    with mock.patch("foanalysis.fotime.step_response", "patched"):
        assert gl.step_response == "patched"
    assert gl.step_response is real and old.step_response is real
    assert set(SHIPPED["foanalysis.fotime"]) <= set(dir(old))


def test_data_files_and_python_m_through_old_paths():
    p = _fresh_python("import pkgutil\nprint(len(pkgutil.get_data('foanalysis.quadruped', 'quadruped.xml') or b''))")
    assert p.returncode == 0 and int(p.stdout) > 1000, p.stderr
    import subprocess

    q = subprocess.run([sys.executable, "-W", "always", "-m", "foanalysis.lubich"], capture_output=True, text=True,
                       timeout=120)
    assert q.returncode == 0 and "foanalysis.time.lubich" in q.stderr


def test_the_warning_points_at_the_importing_line():
    # attributed to importlib/__init__.py, the default filters would hide it in __main__
    p = _fresh_python("from foanalysis import lubich")
    assert p.stderr.startswith("<string>:1: DeprecationWarning: module foanalysis.lubich"), p.stderr

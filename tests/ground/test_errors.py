import math

import pytest

from foanalysis.errors import ParameterError, check_int, check_positive, check_range, check_real
from foanalysis.paper.params import ContactScenario, ImpedanceParams


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, "abc", None])
def test_check_real_rejects_non_finite(value):
    with pytest.raises(ParameterError, match="x must be"):
        check_real("x", value)


def test_check_range_message_names_parameter_value_and_range():
    with pytest.raises(ParameterError, match=r"alpha must be in \(1, 2\) for the FO impedance, got 2.4"):
        check_range("alpha", 2.4, 1, 2, why="for the FO impedance")


def test_check_positive_and_int():
    assert check_positive("m_d", 2) == 2.0
    with pytest.raises(ParameterError, match=r"m_d must be in \(0, inf\), got -1"):
        check_positive("m_d", -1)
    with pytest.raises(ParameterError, match=r"N must be an integer in \[1, inf\], got 0"):
        check_int("N", 0, lo=1)


def test_paper_defaults_sec_4_1():
    p, s = ImpedanceParams(), ContactScenario()
    assert (p.m_d, p.b_d, p.alpha) == (1.0, 44.0, 1.3)
    assert p.beta == pytest.approx(0.3)
    assert (s.m, s.m_hat, s.c_v, s.F_c, s.dt, s.k_e, s.F_d) == (0.8, 1.0, 1.0, 3.0, 0.004, 8000.0, 30.0)
    assert (s.sigma_min, s.sigma_max) == (0.0, 0.05)


@pytest.mark.parametrize("field,value", [("m_d", 0), ("b_d", -3), ("alpha", 2.5), ("alpha", math.nan)])
def test_impedance_params_reject_bad(field, value):
    with pytest.raises(ParameterError, match=field):
        ImpedanceParams(**{field: value})


# ---------------------------------------------------------------- the array validators
import numpy as np  # noqa: E402
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from fractions import Fraction  # noqa: E402

from foanalysis.errors import (
    ConsistencyError,
    FOAnalysisError,
    broadcast_batches,
    broadcast_shape,
    check_array,
    check_batch,
    check_fraction,
    check_pair,
    check_real_array,
    interval_text,
    require,
)

ENDS = st.sampled_from([None, -1.0, 0.0, 0.5, 2.0])


@settings(max_examples=150, deadline=None)
@given(values=st.lists(st.floats(-3, 3) | st.sampled_from([math.nan, math.inf, -math.inf]), min_size=1, max_size=6),
       lo=ENDS, hi=ENDS, lo_open=st.booleans(), hi_open=st.booleans())
def test_check_array_refuses_exactly_the_values_outside_and_names_the_first(values, lo, hi, lo_open, hi_open):
    # oracle: the interval written out with Python comparisons, element by element
    def inside(v):
        return (math.isfinite(v) and (lo is None or (v > lo if lo_open else v >= lo))
                and (hi is None or (v < hi if hi_open else v <= hi)))

    bad = [v for v in values if not inside(v)]
    if not bad:
        assert check_array("x", values, lo, hi, lo_open, hi_open).tolist() == values
        return
    with pytest.raises(ParameterError) as exc:
        check_array("x", values, lo, hi, lo_open, hi_open)
    # the array message is the scalar one for its first bad element
    with pytest.raises(ParameterError) as scalar:
        check_range("x", bad[0], lo, hi, lo_open, hi_open)
    assert str(exc.value) == str(scalar.value)


@pytest.mark.parametrize("value, match", [
    ("0.3", r"x must be a real number, got '0.3'"),
    (["a", "b"], r"x must be an array of real numbers, got 'a'"),
    ([1, [2, 3]], r"x must be an array of real numbers, got \[1, \[2, 3\]\]"),
    (None, r"x must be a real number, got None"),
    ([True, False], r"x must be an array of real numbers"),
    ([1 + 2j], r"x must be real numbers, got complex values"),
    ([1.0, float("nan")], r"x must be finite, got nan"),
])
def test_check_array_refuses_what_is_not_real_numbers(value, match):
    with pytest.raises(ParameterError, match=match):
        check_array("x", value)


def test_check_array_messages_of_the_interval_ends():
    assert interval_text(0, None, lo_open=False) == "[0, inf)" and interval_text(None, 1) == "(-inf, 1)"
    with pytest.raises(ParameterError, match=r"beta must be in \(0, 1\) \(beta = alpha - 1\), got 1.2"):
        check_array("beta", [[0.3], [1.2]], 0, 1, why="(beta = alpha - 1)")
    with pytest.raises(ParameterError, match=r"y must be a 1-D array, got shape \(2, 1\)"):
        check_real_array("y", [[1.0], [2.0]], ndim=1)
    assert check_array("T", 0.004, lo=0).shape == ()  # a scalar stays 0-d


def test_check_batch_is_one_dimensional_and_not_empty():
    assert check_batch("sigma", 0.05).tolist() == [0.05]
    assert check_batch("sigma", [[0.01, 0.02]]).tolist() == [0.01, 0.02]
    with pytest.raises(ParameterError, match=r"sigma must be a number or a non-empty list of numbers, got \[\]"):
        check_batch("sigma", [])
    with pytest.raises(ParameterError, match=r"k_d must be in \[0, inf\), got -1"):
        check_batch("k_d", [3.0, -1.0], lo=0, lo_open=False)


@pytest.mark.parametrize("shapes", [[(2,), ()], [(3, 1), (1, 4)], [(2, 3), (3,)], [(2,), (3,)], [(2, 2), (3,)]])
def test_broadcast_shape_agrees_with_numpy_and_names_the_arrays(shapes):
    arrays = {f"p{i}": np.zeros(s) for i, s in enumerate(shapes)}
    try:
        expected = np.broadcast(*arrays.values()).shape  # oracle: numpy's own rule
    except ValueError:
        expected = None
    if expected is not None:
        assert broadcast_shape(**arrays) == expected
        out = broadcast_batches(**arrays)
        assert all(a.shape == expected and a.flags.writeable for a in out)
        return
    with pytest.raises(ParameterError, match=r"p0, p1 must have shapes that broadcast together, got p0 \("):
        broadcast_shape(**arrays)


def test_check_pair():
    assert check_pair("band", (1e-3, 1e3)) == (1e-3, 1e3)
    for bad in ("ab", 5.0, None, [1.0, 2.0, 3.0], {"lo": 1, "hi": 2}):
        with pytest.raises(ParameterError, match=r"band must be two numbers \(lo, hi\), got"):
            check_pair("band", bad)


def test_require_raises_a_consistency_error_that_is_not_a_user_error():
    require(True, "never shown")
    with pytest.raises(ConsistencyError, match="internal check failed: eq. 17"):
        require(False, "eq. 17")
    # the CLI turns FOAnalysisError into one line; a failed internal check must keep its traceback
    assert not issubclass(ConsistencyError, FOAnalysisError) and issubclass(ConsistencyError, RuntimeError)


# ---------------------------------------------------------------- validators the modules share
def test_loop_parameters_are_validated_once_for_bounds_and_stability():
    from foanalysis.paper.bounds import sigma_bound_derived
    from foanalysis.paper.sampled_data import spectral_radius

    for call in (lambda b: sigma_bound_derived(b, 0.004, 1, 44), lambda b: spectral_radius(0.1, b, 0.004, 1, 44, 8e3)):
        with pytest.raises(ParameterError, match=r"^beta must be in \(0, 1\) \(beta = alpha - 1 of eq. 9\), got 1.2$"):
            call([0.3, 1.2])
    with pytest.raises(ParameterError, match=r"sigma, beta must have shapes that broadcast together"):
        spectral_radius([0.1, 0.2], [0.3, 0.4, 0.5], 0.004, 1, 44, 8e3)
    with pytest.raises(ParameterError, match=r"beta, dt must have shapes that broadcast together"):
        sigma_bound_derived([0.3, 0.4, 0.5], [0.004, 0.01], 1, 44)
    with pytest.raises(ParameterError, match=r"sigma must be a real number, got None"):
        spectral_radius(None, 0.3, 0.004, 1, 44, 8e3)


def test_run_group_broadcasts_a_batch():
    from foanalysis.paper.simulation import api

    g = api.run_group("fo-aic", [0.01, 0.05], 1.3, 0.0, "gl")
    assert g.sigma.tolist() == [0.01, 0.05] and g.alpha.tolist() == [1.3, 1.3] and g.k_d.tolist() == [0.0, 0.0]
    assert not hasattr(api, "_group")  # the old private alias is gone (it was never public)
    with pytest.raises(ParameterError, match=r"sigma, alpha must have shapes that broadcast together"):
        api.run_group("fo-aic", [0.01, 0.05], [1.3, 1.4, 1.5], 0.0, "gl")
    with pytest.raises(ParameterError, match=r"alpha must be in \(1, 2\] for the FO controllers, got 2.5"):
        api.run_group("fo-ic", 0.0, [1.3, 2.5], 0.0, "gl")
    assert api.run_group("io-ic", 0.0, 2.0, 0.0, "gl").alpha.tolist() == [2.0]  # no FO range for IO


def test_to_jsonable_moved_below_the_cli_and_is_still_importable_there():
    from foanalysis.cli.common import to_jsonable as from_cli
    from foanalysis.jsonable import to_jsonable

    assert from_cli is to_jsonable
    assert to_jsonable({"a": np.array([1.0, np.inf]), 3: np.int64(2), "b": np.bool_(True)}) == \
        {"a": [1.0, None], "3": 2, "b": True}


@pytest.mark.parametrize("value, expected", [
    (1.798, Fraction(899, 500)), (0.1, Fraction(1, 10)), (" 2.2 ", Fraction(11, 5)), (Fraction(1, 3), Fraction(1, 3)),
    (np.int64(3), Fraction(3)), (np.float64(0.3), Fraction(3, 10)), ("1/3", Fraction(1, 3)),
])
def test_check_fraction_takes_numbers_as_typed(value, expected):
    # oracle: the exact decimal the user wrote, not the binary float (0.1 != 3602879701896397/2^55)
    assert check_fraction("order", value) == expected


@pytest.mark.parametrize("value, match", [
    (math.nan, "order must be finite, got nan"), (True, "order must be a real number, got True"),
    ("abc", "order must be a finite real number, got 'abc'"), (None, "order must be a finite real number"),
    (1e4, r"order must be in \[0, 1000\], got 10000"), (-0.5, r"order must be in \[0, 1000\], got -0.5"),
])
def test_check_fraction_refuses(value, match):
    with pytest.raises(ParameterError, match=match):
        check_fraction("order", value, 0, 1000)

import math

import pytest

from foanalysis.errors import ParameterError, check_int, check_positive, check_range, check_real
from foanalysis.params import ContactScenario, ImpedanceParams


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

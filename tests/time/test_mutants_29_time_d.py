"""Issue 29: surviving mutant of ``system_response`` (foanalysis/time/responses.py).

Oracle: the documented error of check_positive, which names the parameter and the value.
"""
import numpy as np
import pytest

import foanalysis
from foanalysis.errors import ParameterError


@pytest.mark.parametrize("bad", [-1, 0])
def test_bad_tol_error_names_tol_and_value(bad):
    # mutant 29: check_positive("tol", tol) with another name
    g = foanalysis.fotf("1/(s^0.5+1)")
    with pytest.raises(ParameterError) as exc:
        g.step_response(np.linspace(0.0, 1.0, 11), tol=bad)
    assert str(exc.value) == f"tol must be in (0, inf), got {bad}"

"""Issue 29: method="auto" when neither the exact method nor a stepping one meets tol.

A grid of 4 samples is too short for the stepping methods' step-doubling estimate (None): the exact
method, which has an estimate, must be chosen over one without.  Oracle: the closed form 1 - e^-t
of the step response of 1/(s + 1); the stepping result carries no estimate to compare.
"""
import numpy as np
import pytest

from foanalysis.errors import AccuracyWarning
from foanalysis.systems import fotf
from foanalysis.time.responses import system_response


def test_auto_prefers_an_estimate_to_none_when_tol_is_out_of_reach():
    t = np.linspace(0.0, 1.0, 4)
    with pytest.warns(AccuracyWarning):
        r = system_response(fotf("1/(s+1)"), t, "step", method="auto", tol=1e-15)
    assert r.method == "exact"
    assert "below lubich3's inf" in r.method_choice
    assert r.within_tol is False
    np.testing.assert_allclose(r.y, 1.0 - np.exp(-t), atol=1e-9)
    assert r.error_estimate is not None and np.all(np.isfinite(r.error_estimate))

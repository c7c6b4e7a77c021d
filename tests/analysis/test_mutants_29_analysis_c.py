"""Issue 29: oracle tests for surviving mutants in foanalysis.analysis (sympy's exact values)."""
import numpy as np
import pytest
import sympy as sp

import foanalysis as fa


@pytest.mark.parametrize("value", [3_000_000, np.array([3_000_000, 2_500_000]), [3_000_000]])
def test_routh_evaluator_integer_inputs_are_read_as_floats(value):
    # s^2 + K s + (K^3 - 1): stable for every K > 1; K^3 overflows int64 at K = 3e6 (2.7e19 > 9.2e18)
    K = sp.Symbol("K")
    r = fa.routh_table([1, K, K ** 3 - 1])
    stable, entries = r.evaluator([K])(value)
    ks = np.atleast_1d(np.asarray(value))
    exact = np.array([[float(c.subs(K, sp.Integer(int(k)))) for k in ks] for c in r.first_column])
    np.testing.assert_allclose(np.asarray(entries, dtype=float).reshape(exact.shape), exact, rtol=1e-15)
    assert np.all(stable)

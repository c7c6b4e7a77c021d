"""Issue 29: surviving mutants of ``matignon_test`` (foanalysis/systems/stability.py).

Oracles: the documented limits (``_DENSE_MAX``, ``_SPARSE_TERMS``, ``_DENSE_DEGREE``), the
closed-form companion size 8 n^2 bytes, and the documented solver choice of "auto".
"""
import re

import numpy as np
import pytest

from foanalysis.errors import ParameterError
from foanalysis.systems import stability
from foanalysis.systems.stability import matignon_test


def _poly(orders):
    # orders in w = s^(1/2) (the parser caps s-orders at 1000); an odd one keeps the base 1/2
    assert any(o % 2 for o in orders)
    return " + ".join(f"s^{o / 2:g}" if o else "1" for o in orders)


def test_not_attempted_note_states_degree_and_terms():
    # mutant 118: note=None on the "not attempted" branch (degree > _DENSE_MAX, > _SPARSE_TERMS terms)
    n = stability._DENSE_MAX + 1
    k = stability._SPARSE_TERMS + 1
    orders = list(range(n, n - (k - 1), -1)) + [0]
    assert len(orders) == k
    res = matignon_test(_poly(orders))
    assert res.applicable is False
    assert res.note is not None
    assert f"degree {n} in w with {k} terms" in res.note
    assert "not attempted" in res.note
    mib = 8 * n ** 2 / 2 ** 20
    assert f"{mib:.0f} MiB" in res.note


def test_dense_refusal_states_companion_mib():
    # mutant 171: the MiB figure of the refused dense companion matrix divided by 2**21
    n = 2 * stability._DENSE_MAX + 1
    with pytest.raises(ParameterError) as exc:
        # w = s^0.4: s^800.4 = w^2001 (the parser caps s-orders at 1000)
        matignon_test(f"s^{n * 0.4:g} + s^0.4 + 1", solver="dense")
    msg = str(exc.value)
    assert f"{n} x {n} companion" in msg
    mib = round(8 * n * n / 2 ** 20)  # 8-byte floats, n x n
    assert re.search(r"\((\d+) MiB", msg).group(1) == str(mib)


def _low_heavy():
    # n = 400, low = 350: n - low = 50 <= _DENSE_DEGREE < n + low
    low = 350
    assert 400 - low <= stability._DENSE_DEGREE < 400 + low
    # w = s^(1/2): s^200 + 3 s^175.5 + 2 s^175 = w^350 (w^50 + 3 w + 2), whose zeros on the
    # principal sheet the sheet solver finds, so a wrong "auto" choice shows in root_solver
    return "s^200 + 3*s^175.5 + 2*s^175", low


def test_auto_uses_dense_solver_when_reduced_degree_is_small():
    # mutant 186: n + low instead of n - low in the "auto" choice of the sheet / Aberth path
    poly, low = _low_heavy()
    res = matignon_test(poly, solver="auto")
    dense = matignon_test(poly, solver="dense")
    assert res.root_solver == "companion eigenvalues (numpy.roots)"
    assert res.root_solver == dense.root_solver
    assert res.stable == dense.stable
    assert res.n_unstable == dense.n_unstable
    np.testing.assert_allclose(np.asarray(res.roots_w, float), np.asarray(dense.roots_w, float))


def test_auto_small_reduced_degree_skips_the_aberth_cost_check(monkeypatch):
    # mutant 186 on the check_cost guard: the cost check of the Aberth path must not run when the
    # reduced degree n - low is small, so a tiny time budget does not refuse it
    monkeypatch.setenv("FOANALYSIS_MAX_SECONDS", "1e-12")
    poly, _ = _low_heavy()
    res = matignon_test(poly, solver="auto")
    assert res.root_solver == "companion eigenvalues (numpy.roots)"

"""Routh-Hurwitz routine: textbook cases, closed forms, numpy-roots property tests, grid evaluator."""
import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from foanalysis.errors import ParameterError, ParseError
from foanalysis.analysis.routh import EPSILON, routh_table, routh_conditions

s = sp.Symbol("s")


def rhp_roots(coeffs):
    r = np.roots(np.asarray(coeffs, dtype=float))
    return int(np.sum(r.real > 0)), float(np.min(np.abs(r.real)))


# (coefficients, expected first column (hand/textbook), expected special case kind, RHP roots)
TEXTBOOK = [
    ([1, 2, 3, 4], [1, 2, 1, 4], None, 0),
    ([1, -1, 2], [1, -1, 2], None, 2),
    ([2, 1, 3, 5, 10], [2, 1, -7, sp.Rational(45, 7), 10], None, 2),       # Ogata: 2 sign changes
    ([1, 2, 3, 6, 5, 3], None, "epsilon at s^3", 2),                         # Nise ex. 6.2
    ([1, 2, 2, 4, 11, 10], None, "epsilon at s^3", 2),
    ([1, 7, 6, 42, 8, 56], [1, 7, 28, 21, sp.Rational(28, 3), 56], "auxiliary polynomial at s^3", 0),  # Nise ex. 6.4
    ([1, 1, 1, 1], [1, 1, 2, 1], "auxiliary polynomial at s^1", 0),        # (s+1)(s^2+1)
    ([1, 0, 3, 0, 2], [1, 4, sp.Rational(3, 2), sp.Rational(2, 3), 2], "auxiliary polynomial at s^3", 0),
    ([1, 0, 0, 0, 4], None, "auxiliary polynomial at s^3", 2),              # s^4 + 4: roots +-1 +-j
]


@pytest.mark.parametrize("coeffs, first, special, rhp", TEXTBOOK)
def test_textbook_cases(coeffs, first, special, rhp):
    r = routh_table(coeffs)
    if first is not None:
        assert [sp.nsimplify(c) for c in r.first_column] == first
    assert (special in r.special) if special else r.special == ()
    assert r.sign_changes == rhp
    assert r.hurwitz is (rhp == 0 and special is None)


def test_row_of_zeros_auxiliary_polynomial_holds_the_imaginary_roots():
    r = routh_table([1, 7, 6, 42, 8, 56])
    (aux,) = r.auxiliary
    assert sp.expand(aux - (7 * s ** 4 + 42 * s ** 2 + 56)) == 0
    # oracle: the jw roots of the polynomial (+-j sqrt2, +-j2) are the roots of the auxiliary polynomial
    assert set(sp.solve(aux, s)) == {sp.I * sp.sqrt(2), -sp.I * sp.sqrt(2), 2 * sp.I, -2 * sp.I}


def test_epsilon_entries_have_textbook_limits():
    r = routh_table([1, 2, 3, 6, 5, 3])
    assert EPSILON in r.first_column[3].free_symbols
    # Nise: s^2 entry (6 eps - 7)/eps -> -inf, s^1 entry -> 7/2 (hand-computed)
    assert sp.limit(r.first_column[3], EPSILON, 0, "+") == -sp.oo
    assert sp.limit(r.first_column[4], EPSILON, 0, "+") == sp.Rational(7, 2)


def test_symbolic_cubic_matches_closed_form():
    a3, a2, a1, a0 = sp.symbols("a3 a2 a1 a0", positive=True)
    r = routh_table(a3 * s ** 3 + a2 * s ** 2 + a1 * s + a0, s)
    assert sp.cancel(r.first_column[2] - (a2 * a1 - a3 * a0) / a2) == 0
    assert r.first_column[3] == a0
    conds = routh_conditions([a3, a2, a1, a0])
    assert sp.cancel(conds[2].lhs - (a2 * a1 - a3 * a0) / a2) == 0 and conds[2].rhs == 0


def test_symbolic_quartic_matches_hurwitz_determinants():
    a = sp.symbols("a0:5", positive=True)
    r = routh_table([a[4], a[3], a[2], a[1], a[0]])
    H2 = a[3] * a[2] - a[4] * a[1]
    H3 = a[1] * H2 - a[3] ** 2 * a[0]
    # Routh first column = ratios of Hurwitz determinants (independent classical identity)
    assert sp.cancel(r.first_column[2] - H2 / a[3]) == 0
    assert sp.cancel(r.first_column[3] - H3 / H2) == 0


@settings(max_examples=80, deadline=None)
@given(st.lists(st.integers(-9, 9), min_size=2, max_size=7).filter(lambda c: c[0] != 0))
def test_routh_agrees_with_numpy_roots(coeffs):
    rhp, closest = rhp_roots(coeffs)
    assume(closest > 1e-6)  # no roots on (or numerically at) the imaginary axis
    r = routh_table(coeffs)
    assert r.sign_changes == rhp
    assert r.hurwitz is (rhp == 0)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(0.1, 3.0), st.floats(0.0, 3.0), st.booleans()), min_size=1, max_size=4))
def test_routh_counts_rhp_roots_of_polynomials_built_from_roots(spec):
    roots = []
    for mag, im, neg in spec:
        re = -mag if neg else mag
        roots += [complex(re, im), complex(re, -im)] if im > 1e-3 else [complex(re, 0)]
    coeffs = np.real(np.poly(roots))
    r = routh_table(list(coeffs))
    assert r.sign_changes == sum(1 for z in roots if z.real > 0)


def test_evaluator_over_grid_matches_batched_eigenvalues():
    a, b, c = sp.symbols("a b c")
    r = routh_table([1, a, b, c])
    f = r.evaluator([a, b, c])
    rng = np.random.default_rng(1)
    A, B, C = rng.uniform(-2, 4, size=(3, 4000))
    stable, entries = f(A, B, C)
    assert entries.shape == (4, 4000)
    comp = np.zeros((4000, 3, 3))
    comp[:, 0, :] = -np.stack([A, B, C], axis=1)
    comp[:, 1, 0] = comp[:, 2, 1] = 1.0
    maxre = np.linalg.eigvals(comp).real.max(axis=1)
    keep = np.abs(maxre) > 1e-6
    assert np.array_equal(stable[keep], (maxre < 0)[keep])
    assert stable.any() and (~stable).any()


def test_evaluator_broadcasts():
    k = sp.Symbol("k")
    f = routh_table([1, 2, 1, k]).evaluator()
    stable, _ = f(np.array([[0.5], [1.5], [2.5]]))
    assert stable.ravel().tolist() == [True, True, False]  # s^3+2s^2+s+k: 0 < k < 2


@pytest.mark.parametrize("poly, s_arg, err, match", [
    ([5], None, ParameterError, r"poly must have degree >= 1, got 0"),
    ([0, 0, 3], None, ParameterError, r"poly must have degree >= 1"),
    (sp.Symbol("x") ** 2 + 1, None, ParameterError, r"s must be given"),
    (sp.sin(s) + 1, s, ParseError, r"poly must be a polynomial in s"),
    (["1", "2", "@@"], None, ParseError, r"coefficient must be a number or a sympy expression"),
])
def test_bad_input(poly, s_arg, err, match):
    with pytest.raises(err, match=match):
        routh_table(poly, s_arg)


def test_bad_evaluator_and_verdict_requests():
    k = sp.Symbol("k")
    r = routh_table([1, 2, 1, k])
    with pytest.raises(ParameterError, match=r"symbols must include every free symbol"):
        r.evaluator([])
    with pytest.raises(ParameterError, match=r"evaluator takes 1 arrays"):
        r.evaluator()(1.0, 2.0)
    with pytest.raises(ParameterError, match=r"numeric coefficients for a verdict"):
        r.hurwitz


@pytest.mark.parametrize("coeffs, hurwitz", [([-1, -2, -3, -4], True), ([-1, -2, -3, -7], False), ([-2, 1, -3], False)])
def test_negative_leading_coefficient(coeffs, hurwitz):
    r = routh_table(coeffs)
    assert r.hurwitz is hurwitz
    assert r.hurwitz is (rhp_roots(coeffs)[0] == 0)


def test_expression_input_and_as_dict():
    k = sp.Symbol("k", positive=True)
    r = routh_table(s ** 3 + 2 * s ** 2 + s + k, s)
    d = r.as_dict()
    assert d["rows"] == ["s^3", "s^2", "s^1", "s^0"]
    assert sp.sympify(d["first_column"][2], locals={"k": k}) == 1 - k / 2  # (2*1 - 1*k)/2

"""FO stability: Matignon (exact base order) and the argument principle, against closed forms,
numpy roots of the w-polynomial computed here, Routh-Hurwitz, and each other."""
import math
from fractions import Fraction as F

import mpmath as mp
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from foanalysis.errors import ParameterError, ParseError
from foanalysis.systems.fopoly import FOPoly
from foanalysis.systems.stability import argument_principle_test, fo_stability, matignon_test


def _unstable_count_s_alpha_plus_1(alpha):
    """Zeros of s^alpha + 1 on the principal sheet: s = exp(j (2k+1) pi / alpha), |arg| < pi."""
    count = 0
    for k in range(-int(alpha) - 2, int(alpha) + 2):
        arg = (2 * k + 1) * math.pi / alpha
        if -math.pi < arg <= math.pi and abs(arg) <= math.pi / 2:
            count += 1
    return count


@pytest.mark.parametrize("alpha", ["0.3", "0.9", "1", "1.5", "1.9", "1.99", "2.01", "2.5", "3.3", "4.7"])
def test_s_alpha_plus_1_stable_iff_alpha_below_2(alpha):
    a = float(alpha)
    r = fo_stability(f"s^{alpha} + 1")
    assert r.stable is (a < 2)
    assert r.commensurate_order == F(alpha)
    n = _unstable_count_s_alpha_plus_1(a)
    assert r.matignon.n_unstable == n
    assert r.argument_principle.n_unstable == n
    assert r.agree


@pytest.mark.parametrize("a, b", [(1, 2), (0.5, 3), (-1, 2), (2, -0.3), (-1, -2), (1e-3, 4)])
def test_sqrt_factored_closed_form(a, b):
    # (s^0.5 + a)(s^0.5 + b) = s + (a+b) s^0.5 + ab; roots w = -a, -b in w = s^0.5.  A root
    # w = -a is on the principal sheet (|arg w| < pi/2) iff a < 0, and then s = a^2 > 0.
    r = fo_stability(FOPoly.from_terms([(1, 1.0), (F(1, 2), a + b), (0, a * b)]))
    assert r.commensurate_order == F(1, 2)
    expected_s = sorted(x * x for x in (a, b) if x < 0)
    assert r.stable is (not expected_s)
    got = sorted(z[0] for z in r.matignon.roots_s)
    assert np.allclose(got, expected_s, rtol=1e-9)
    assert all(abs(z[1]) < 1e-9 for z in r.matignon.roots_s)
    assert r.argument_principle.n_unstable == len(expected_s)


@pytest.mark.parametrize("text", ["0.8s^2.2 + 0.5s^0.9 + 1", "1*s^1.3 + 44 s + 8000", "s^2.5 + 1",
                                  "0.8 s^1.798 + 44 s + 8000", "s - 3s^0.5 + 2"])
def test_reported_zeros_are_zeros_by_mpmath(text):
    # every zero reported on the principal sheet makes P vanish, evaluated independently at
    # 30 digits with mpmath's principal-branch power
    from foanalysis.systems.fopoly import parse_fo_poly

    p = parse_fo_poly(text)
    r = fo_stability(p)
    assert r.matignon.roots_s, "expected zeros on the principal sheet"
    with mp.workdps(30):
        for re_, im_ in r.matignon.roots_s:
            z = mp.mpc(re_, im_)
            val = sum(mp.mpf(c) * z ** (mp.mpf(o.numerator) / o.denominator) for o, c in p.terms)
            scale = sum(abs(c) * abs(z) ** float(o) for o, c in p.terms)
            assert abs(val) <= 1e-9 * scale
            # and the verdict follows from the zeros' real parts
            if re_ >= 0:
                assert not r.stable


def test_origin_and_axis_zeros_are_not_stable():
    # s (s + 3): one zero at s = 0 (counted as unstable by both methods) and one at -3
    r = fo_stability("s^2 + 3 s")
    assert not r.stable and r.argument_principle.zero_at_origin
    assert r.argument_principle.n_unstable == 1 and r.argument_principle.stable is False
    assert r.matignon.n_unstable == 1 and r.agree
    # s^0.5 (s^1.2 + 2): the zero at the branch point and the two zeros of s^1.2 = -2, which lie
    # at |arg s| = pi/1.2 > pi/2 (stable): one unstable zero for the argument principle (Matignon
    # counts the branch point once per power of w = s^0.1 in s^0.5 = w^5)
    r = fo_stability("s^1.7 + 2 s^0.5")
    assert r.argument_principle.n_unstable == 1 and r.argument_principle.stable is False
    assert r.matignon.n_unstable == 5 and not r.stable and r.agree
    r = fo_stability("s^2 + 1")  # zeros at +-j
    assert not r.stable and r.matignon.marginal and r.argument_principle.on_axis
    r = fo_stability("s^1.5")  # only the branch point
    assert not r.stable and not r.argument_principle.stable and r.argument_principle.n_unstable == 1


def test_constant_is_stable_without_order():
    r = fo_stability("5")
    assert r.stable and r.as_dict()["commensurate_order"] is None


def test_matignon_roots_in_w_and_angles():
    # s^1.5 + 1 = w^3 + 1 with w = s^0.5 (test order 3/4 after splitting q = 3/2 by m = 2:
    # w = s^(3/4), w^2 + 1): roots +-j, |arg| = pi/2 against 3 pi / 8.
    m = matignon_test("s^1.5 + 1")
    assert m.test_order == "3/4" and m.degree_w == 2
    assert math.isclose(m.threshold_rad, 3 * math.pi / 8)
    assert np.allclose(sorted(m.abs_arg_rad), [math.pi / 2] * 2)
    assert m.stable and m.min_margin_rad > 0


def _routh_stable(c):
    """Routh-Hurwitz on an ordinary polynomial (highest power first), strict: no zero pivots."""
    c = [float(x) for x in c]
    if c[0] < 0:
        c = [-x for x in c]
    rows = [c[0::2], c[1::2]]
    n = len(c) - 1
    for _ in range(n - 1):
        a, b = rows[-2], rows[-1] + [0.0] * (len(rows[-2]) - len(rows[-1]))
        if b[0] == 0:
            return False
        new = [(b[0] * a[i + 1] - a[0] * b[i + 1]) / b[0] for i in range(len(a) - 1)] or [0.0]
        rows.append(new)
    return all(r[0] > 0 for r in rows[: n + 1])


@settings(max_examples=80, deadline=None)
@given(st.lists(st.integers(-9, 9), min_size=2, max_size=7).filter(lambda c: c[0] != 0 and c[-1] != 0))
def test_integer_orders_against_numpy_roots_and_routh(coefs):
    roots = np.roots(coefs)
    assume(np.min(np.abs(roots.real)) > 1e-6)
    expected = bool(np.all(roots.real < 0))
    assert _routh_stable(coefs) is expected
    n = len(coefs) - 1
    text = " + ".join(f"({c})" for c in coefs)  # not the syntax: build terms instead
    del text
    poly = FOPoly.from_terms([(n - i, float(c)) for i, c in enumerate(coefs)])
    r = fo_stability(poly)
    assert r.stable is expected
    assert r.argument_principle.stable is expected
    assert r.matignon.n_unstable == int(np.sum(roots.real > 0))


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 10), st.lists(st.floats(-5, 5).filter(lambda x: abs(x) > 0.05), min_size=2, max_size=7))
def test_both_methods_agree_on_random_commensurate(den, coefs):
    # Orders k/den; the oracle is numpy.roots of the w-polynomial built here, with Matignon's
    # sector condition applied here.
    n = len(coefs) - 1
    q = F(1, den)
    qt = q / math.ceil(q) if q > 1 else q
    w_roots = np.roots(coefs)
    ang = np.abs(np.angle(w_roots))
    assume(np.min(np.abs(ang - float(qt) * math.pi / 2)) > 1e-4)
    assume(np.min(np.abs(w_roots)) > 1e-6)
    n_unstable = int(np.sum(ang < float(qt) * math.pi / 2))
    poly = FOPoly.from_terms([((n - i) * q, c) for i, c in enumerate(coefs)])
    r = fo_stability(poly)
    assume(r.commensurate_order == q)  # an all-even pattern would have a coarser base order
    assert r.matignon.n_unstable == n_unstable
    assert r.argument_principle.n_unstable == n_unstable
    assert r.stable is (n_unstable == 0) and r.agree


def test_paper_characteristic_polynomials():
    # m_d s^alpha + b_d s + k_e of eq. 6 (rho = 0), Sec. 4.1 values, alpha = 1.3 and 1.798
    for alpha, q in (("1.3", F(1, 10)), ("1.798", F(1, 500))):
        r = fo_stability(f"1*s^{alpha} + 44 s + 8000")
        assert r.commensurate_order == q and r.stable and r.agree


def test_fine_base_order_both_methods():
    # q = 1/1000 -> degree 1001 in w; the argument principle does not depend on the degree
    r = fo_stability("s^1.001 - 0.3 s^0.5 + 1")
    assert r.commensurate_order == F(1, 1000) and r.matignon.degree_w == 1001
    assert r.agree
    # a nearby coarse polynomial has the same verdict (continuity of the zeros in the order)
    assert fo_stability("s - 0.3 s^0.5 + 1").stable is r.stable


def test_fine_base_order_paper_like():
    # q = 1/1000, degree 2200 in w (sparse path); s^2.2 is beyond alpha = 2 but the
    # s^0.901 term is not enough: two zeros in the right half-plane by both methods
    r = fo_stability("0.8 s^2.2 - 0.5s^0.901 + s^0.001 + 1")
    # (issue 28: the auto solver finds only the roots on the principal sheet; Aberth is its fallback)
    assert r.matignon.degree_w == 2200 and "principal sheet" in r.matignon.root_solver
    assert r.matignon.n_unstable == r.argument_principle.n_unstable == 2


@settings(max_examples=20, deadline=None)
@given(st.integers(40, 200), st.integers(1, 39), st.floats(-3, 3).filter(lambda x: abs(x) > 0.1),
       st.floats(0.1, 5) | st.floats(-5, -0.1))
def test_aberth_against_companion_eigenvalues(n, m, b, c):
    # sparse w^n + b w^m + c: the same roots from both solvers (matched by nearest neighbour);
    # degrees kept small so that the O(n^3) dense oracle stays cheap
    poly = FOPoly.from_terms([(F(n, 1000), 1.0), (F(m, 1000), b), (0, c)])
    assume(poly.commensurate_order() == F(1, 1000))
    dense = matignon_test(poly, solver="dense")
    sparse = matignon_test(poly, solver="aberth")
    if not sparse.applicable:
        # a rare draw (seen once, under mutmut's instrumented run) where Aberth does not converge:
        # the test must then say so instead of answering; the dense oracle still decides
        assert sparse.note == "Aberth iteration did not converge"
        return
    assert sparse.root_solver.startswith("Aberth") and dense.root_solver.startswith("companion")
    assert dense.n_unstable == sparse.n_unstable
    assert dense.stable == sparse.stable
    # compare in w (s = w^1000 can exceed the float range)
    a = np.array([complex(*z) for z in dense.roots_w])
    b_ = np.array([complex(*z) for z in sparse.roots_w])
    assert a.size == b_.size
    if a.size:
        dist = np.abs(a[:, None] - b_[None, :]).min(axis=1)
        assert np.all(dist <= 1e-8 * np.maximum(1.0, np.abs(a)))


def test_unknown_solver():
    with pytest.raises(ParameterError, match="solver must be one of"):
        matignon_test("s + 1", solver="magic")


def test_degree_limit_falls_back_to_argument_principle():
    r = fo_stability("s^1.001 - 0.3 s^0.5 + 1", max_degree=100)
    assert r.method == "argument-principle" and not r.matignon.applicable and r.agree is None


@pytest.mark.parametrize("alpha", [math.sqrt(2), math.e, math.pi / 2, 2 * math.pi / 3 + 1])
def test_float_order_single_term(alpha):
    # A float order is taken by its decimal text; with a single non-constant term the base
    # order is that order itself.  Oracle: the closed-form zero count of s^alpha + 1.
    r = fo_stability([(alpha, 1.0), (0, 1.0)])
    n = _unstable_count_s_alpha_plus_1(alpha)
    assert r.matignon.n_unstable == n == r.argument_principle.n_unstable
    assert r.stable is (alpha < 2)


@pytest.mark.parametrize("a, b, c, a2, b2", [
    (math.sqrt(2), 1 / math.e, 0.5, "1.41", "0.37"),
    (math.e, 1 / math.pi, 0.1, "2.72", "0.32"),
    (math.pi / 2, math.sqrt(0.5), -0.4, "1.57", "0.71"),
])
def test_non_commensurate_against_nearby_commensurate(a, b, c, a2, b2):
    # Irrational orders (their 17-digit text makes q ~ 1e-16: degree ~1e16, Matignon not
    # attempted) against orders rounded to 0.01 (Matignon, degree ~ 300): the zeros move
    # continuously with the orders, so the counts must match (margins checked to be large).
    r1 = fo_stability([(a, 1.0), (b, c), (0, 1.0)])
    assert r1.method == "argument-principle" and r1.matignon.applicable is False
    r2 = fo_stability(FOPoly.from_terms([(a2, 1.0), (b2, c), (0, 1.0)]))
    assert r2.method == "matignon" and abs(r2.matignon.min_margin_rad) > 1e-3
    assert r1.argument_principle.n_unstable == r2.matignon.n_unstable
    assert r1.stable is r2.stable


def test_as_dict_keys_and_json():
    import json

    d = fo_stability("0.8s^2.2 + 0.5s^0.9 + 1").as_dict()
    assert d["commensurate_order"] == 0.1 and d["commensurate_order_exact"] == "1/10"
    assert d["method"] == "matignon" and isinstance(d["stable"], bool)
    assert d["matignon"]["degree_w"] == 22
    assert len(d["roots_w"]) == 22 and len(d["abs_arg_rad"]) == 22
    assert math.isclose(d["threshold_rad"], 0.1 * math.pi / 2)
    assert min(d["abs_arg_rad"]) > d["threshold_rad"]  # Matignon's condition, re-checked here
    assert d["second_method"] == "argument-principle" and d["second_method_stable"] is True
    assert d["argument_principle"]["stable"] == d["stable"]
    json.dumps(d, allow_nan=False)


def test_parse_error_propagates():
    with pytest.raises(ParseError, match="position 3"):
        fo_stability("s^^2")


def test_dict_access_of_the_results_is_deprecated_but_works():
    # the dicts matignon_test / argument_principle_test returned before: same keys and values
    r = fo_stability("s^2 + 3 s")
    for res in (r.matignon, r.argument_principle, matignon_test("s^2 + 3 s"), argument_principle_test("s^2 + 3 s")):
        with pytest.warns(DeprecationWarning, match=r"result\['n_unstable'\] is deprecated; use result.n_unstable"):
            assert res["n_unstable"] == res.n_unstable == 1
        with pytest.warns(DeprecationWarning):
            assert res.get("stable") is False and res.get("nope", 3) == 3
        with pytest.warns(DeprecationWarning):
            assert "zero_at_origin" in res or "marginal" in res
        with pytest.raises(KeyError), pytest.warns(DeprecationWarning):
            res["nope"]
    assert list(r.argument_principle.as_dict()) == ["stable", "n_unstable", "zero_at_origin", "on_axis",
                                                     "winding_count", "omega_range", "omega_range_is", "n_points"]
    # a monomial scans nothing: no range, so no unit of the range
    assert "omega_range_is" not in argument_principle_test("s^1.5").as_dict()
    # a constant keeps its short list of keys; a test not attempted lists why and no verdict
    assert list(matignon_test("5").as_dict()) == ["applicable", "stable", "base_order", "degree_w", "n_unstable",
                                                  "marginal", "roots_w", "abs_arg_rad", "roots_s", "note"]
    skipped = matignon_test("s^1.3 + s^0.1 + 1", max_degree=5).as_dict()
    assert skipped["applicable"] is False and "not attempted" in skipped["note"] and "stable" not in skipped

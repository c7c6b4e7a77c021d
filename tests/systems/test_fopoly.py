"""FO pseudo-polynomial syntax: exact orders, positions in errors, evaluation on the principal branch."""
import math
from fractions import Fraction as F

import mpmath as mp
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from foanalysis.errors import ParameterError, ParseError
from foanalysis.systems.fopoly import FOPoly, exact_order, fraction_gcd, parse_fo_poly


# (text, expected terms by descending order) -- written by hand from the syntax rules
PARSE_TABLE = [
    ("2s^1.5", [(F(3, 2), 2.0)]),
    ("0.8*s^2.2 - 0.5 s^0.9 + 1", [(F(11, 5), 0.8), (F(9, 10), -0.5), (F(0), 1.0)]),
    ("s", [(F(1), 1.0)]),
    ("-s", [(F(1), -1.0)]),
    ("  s^2 +2s+1 ", [(F(2), 1.0), (F(1), 2.0), (F(0), 1.0)]),
    ("-s^2 + 3", [(F(2), -1.0), (F(0), 3.0)]),
    ("1e3 s^(1.25)", [(F(5, 4), 1000.0)]),
    ("s**0.5 + s^0.5", [(F(1, 2), 2.0)]),
    ("0.8*s^1.798 + 44 s + 8000", [(F(899, 500), 0.8), (F(1), 44.0), (F(0), 8000.0)]),
    ("3 + s^.5", [(F(1, 2), 1.0), (F(0), 3.0)]),
    ("2.5e-1*s^1e-3", [(F(1, 1000), 0.25)]),
    ("s^0", [(F(0), 1.0)]),
    ("s - s^1.0 + 4", [(F(0), 4.0)]),
    ("5", [(F(0), 5.0)]),
    ("s^(1/3) + 2", [(F(1, 3), 1.0), (F(0), 2.0)]),
    ("s^(2.5/5)", [(F(1, 2), 1.0)]),
]


@pytest.mark.parametrize("text, terms", PARSE_TABLE)
def test_parse_table(text, terms):
    p = parse_fo_poly(text)
    assert list(p.terms) == terms
    assert all(isinstance(o, F) for o in p.orders)


def test_decimal_orders_are_exact_not_float_truncated():
    p = parse_fo_poly("s^1.798 + s^0.1 + 1")
    assert p.orders[0] == F(899, 500)
    assert p.orders[1] == F(1, 10)  # float(0.1) would give 3602879701896397/36028797018963968
    assert p.commensurate_order() == F(1, 500)


# (text, position of the problem as printed, 1-based)
BAD_TABLE = [
    ("", "position 1"),
    ("2x", "position 2"),
    ("s^", "position 3"),
    ("s^-1", "position 3"),
    ("3 4", "position 3"),
    ("- -1", "position 3"),
    ("2*", "position 3"),
    ("1.2.3", "position 4"),
    ("s^2 + + 1", "position 7"),
    ("s^(2", "position 5"),
    ("s^(1/0)", "position 6"),
    ("s^(1/)", "position 6"),
    ("s^2 s", "position 5"),
    ("inf s", "position 1"),
    ("nan", "position 1"),
    # the system grammar outside the pseudo-polynomial rule
    ("exp(-s) + 1", "position 1"),
    ("1/(s + 1)", "position 2"),
    ("(s + 1)", "position 1"),
    ("s^(-1)", "position 4"),
]


@pytest.mark.parametrize("text, where", BAD_TABLE)
def test_bad_text_gives_position(text, where):
    with pytest.raises(ParseError, match=where):
        parse_fo_poly(text)


@pytest.mark.parametrize("text, match", [
    ("1e999 s", "not finite"),
    ("s^1e9", "above the limit"),
    ("0", "identically zero"),
    ("s - s", "identically zero"),
])
def test_bad_values(text, match):
    with pytest.raises(ParseError, match=match):
        parse_fo_poly(text)


def test_non_string_rejected():
    with pytest.raises(ParseError, match="must be a string"):
        parse_fo_poly(3.0)


@pytest.mark.parametrize("value, match", [
    (float("nan"), "finite"), (float("inf"), "finite"), (-0.5, r"\[0, 1000\]"),
    ("abc", "finite real"), (True, "real number"),
])
def test_exact_order_rejects(value, match):
    with pytest.raises(ParameterError, match=match):
        exact_order(value)


@pytest.mark.parametrize("value, expected", [
    (1.798, F(899, 500)), (0.1, F(1, 10)), ("2.2", F(11, 5)), (F(1, 3), F(1, 3)), (2, F(2)),
])
def test_exact_order_from_decimal_text(value, expected):
    assert exact_order(value) == expected


def test_terms_api_validates_coefficients():
    with pytest.raises(ParameterError, match="finite"):
        FOPoly.from_terms([(1, float("nan"))])
    with pytest.raises(ParameterError, match="real number"):
        FOPoly.from_terms([(1, "a")])


@pytest.mark.parametrize("text, q", [
    ("0.8s^2.2 + 0.5s^0.9 + 1", F(1, 10)),
    ("s^1.798 + 44 s + 8000", F(1, 500)),
    ("s^2 + 1", F(2)),
    ("s^1.5 + s^0.75", F(3, 4)),
    ("s^0.001 + 1", F(1, 1000)),
    ("7", F(0)),
])
def test_commensurate_order_table(text, q):
    assert parse_fo_poly(text).commensurate_order() == q


_order_text = st.builds(lambda i, d, k: f"{i}.{str(d).zfill(k)}" if k else str(i),
                        st.integers(0, 3), st.integers(0, 999), st.integers(0, 3))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(_order_text, st.floats(0.01, 100) | st.floats(-100, -0.01)),
                min_size=1, max_size=5, unique_by=lambda t: F(t[0])))
def test_roundtrip_random_text(terms):
    # Oracle: the stdlib Fraction of each decimal text, and the coefficients as written.
    text = " ".join(f"{'-' if c < 0 else '+'} {abs(c)!r}*s^{o}" for o, c in terms)
    p = parse_fo_poly(text)
    expected = sorted(((F(o), c) for o, c in terms), reverse=True)
    assert list(p.terms) == expected
    assert parse_fo_poly(str(p)) == p


@settings(max_examples=60, deadline=None)
@given(st.lists(st.fractions(min_value=0, max_value=5, max_denominator=50), min_size=1, max_size=5))
def test_gcd_against_sympy(values):
    import sympy

    expected = F(0)
    g = sympy.Integer(0)
    for v in values:
        g = sympy.gcd(g, sympy.Rational(v.numerator, v.denominator))
    expected = F(int(g.p), int(g.q))
    assert fraction_gcd(values) == expected
    if expected:
        assert all((v / expected).denominator == 1 for v in values)


@pytest.mark.parametrize("s", [0.3 + 0.4j, -2 + 0.1j, -2 - 0.1j, 1j, -1j * 5, 3.0, -1.5 + 0j])
def test_evaluation_principal_branch_against_mpmath(s):
    p = parse_fo_poly("0.8*s^2.2 - 0.5 s^0.9 + 1 + 3 s^0.333")
    mp.mp.dps = 30
    z = mp.mpc(s.real, s.imag)
    # mpmath's power is the principal branch: exp(a log z), arg in (-pi, pi]
    ref = 0.8 * z ** mp.mpf("2.2") - 0.5 * z ** mp.mpf("0.9") + 1 + 3 * z ** mp.mpf("0.333")
    got = complex(p(s))
    assert abs(got - complex(ref)) <= 1e-12 * max(1.0, abs(complex(ref)))


def test_evaluation_vectorised_and_at_zero():
    import numpy as np

    p = parse_fo_poly("s^0.5 + 2")
    vals = p(np.array([0.0, 4.0, -4.0 + 0j]))
    assert vals.shape == (3,)
    assert vals[0] == 2.0
    assert abs(vals[1] - 4.0) < 1e-14
    assert abs(vals[2] - (2 + 2j)) < 1e-14  # (-4)^0.5 = 2j on the principal branch


def test_as_dict_exact_orders():
    d = parse_fo_poly("0.8*s^1.798 + 1").as_dict()
    assert d["orders_exact"] == ["899/500", "0"]
    assert d["orders"] == [1.798, 0.0]
    assert d["coefficients"] == [0.8, 1.0]
    assert d["text"] == "0.8 s^1.798 + 1"


def test_str_of_non_terminating_order():
    p = FOPoly.from_terms([(F(1, 3), 1.0), (0, -2.0)])
    assert str(p) == "s^(1/3) - 2"
    assert parse_fo_poly(str(p)) == p
    assert math.isclose(float(p.orders[0]), 1 / 3)


# --- one type, one grammar ------------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(_order_text, st.floats(0.01, 100) | st.floats(-100, -0.01)),
                min_size=1, max_size=5, unique_by=lambda t: F(t[0])))
def test_pseudo_polynomial_is_the_system_grammar_restricted(terms):
    # Oracle: the general grammar of foanalysis.systems.parse reads the same text as a system
    # whose numerator is the polynomial and whose denominator is 1, so the two parsers cannot
    # drift apart.
    from foanalysis.systems.parse import parse_system

    text = " ".join(f"{'-' if c < 0 else '+'} {abs(c)!r}*s^{o}" for o, c in terms)
    p = parse_fo_poly(text)
    g = parse_system(text)
    assert g.den.terms == ((0, 0, 1.0),)
    assert [(a, c) for a, L, c in g.num.terms if L == 0] == list(p.terms)
    assert p.quasi.pseudo_terms() == p.terms


def test_evaluation_at_zero_keeps_the_constant_term():
    # closed form: P(0) is the constant coefficient (0^0 = 1, 0^a = 0 for a > 0), for the view
    # and the quasi-polynomial it is built on, with and without a delayed constant
    from foanalysis.systems.quasipoly import QuasiPoly

    assert parse_fo_poly("s^0.5 - 3").quasi(0.0) == -3.0
    assert QuasiPoly.from_terms([(0, 0, -3.0), (0, 1, 5.0), (F(1, 2), 0, 1.0)])(0.0) == 2.0


def test_pseudo_terms_refuses_what_is_not_a_pseudo_polynomial():
    from foanalysis.systems.quasipoly import QuasiPoly

    with pytest.raises(ParameterError, match="delayed terms"):
        QuasiPoly.from_terms([(1, 0.5, 1.0)]).pseudo_terms()
    with pytest.raises(ParameterError, match=r"order must be in \[0, 1000\], got -0.5"):
        QuasiPoly.from_terms([(-0.5, 1.0), (0, 1.0)]).pseudo_terms()
    with pytest.raises(ParameterError, match="identically zero"):
        QuasiPoly.from_terms([]).pseudo_terms()

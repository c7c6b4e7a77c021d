"""Issue 29: the FO polynomial grammar's ``**`` power (the same order as ``^``).

Oracles: the orders as written, by hand, and the closed form of the polynomial at s = j w.
"""
from fractions import Fraction

import numpy as np
import pytest

from foanalysis.systems import fotf
from foanalysis.systems.fopoly import parse_fo_poly
from foanalysis.systems.parse import ParseError, parse_monomials


@pytest.mark.parametrize("text, terms", [
    ("s**2", [(Fraction(2), 1.0)]),
    ("s**12", [(Fraction(12), 1.0)]),
    ("2s**1.5 + 3*s**2 - s**(1/3) + 4", [(Fraction(3, 2), 2.0), (Fraction(2), 3.0), (Fraction(1, 3), -1.0),
                                        (Fraction(0), 4.0)]),
    ("0.8*s**1.798 + 44 s + 8000", [(Fraction(899, 500), 0.8), (Fraction(1), 44.0), (Fraction(0), 8000.0)]),
])
def test_double_star_power_reads_the_whole_order(text, terms):
    assert parse_monomials(text) == terms
    assert parse_monomials(text.replace("**", "^")) == terms


def test_double_star_polynomial_at_j_omega_is_the_closed_form():
    s = 1j * np.array([0.5, 2.0, 7.0])
    p = parse_fo_poly("s**2.5 + 3*s**0.5 + 1")
    assert p.orders == (Fraction(5, 2), Fraction(1, 2), Fraction(0))
    value = sum(c * s ** float(o) for o, c in zip(p.orders, p.coefficients))
    np.testing.assert_allclose(value, s**2.5 + 3 * s**0.5 + 1, rtol=1e-13)
    # the transfer-function grammar reads the same polynomial
    g = fotf("1/(s**2.5 + 3*s**0.5 + 1)")
    np.testing.assert_allclose(g.freqresp(s.imag), 1 / (s**2.5 + 3 * s**0.5 + 1), rtol=1e-13)


@pytest.mark.parametrize("text, msg", [
    ("*s^2 + 1", "expected a coefficient before '*' at position 1, found '*'"),
    ("2*3", "expected 's' after '*' at position 3, found '3'"),
    ("2*", "expected 's' after '*' at position 3, found end of input"),
    ("1 + x", "expected a number or 's' at position 5, found 'x'"),
    ("s**", "expected an order (a non-negative decimal number) at position 4, found end of input"),
    ("s^", "expected an order (a non-negative decimal number) at position 3, found end of input"),
    ("s**-1", "expected a non-negative order at position 4, found '-'"),
])
def test_monomial_errors_name_what_was_expected_and_where(text, msg):
    # positions are 1-based, counted by hand: the first character the grammar cannot take
    with pytest.raises(ParseError) as e:
        parse_monomials(text)
    assert str(e.value) == f"cannot parse FO polynomial {text!r}: {msg}"

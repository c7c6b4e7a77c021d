"""Issue 29: oracle tests for the systems mutants of the 2026-12-24 mutation run (the parser's
feedback(...) and its messages, the roots' refusal of quasi-polynomials)."""
import numpy as np
import pytest

import foanalysis as fa
from foanalysis.errors import ParameterError, ParseError


@pytest.mark.parametrize("text, closed", [
    ("feedback(1/s, 1)", "1/(s+1)"),                  # G/(1+G) with G = 1/s
    ("feedback(2/(s^0.5+1), 3)", "2/(s^0.5+7)"),      # G/(1+GH) = 2/(s^0.5 + 1 + 6)
    ("feedback(1/s)", "1/(s+1)"),                     # unit feedback by default
])
def test_feedback_in_the_grammar_is_the_closed_loop(text, closed):
    """``feedback(G, H)`` in a system string is ``G / (1 + G H)``: the closed form worked by hand."""
    w = np.logspace(-2, 2, 13)
    np.testing.assert_allclose(fa.fotf(text).freqresp(w), fa.fotf(closed).freqresp(w), rtol=1e-12)


def test_missing_parenthesis_of_an_exponent_names_it():
    with pytest.raises(ParseError, match=r"expected '\)' at position 7, found end of input"):
        fa.fotf("s^(0.5")


def test_poles_and_zeros_of_a_quasi_polynomial_are_refused_by_their_name():
    """A delay in the denominator: infinitely many poles, refused as *poles*; in the numerator as *zeros*."""
    with pytest.raises(ParameterError, match=r"^poles of .* are not supported: the den carries delays"):
        fa.fotf("1/(s+1-0.5*exp(-s))").poles()
    with pytest.raises(ParameterError, match=r"^zeros of .* are not supported: the num carries delays"):
        fa.fotf("(s+1-0.5*exp(-s))/(s+2)^2").zeros()

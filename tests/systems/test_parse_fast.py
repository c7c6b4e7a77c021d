"""The parser's linear fast path (issue 28: 10^4 terms) gives the full grammar's FOTF, bit for bit."""
import random

import pytest

from foanalysis.systems.parse import _fast_polynomial, _Parser, parse_system

COEFS = ["", "2*", "0.5", "3.25 *", "1e-3", "-1", "7e2"]
ORDERS = ["0", "0.5", "1", "1.25", "2", "3.7", "0.001"]
FORMS = ["{n}/({d})", "({n})/({d})", "{n}", "-{n}/({d})", " ( {n} ) / ( {d} ) "]


def _full(text):
    p = _Parser(text)
    g = p.expr()
    assert p.peek() == ""
    return g


def _poly(rng, k):
    return " + ".join(f"{rng.choice(COEFS)}s^{rng.choice(ORDERS)}" if rng.random() < 0.8
                      else rng.choice(["1", "4", "0.2", "0"]) for _ in range(k))


def test_fast_path_equals_the_full_grammar_on_random_sums_and_ratios():
    rng = random.Random(28)
    used = 0
    for _ in range(400):
        text = rng.choice(FORMS).format(n=_poly(rng, rng.randint(1, 6)), d=_poly(rng, rng.randint(1, 6)))
        fast = _fast_polynomial(text)
        if fast is None:
            continue
        used += 1
        full = _full(text)
        assert (fast._num, fast._den) == (full._num, full._den), text
    assert used > 50  # the path is taken, not skipped


@pytest.mark.parametrize("text", ["1 + 2s^0.5/(s + 1)", "s^0.5 - 1/(s^2 + 1)", "2/(s + 1) + 1"])
def test_a_sum_beside_a_ratio_keeps_the_precedence_of_the_grammar(text):
    # a + b/(d) is a + (b/(d)): the fast path must not read it as (a + b)/(d)
    fast = _fast_polynomial(text)
    full = _full(text)
    assert fast is None or (fast._num, fast._den) == (full._num, full._den)
    assert (parse_system(text)._num, parse_system(text)._den) == (full._num, full._den)


def test_long_ratio_is_read_by_the_fast_path():
    terms = " + ".join(f"{k + 1}*s^{k * 0.01:.2f}" for k in range(400))
    text = f"1/({terms})"
    fast = _fast_polynomial(text)
    assert fast is not None
    full = _full(text)
    assert (fast._num, fast._den) == (full._num, full._den)
    assert len(parse_system(text)._den.terms) == 400

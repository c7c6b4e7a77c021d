"""The one string grammar of FO systems: ``"2*exp(-0.3s)/(1.5s^0.8 + 1)"``, ``"1 + 2s^-0.5"``.

Grammar (spaces anywhere between tokens)::

    expr     := ['+'|'-'] term (('+'|'-') term)*
    term     := power (('*'|'/') power | power)*      a factor written next to another multiplies
    power    := atom [('^'|'**') exponent]
    atom     := number | 's' | '(' expr ')' | 'exp' '(' '-' delay ')' | 'feedback' '(' expr [',' expr] ')'
    exponent := ['+'|'-'] number | ['+'|'-'] '(' ['+'|'-'] number ['/' number] ')'   (one sign in all)
    delay    := L ['*'] 's' | 's' ['*' L]   L := number | '(' number '/' number ')'   (exp(-L s), L >= 0)

* ``number`` is a decimal of ASCII digits with an optional exponent (``2``, ``.5``, ``1e-3``); numbers that
  overflow or underflow to 0 are errors, not silently changed values.
* Orders are EXACT (``s^2.2`` is ``s^(11/5)``, ``s^(1/3)`` a ratio), so the commensurate order is
  an exact gcd.  A negative order is a division (``2s^-0.5 = 2/s^0.5``).
* Only ``s`` (or a monomial ``c s^a`` with ``c > 0``) takes a fractional power; any system takes
  an integer power (``(s + 1)^2``, ``(s^0.5 + 1)^-1``).
* ``exp(-L s)`` is a delay of ``L >= 0`` seconds; ``exp(+L s)`` is a prediction and refused.
* ``feedback(G)`` is the unity negative-feedback loop ``G / (1 + G)``, ``feedback(G, H)`` the loop
  ``G / (1 + G H)`` (:func:`foanalysis.systems.fotf.feedback`): a loop closed around a dead time,
  ``"feedback((1.2 + 0.8s^-0.9 + 0.3s^0.7) * exp(-0.5s)/(2s+1))"``, is one system string.

FO pseudo-polynomials (:func:`foanalysis.systems.fopoly.parse_fo_poly`) are the subset of this
grammar without division, parentheses or delays, each term a monomial of non-negative order::

    poly     := ['+'|'-'] monomial (('+'|'-') monomial)*
    monomial := number | [number ['*']] 's' [('^'|'**') order]      order := exponent without a sign

read by the same scanner, so the two agree on numbers, orders and positions.

Errors raise :class:`~foanalysis.errors.ParseError` with the 1-based position of the offending
character; parentheses may nest :data:`MAX_DEPTH` (100) levels deep.  Parsing takes time linear in
the number of terms.
"""
import math
import re
from fractions import Fraction

from ..errors import ParameterError, ParseError

__all__ = ["parse_system", "parse_monomials", "GRAMMAR"]

GRAMMAR = (
    "numbers (2, .5, 1e-3), s, ^ or ** (orders exact: s^2.2, s^(1/3), s^-0.5 = 1/s^0.5), * and /, "
    "+ and -, parentheses, exp(-L s) for a delay of L s, feedback(G) or feedback(G, H) for the loop "
    "G/(1 + G H); a factor next to another multiplies "
    "(0.8s^2.2, 2exp(-0.3s)); e.g. \"2*exp(-0.3s)/(1.5s^0.8 + 1)\" or \"1 + 2s^-0.5\"")

# ASCII digits only: ``\d`` also matches Arabic-Indic, Devanagari, ... digits ("1/(s+\u0661)"),
# which the grammar does not list (issue 28)
_NUMBER = re.compile(r"(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")

# Parentheses (and feedback( ... )) nest at most this deep: deeper text is refused with a
# ParseError naming the position, never a RecursionError (each level costs a few Python frames).
MAX_DEPTH = 100


# Orders beyond this are not physical (and s^1000 overflows every float at |s| > 2).
MAX_ORDER = Fraction(1000)


def _shown(text, pos, width=60):
    """``repr`` of the text, or of an excerpt around ``pos`` when it is long (one readable line)."""
    if len(text) <= 200:
        return repr(text)
    lo, hi = max(0, pos - width), min(len(text), pos + width)
    return f"{'...' if lo else ''}{text[lo:hi]!r}{'...' if hi < len(text) else ''} ({len(text)} characters)"


class _Parser:
    def __init__(self, text, kind="system"):
        self.text = text
        self.pos = 0
        self.kind = kind  # what the error messages say is being parsed
        self.depth = 0

    # --- scanning ----------------------------------------------------------------------------
    def peek(self):
        while self.pos < len(self.text) and self.text[self.pos].isspace():
            self.pos += 1
        return self.text[self.pos] if self.pos < len(self.text) else ""

    def startswith(self, token):
        self.peek()
        return self.text.startswith(token, self.pos)

    def fail(self, what, at=None):
        if at is not None:
            self.pos = at
        self.peek()
        found = repr(self.text[self.pos]) if self.pos < len(self.text) else "end of input"
        raise ParseError(f"cannot parse {self.kind} {_shown(self.text, self.pos)}: expected {what} at position "
                         f"{self.pos + 1}, found {found}")

    def expect(self, token, what=None):
        if not self.startswith(token):
            self.fail(what or repr(token))
        self.pos += len(token)

    def number(self):
        """``(text, start)`` of a decimal number here, or None."""
        self.peek()
        m = _NUMBER.match(self.text, self.pos)
        if not m:
            return None
        self.pos = m.end()
        return m.group(0), m.start()

    def value(self, text, start):
        v = float(text)
        if not math.isfinite(v):
            raise ParseError(f"number {text} at position {start + 1} overflows (not finite)")
        if v == 0.0 and Fraction(text) != 0:
            raise ParseError(f"number {text} at position {start + 1} underflows to 0")
        return v

    # --- grammar -----------------------------------------------------------------------------
    def expr(self):
        sign = 1.0
        if self.peek() in ("+", "-") and self.peek():
            sign = -1.0 if self.peek() == "-" else 1.0
            self.pos += 1
        total = self.term() * sign
        # Terms over the same denominator are collected and summed once at the end (linear time;
        # adding them one by one re-merged the growing sum each time: 10^4 terms took minutes).
        # Only where the one-by-one sum keeps that denominator unchanged (it has a constant term
        # without delay, so no normalising shift), so the result is the same FOTF, bit for bit.
        pending = []
        while self.peek() in ("+", "-") and self.peek():
            op, at = self.peek(), self.pos
            self.pos += 1
            rhs = self.term()
            den = total._den
            if (not total.is_zero and not rhs.is_zero and rhs._den == den and min(den.orders) == 0
                    and min(den.delays) == 0):
                pending.extend(rhs._num.terms if op == "+" else (-rhs._num).terms)
                continue
            total = self._flush(total, pending, at)
            pending = []
            total = self.combine(at, (lambda a, b: a + b) if op == "+" else (lambda a, b: a - b), total, rhs)
        return self._flush(total, pending, self.pos)

    def _flush(self, total, pending, at):
        if not pending:
            return total
        from .fotf import FOTF
        from .quasipoly import QuasiPoly

        return self.combine(at, lambda a, b: FOTF.from_quasipolys(QuasiPoly.from_terms(a._num.terms + b), a._den),
                            total, tuple(pending))

    def _starts_factor(self):
        # juxtaposition multiplies s, '(' and exp( (``0.8s``, ``2exp(-s)``, ``(s+1)(s+2)``); two
        # numbers side by side ("3 4") are a typo, not a product
        c = self.peek()
        return c == "s" or c == "(" or self.startswith("exp") or self.startswith("feedback")

    def combine(self, at, op, a, b):
        """``a op b``, an arithmetic error reported at the operator's 1-based position."""
        try:
            return op(a, b)
        except ParameterError as exc:
            raise ParseError(f"cannot parse system {self.text!r} at position {at + 1}: {exc}") from None

    def term(self):
        value = self.power()
        while True:
            c = self.peek()
            at = self.pos
            if c == "*" and not self.startswith("**"):
                self.pos += 1
                value = self.combine(at, lambda a, b: a * b, value, self.power())
            elif c == "/":
                self.pos += 1
                rhs = self.power()
                if rhs.is_zero:
                    self.fail("a non-zero divisor after '/'", at=at + 1)
                value = self.combine(at, lambda a, b: a / b, value, rhs)
            elif c and c not in "+-)" and self._starts_factor():
                value = self.combine(at, lambda a, b: a * b, value, self.power())
            else:
                return value

    def power(self):
        start = self.pos
        base, is_symbol = self.atom()
        if not (self.startswith("**") or self.startswith("^")):
            return base
        self.pos += 2 if self.startswith("**") else 1
        at = self.pos
        order = self.exponent()
        if order.denominator != 1 and not is_symbol and not base.is_monomial:
            self.fail("an integer exponent (only s or a monomial c s^a, c > 0, takes a fractional "
                      "power)", at=at)
        try:
            return base ** order
        except ParameterError as exc:
            raise ParseError(f"cannot parse system {self.text!r} at position {start + 1}: {exc}") from None

    def exponent(self, signed=True):
        sign, outer = 1, False
        if signed and self.peek() in ("+", "-") and self.peek():  # s^-(1.0), as a study template makes
            sign, outer = (-1 if self.peek() == "-" else 1), True
            self.pos += 1
        paren = self.peek() == "("
        if paren:
            self.pos += 1
        if self.peek() in ("+", "-") and self.peek():
            if not signed:
                self.fail("a non-negative order")
            if outer or not paren:
                self.fail("an order (a decimal number)")  # one sign only: s^--1, s^-(-1) are typos
            sign = -1 if self.peek() == "-" else 1
            self.pos += 1
        got = self.number()
        if got is None:
            self.fail("an order (a decimal number)" if signed else "an order (a non-negative decimal number)")
        if signed:
            self.value(*got)  # an order that overflows or underflows is an error, not inf or 0
        # (a pseudo-polynomial's order is checked exactly: the limit above, the resolvable gap
        # MIN_ORDER_GAP when the polynomial is built, which also names s^1e-400)
        order = Fraction(got[0])
        if not signed and order > MAX_ORDER:
            raise ParseError(f"order {got[0]} at position {got[1] + 1} is above the limit {MAX_ORDER}")
        if paren:
            if self.peek() == "/":
                self.pos += 1
                den = self.number()
                if den is None or Fraction(den[0]) == 0:
                    self.fail("a non-zero denominator after '/'", at=None if den is None else den[1])
                order /= Fraction(den[0])
            self.expect(")", "')'")
        return sign * order

    def monomials(self):
        """``[(order, coefficient)]`` of a pseudo-polynomial (the ``poly`` rule of the module docstring)."""
        terms = []
        while True:
            c = self.peek()
            if c == "":
                if not terms:
                    self.fail("a term")
                return terms
            sign = 1.0
            if c in "+-":
                sign = -1.0 if c == "-" else 1.0
                self.pos += 1
            elif terms:
                self.fail("'+' or '-' between terms")
            terms.append(self.monomial(sign))

    def monomial(self, sign):
        got = self.number()
        coef = 1.0 if got is None else self.value(*got)
        if self.peek() == "*" and not self.startswith("**"):
            if got is None:
                self.fail("a coefficient before '*'")
            self.pos += 1
            if self.peek() != "s":
                self.fail("'s' after '*'")
        if self.peek() == "s":
            self.pos += 1
            order = Fraction(1)
            if self.startswith("**") or self.startswith("^"):
                self.pos += 2 if self.startswith("**") else 1
                order = self.exponent(signed=False)
        elif got is None:
            self.fail("a number or 's'")
        else:
            order = Fraction(0)
        return order, sign * coef

    def atom(self):
        """``(FOTF, is_the_symbol_s)``."""
        from .fotf import FOTF

        c = self.peek()
        if c == "(" or self.startswith("feedback"):
            self.depth += 1
            if self.depth > MAX_DEPTH:
                raise ParseError(f"cannot parse {self.kind} {_shown(self.text, self.pos)}: parentheses nest deeper than "
                                 f"{MAX_DEPTH} levels at position {self.pos + 1}")
            try:
                return self._group(c)
            finally:
                self.depth -= 1
        if self.startswith("exp"):
            self.pos += 3
            self.expect("(", "'(' after exp")
            delay = self.delay()
            self.expect(")", "')' to close exp(")
            return FOTF.from_terms(num=[(1.0, 0)], delay=delay), False
        if c == "s":
            self.pos += 1
            return FOTF.from_terms(num=[(1.0, 1)]), True
        got = self.number()
        if got is None:
            self.fail("a number, 's', '(' or exp(")
        return FOTF.from_terms(num=[(self.value(*got), 0)]), False

    def _group(self, c):
        """``( expr )`` or ``feedback( expr [, expr] )``, one nesting level deeper."""
        from .fotf import FOTF

        if c == "(":
            self.pos += 1
            inner = self.expr()
            self.expect(")", "')'")
            return inner, False
        from .fotf import feedback

        at = self.pos
        self.pos += len("feedback")
        self.expect("(", "'(' after feedback")
        forward = self.expr()
        back = FOTF.from_terms(num=[(1.0, 0)])
        if self.peek() == ",":
            self.pos += 1
            back = self.expr()
        self.expect(")", "')' to close feedback(")
        return self.combine(at, lambda a, b: feedback(a, b), forward, back), False

    def delay_value(self):
        """A delay: a decimal, or an exact ratio ``(p/q)`` (how a non-terminating delay prints)."""
        if self.peek() == "(":
            self.pos += 1
            got = self.number()
            if got is None:
                self.fail("a delay (a decimal number)")
            self.value(*got)
            L = Fraction(got[0])
            if self.peek() == "/":
                self.pos += 1
                den = self.number()
                if den is None or Fraction(den[0]) == 0:
                    self.fail("a non-zero denominator after '/'", at=None if den is None else den[1])
                self.value(*den)
                L /= Fraction(den[0])
            self.expect(")", "')'")
            return L
        got = self.number()
        if got is None:
            return None
        self.value(*got)  # overflow / underflow checks
        return Fraction(got[0])

    def delay(self):
        """``L`` of ``exp(-L s)``: ``-L s``, ``-L*s``, ``-s``, ``-s*L``, ``-(p/q)s``."""
        c = self.peek()
        if c == "+" or (c and c != "-" and (c in "s(" or _NUMBER.match(self.text, self.pos))):
            self.fail("'-' (exp(-L s) is a delay; exp(+L s) is a prediction, not causal)")
        self.expect("-", "'-L s' inside exp(")
        L = self.delay_value()
        if L is not None:
            if self.peek() == "*":
                self.pos += 1
            if self.peek() != "s":
                self.fail("'s' in exp(-L s)")
            self.pos += 1
            return L
        self.expect("s", "'L s' after '-' in exp(")
        if self.peek() == "*":
            self.pos += 1
            L = self.delay_value()
            if L is None:
                self.fail("a number after 's*' in exp(-s*L)")
            return L
        return Fraction(1)


_NUM = r"(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
# one monomial term of a plain pseudo-polynomial: [sign] [number] [[*] s [^ order]], order >= 0
_FAST_TERM = re.compile(rf"\s*([+-]?)\s*({_NUM})?\s*(?:(\*?)\s*s(?:\s*(?:\^|\*\*)\s*({_NUM}))?)?\s*")


def _decimal(text):
    """``Fraction(text)`` of a decimal, ~3 times faster for the plain ``123.456`` form."""
    if "e" in text or "E" in text:
        return Fraction(text)
    head, _, tail = text.partition(".")
    return Fraction(int(head + tail or "0"), 10 ** len(tail))


def _fast_quasipoly(text, max_terms=None):
    """The :class:`QuasiPoly` of a plain sum of monomials ``c s^a`` (``a >= 0``), or None.

    ``max_terms`` bounds the terms written (1 for a numerator without parentheses: ``a + b/(d)``
    is ``a + (b/(d))``).

    One regular expression per term and one sum at the end; None sends the text to the full
    parser (anything else, an error included: its messages name the position).
    """
    from .quasipoly import MAX_ORDER as Q_MAX, QuasiPoly

    merged = {}
    pos, n, zero = 0, len(text), Fraction(0)
    first = True
    while pos < n:
        m = _FAST_TERM.match(text, pos)
        sign, num, star, order = m.group(1), m.group(2), m.group(3), m.group(4)
        has_s = m.group(0).rstrip().endswith("s") or order is not None
        if m.end() == pos or (not sign and not first) or (num is None and not has_s) or (star and num is None):
            return None
        if not has_s and m.group(4) is None and "s" in m.group(0):
            return None
        if num is not None:
            c = float(num)
            if not math.isfinite(c) or (c == 0.0 and Fraction(num) != 0):
                return None
        else:
            c = 1.0
        if sign == "-":
            c = -c
        # keyed by the order's float (a cheap hash; equal orders have equal floats), the exact
        # value made once per distinct order; two spellings of one float go to the full parser
        if order is None:
            order = "1" if has_s else "0"
        key = float(order)
        if key > 999.0 and _decimal(order) > Q_MAX:
            return None
        entry = merged.get(key)
        if entry is None:
            merged[key] = [order, c]
        elif entry[0] == order:
            entry[1] += c
        else:
            return None
        first = False
        pos = m.end()
        if max_terms is not None:
            max_terms -= 1
            if max_terms < 0:
                return None
    if first:
        return None
    # descending order; floats of valid orders are distinct (QuasiPoly refuses orders closer than
    # its MIN_ORDER_GAP), and float keys sort 10^4 terms without 10^5 Fraction comparisons
    terms = tuple((_decimal(text), zero, c) for _, (text, c) in sorted(merged.items(), reverse=True) if c != 0.0)
    try:
        return QuasiPoly(terms)
    except ParameterError:  # e.g. orders too close to resolve: the full parser reports it
        return None


# N / (D) or (N) / (D) with plain pseudo-polynomials N and D (no nested parentheses)
_FAST_RATIO = re.compile(r"\s*(?:\(([^()]*)\)|([^()/]*?))\s*/\s*\(([^()]*)\)\s*")


def _fast_polynomial(text):
    """The FOTF of a plain sum of monomials ``c s^a`` (``a >= 0``), or of a ratio ``N/(D)``,
    ``(N)/(D)`` of two, or None to use the full parser.

    The common long input (a fitted or generated pseudo-polynomial of 10^4 terms) is read by one
    regular expression per term and summed once: 10^4 terms in a few tens of ms.  It gives the
    same FOTF as the full grammar (terms merged in the order written, the ratio normalised as
    ``/`` does); anything else (an error included) goes to the full parser, whose messages name
    the position.
    """
    from .fotf import FOTF
    from .quasipoly import QuasiPoly

    zero = Fraction(0)
    ratio = _FAST_RATIO.fullmatch(text)
    if ratio is not None:
        bare = ratio.group(1) is None
        num = _fast_quasipoly(ratio.group(2) if bare else ratio.group(1), max_terms=1 if bare else None)
        den = _fast_quasipoly(ratio.group(3))
        if num is None or den is None or den.is_zero:
            return None  # a zero divisor: the full parser names it
        try:
            return FOTF.from_quasipolys(num, den)
        except ParameterError:
            return None
    num = _fast_quasipoly(text)
    if num is None:
        return None
    # already normalised (orders >= 0 over the constant 1, no delay): FOTF.from_quasipolys would
    # only shift every order by 0
    g = FOTF.__new__(FOTF)
    g.name = "G"
    g._num, g._den = num, QuasiPoly(((zero, zero, 1.0),))
    if num.is_zero:
        return FOTF.from_quasipolys(num, g._den)
    return g


def parse_system(text):
    """Parse an FO system expression into an :class:`~foanalysis.systems.FOTF`.

    Parameters
    ----------
    text : str
        In the grammar of this module, e.g. ``"1/(0.8s^2.2 + 0.5s^0.9 + 1)"``.

    Returns
    -------
    FOTF

    Raises
    ------
    ParseError
        On text outside the grammar (with the 1-based position), a number that overflows or
        underflows, a zero divisor, a prediction ``exp(+L s)``.

    Examples
    --------
    >>> G = parse_system("2*exp(-0.3s)/(1.5s^0.8 + 1)")
    >>> float(G.delay)
    0.3
    >>> str(parse_system("1 + 2s^-0.5"))
    '(s^0.5 + 2) / (s^0.5)'
    """
    if not isinstance(text, str):
        raise ParseError(f"a system must be a string, got {type(text).__name__}")
    if "s" in text and len(text) > 200:  # long plain sums: linear fast path (short ones: no need)
        fast = _fast_polynomial(text)
        if fast is not None:
            return fast
    p = _Parser(text)
    if p.peek() == "":
        p.fail("a system")
    try:
        result = p.expr()
    except ParameterError as exc:
        raise ParseError(f"cannot parse system {text!r}: {exc}") from None
    if p.peek() != "":
        p.fail("an operator (+ - * / ^) or the end")
    return result


def parse_monomials(text, kind="FO polynomial"):
    """The ``(order, coefficient)`` terms of a pseudo-polynomial in this module's grammar, as written.

    Terms are returned in the order written, like orders not merged (the caller builds and checks
    the polynomial: :meth:`foanalysis.systems.fopoly.FOPoly.from_terms`).

    Parameters
    ----------
    text : str
        E.g. ``"0.8*s^2.2 - 0.5 s^0.9 + 1"``.
    kind : str
        What the error messages call the text.

    Raises
    ------
    ParseError
        On text outside the ``poly`` rule (with the 1-based position), a number that overflows or
        underflows, an order above 1000.
    """
    if not isinstance(text, str):
        raise ParseError(f"{kind} must be a string, got {type(text).__name__}")
    return _Parser(text, kind).monomials()

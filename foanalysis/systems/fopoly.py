"""Fractional-order pseudo-polynomials and the one string syntax the toolkit reads for them.

A pseudo-polynomial is ``P(s) = sum_k a_k s^{alpha_k}`` with real coefficients ``a_k`` and
real orders ``alpha_k >= 0`` (the characteristic equation ``m_d s^alpha + b_d s + k_e`` of
eq. 6, the denominator of an FO transfer function).

Syntax
------
``"0.8*s^2.2 - 0.5 s^0.9 + 1"``, ``"2s^1.5"``, ``"s"``, ``"-s^2 + 3"``, ``"1e3 s^(1.25)"``:

* terms separated by ``+`` / ``-`` (spaces anywhere between tokens);
* a term is ``[coef][*]s[^order]`` or a constant ``coef``; ``coef`` is a decimal number with
  an optional exponent (``1e-3``); a bare ``s`` is ``s^1``, a constant is ``s^0``;
* ``order`` is an unsigned decimal (``2``, ``1.798``, ``.5``, ``1e-3``), optionally in
  parentheses, where an exact ratio is also accepted (``s^(1/3)``); ``**`` is accepted for ``^``;
* like orders are merged; orders are kept EXACT as :class:`fractions.Fraction` from their
  decimal text (``1.798 -> 899/500``), so the commensurate base order is an exact gcd.

Errors raise :class:`~foanalysis.errors.ParseError` giving the 1-based character position.
"""
import math
import re
import sys
from dataclasses import dataclass
from fractions import Fraction

from ..errors import ParameterError, ParseError, check_fraction, check_real

__all__ = ["FOPoly", "parse_fo_poly", "exact_order", "fraction_gcd"]

_NUMBER = re.compile(r"(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?")
# Orders beyond this are not physical and would make the w-polynomial absurdly long.
_MAX_ORDER = Fraction(1000)
# Smallest positive order, and smallest gap between two orders, that double precision
# resolves: the argument principle works with ln w up to ~1/gap and with float orders, so
# orders closer than this (or s^1e-400, which is 0.0 as a float) are refused, not rounded.
MIN_ORDER_GAP = 1e-12


def exact_order(value, name="order"):
    """Return an order as an exact non-negative :class:`~fractions.Fraction`.

    Strings and ``Fraction``/``int`` are taken exactly; a float is taken by its shortest
    decimal text (``repr``), i.e. as the user typed it (``1.798 -> 899/500``), not by its
    binary expansion.

    Parameters
    ----------
    value : int, float, Fraction or str
        The order, >= 0.
    name : str
        The parameter's name, used in the error message.

    Raises
    ------
    ParameterError
        If the value is not a finite real number in ``[0, 1000]``.
    """
    return check_fraction(name, value, 0, _MAX_ORDER)


def fraction_gcd(values):
    """Exact gcd of non-negative fractions (``gcd(11/5, 9/10) = 1/10``); 0 if all are 0.

    Parameters
    ----------
    values : iterable of Fraction
        Non-negative fractions.
    """
    g = Fraction(0)
    for v in values:
        # gcd(a/b, c/d) = gcd(ad, cb) / (bd), reduced by Fraction.
        g = Fraction(math.gcd(g.numerator * v.denominator, v.numerator * g.denominator),
                     g.denominator * v.denominator)
    return g


@dataclass(frozen=True)
class FOPoly:
    """An FO pseudo-polynomial ``sum_k a_k s^{alpha_k}``, orders exact, terms by descending order.

    Parameters
    ----------
    terms : tuple of (Fraction, float)
        ``(order, coefficient)`` pairs; use :meth:`from_terms` to build (it merges, sorts and
        validates).
    """

    terms: tuple

    @classmethod
    def from_terms(cls, pairs):
        """Build from ``(order, coefficient)`` pairs; merges like orders and drops zeros.

        Parameters
        ----------
        pairs : iterable of (order, coefficient)
            Orders exact (:func:`exact_order`), coefficients finite reals.

        Raises
        ------
        ParameterError
            On a negative, non-finite or huge order, a non-finite coefficient, or if every
            coefficient is zero.
        """
        merged = {}
        try:
            pairs = [tuple(pair) for pair in pairs]
        except TypeError:
            raise ParameterError(f"terms must be (order, coefficient) pairs, got {pairs!r}") from None
        for pair in pairs:
            if len(pair) != 2:
                raise ParameterError(f"terms must be (order, coefficient) pairs, got {pair!r}")
        for order, coef in pairs:
            o = exact_order(order)
            c = check_real(f"coefficient of s^{o}", coef)
            merged[o] = merged.get(o, 0.0) + c
        terms = tuple((o, c) for o, c in sorted(merged.items(), reverse=True) if c != 0.0)
        if not terms:
            raise ParameterError("the FO polynomial is identically zero")
        _check_order_gaps([o for o, _ in terms])
        return cls(terms)

    @property
    def orders(self):
        """Exact orders, descending (tuple of Fraction)."""
        return tuple(o for o, _ in self.terms)

    @property
    def coefficients(self):
        """Coefficients matching :attr:`orders` (tuple of float)."""
        return tuple(c for _, c in self.terms)

    @property
    def degree(self):
        """Highest order (Fraction)."""
        return self.terms[0][0]

    @property
    def is_integer_order(self):
        """True if every order is an integer (an ordinary polynomial)."""
        return all(o.denominator == 1 for o in self.orders)

    def commensurate_order(self):
        """Exact base order ``q = gcd(alpha_k)`` (Fraction); 0 for a constant."""
        return fraction_gcd(self.orders)

    def __call__(self, s):
        """Evaluate ``P(s)`` on the principal branch ``s^a = |s|^a e^{j a arg s}``, vectorised.

        ``arg s`` in ``(-pi, pi]``; ``0^0 = 1``.

        Parameters
        ----------
        s : complex or array_like of complex
            The points.
        """
        import numpy as np

        s = np.asarray(s, dtype=complex)
        mag = np.abs(s)
        ang = np.angle(s)
        out = np.zeros(s.shape, dtype=complex)
        with np.errstate(divide="ignore", invalid="ignore"):
            logmag = np.log(mag)
            for o, c in self.terms:  # loop over the few terms, vectorised over s
                a = float(o)
                if a == 0.0:
                    out += c
                else:
                    term = np.exp(a * logmag + 1j * a * ang)
                    out += c * np.where(mag == 0.0, 0.0, term)
        return out

    def __str__(self):
        parts = []
        for i, (o, c) in enumerate(self.terms):
            sign = "-" if c < 0 else "+"
            mag = abs(c)
            if o == 0:
                body = _num(mag)
            else:
                coef = "" if mag == 1.0 else f"{_num(mag)} "
                body = f"{coef}s" if o == 1 else f"{coef}s^{_order_text(o)}"
            parts.append((("-" if sign == "-" else "") if i == 0 else f" {sign} ") + body)
        return "".join(parts)

    def as_dict(self):
        """Plain-data form: orders as exact strings and floats, coefficients."""
        return {
            "text": str(self),
            "orders": [float(o) for o in self.orders],
            "orders_exact": [str(o) for o in self.orders],
            "coefficients": list(self.coefficients),
        }


def _sci(frac, digits=6):
    """Decimal text of an exact Fraction, also where float() underflows (1e-400)."""
    from decimal import Context, Decimal

    ctx = Context(prec=digits)
    return f"{ctx.divide(Decimal(frac.numerator), Decimal(frac.denominator)):g}"


def _check_order_gaps(orders):
    """Refuse orders (descending, exact) that double precision cannot tell apart (MIN_ORDER_GAP)."""
    floats = [float(o) for o in orders]
    for (hi, fh), (lo, fl) in zip(zip(orders, floats), zip(orders[1:], floats[1:])):
        if fh - fl < MIN_ORDER_GAP * max(1.0, fh):
            what = (f"positive orders must be at least {MIN_ORDER_GAP:g}, got s^{_sci(hi)}" if lo == 0
                    else f"two orders must differ by at least {MIN_ORDER_GAP:g} (relative), got "
                    f"s^{_sci(hi, 17)} and s^{_sci(lo, 17)}")
            raise ParameterError(f"{what} (closer orders are not resolved in double precision)")


def number_text(x):
    """Shortest text that round-trips the float (``0.8``, ``1000``, ``1e-05``)."""
    r = repr(float(x))
    return r[:-2] if r.endswith(".0") else r


def order_text(o):
    """Decimal text of an exact order if it terminates, else ``p/q``."""
    d = o.denominator
    while d % 2 == 0:
        d //= 2
    while d % 5 == 0:
        d //= 5
    if d != 1:
        return f"({o})"
    # terminating decimal: print exactly
    k = 0
    while (o * 10**k).denominator != 1:
        k += 1
    n = int(o * 10**k)
    text = str(n).rjust(k + 1, "0")
    return text if k == 0 else f"{text[:-k]}.{text[-k:]}"


class _Scanner:
    def __init__(self, text):
        self.text = text
        self.pos = 0

    def skip(self):
        while self.pos < len(self.text) and self.text[self.pos].isspace():
            self.pos += 1

    def peek(self):
        self.skip()
        return self.text[self.pos] if self.pos < len(self.text) else ""

    def fail(self, what):
        found = repr(self.text[self.pos]) if self.pos < len(self.text) else "end of input"
        raise ParseError(
            f"cannot parse FO polynomial {self.text!r}: expected {what} at position "
            f"{self.pos + 1}, found {found}"
        )

    def number(self):
        self.skip()
        m = _NUMBER.match(self.text, self.pos)
        if not m:
            return None
        self.pos = m.end()
        return m.group(0), m.start()

    def power_sign(self):
        self.skip()
        if self.text.startswith("**", self.pos):
            self.pos += 2
            return True
        if self.text.startswith("^", self.pos):
            self.pos += 1
            return True
        return False


def _parse_order(sc):
    paren = sc.peek() == "("
    if paren:
        sc.pos += 1
    if sc.peek() in "+-" and sc.peek():
        sc.fail("a non-negative order")
    got = sc.number()
    if got is None:
        sc.fail("an order (a non-negative decimal number)")
    text, start = got
    order = Fraction(text)
    if paren:
        if sc.peek() == "/":  # exact rational order, e.g. s^(1/3)
            sc.pos += 1
            den = sc.number()
            if den is None or Fraction(den[0]) == 0:
                if den is not None:
                    sc.pos = den[1]  # point at the zero, not past it
                sc.fail("a non-zero denominator after '/'")
            order = order / Fraction(den[0])
        if sc.peek() != ")":
            sc.fail("')'")
        sc.pos += 1
    if order > _MAX_ORDER:
        raise ParseError(f"order {text} at position {start + 1} is above the limit {_MAX_ORDER}")
    return order


def _parse_term(sc, sign):
    got = sc.number()
    coef = 1.0
    if got is not None:
        text, start = got
        coef = float(text)
        if not math.isfinite(coef):
            raise ParseError(f"coefficient {text} at position {start + 1} is not finite")
        if coef < sys.float_info.min and Fraction(text) != 0:
            raise ParseError(f"coefficient {text} at position {start + 1} underflows double precision "
                             f"(non-zero coefficients must be at least {sys.float_info.min:.3g} in magnitude)")
    nxt = sc.peek()
    if nxt == "*" and not sc.text.startswith("**", sc.pos):
        if got is None:
            sc.fail("a coefficient before '*'")
        sc.pos += 1
        if sc.peek() != "s":
            sc.fail("'s' after '*'")
        nxt = "s"
    if nxt == "s":
        sc.pos += 1
        order = _parse_order(sc) if sc.power_sign() else Fraction(1)
    elif got is None:
        sc.fail("a number or 's'")
    else:
        order = Fraction(0)
    return order, sign * coef


def parse_fo_poly(poly):
    """Parse an FO pseudo-polynomial (or pass an :class:`FOPoly` through).

    Parameters
    ----------
    poly : str or FOPoly or sequence of (order, coefficient)
        Text in the syntax of this module (``"0.8*s^2.2 - 0.5 s^0.9 + 1"``), or terms.

    Returns
    -------
    FOPoly
        Like orders merged, zero terms dropped, orders exact.

    Raises
    ------
    ParseError
        On text that does not follow the syntax (with the 1-based position), a non-finite
        coefficient, or an identically zero polynomial.

    Examples
    --------
    >>> p = parse_fo_poly("0.8*s^1.798 + 44 s + 8000")
    >>> p.orders[0]
    Fraction(899, 500)
    >>> str(p.commensurate_order())
    '1/500'
    """
    if isinstance(poly, FOPoly):
        return poly
    if not isinstance(poly, str):
        if isinstance(poly, (list, tuple)):
            return FOPoly.from_terms(poly)
        raise ParseError(f"FO polynomial must be a string, got {type(poly).__name__}")
    sc = _Scanner(poly)
    terms = []
    first = True
    while True:
        c = sc.peek()
        if c == "":
            if first:
                sc.fail("a term")
            break
        sign = 1.0
        if c in "+-":
            sign = -1.0 if c == "-" else 1.0
            sc.pos += 1
        elif not first:
            sc.fail("'+' or '-' between terms")
        terms.append(_parse_term(sc, sign))
        first = False
    try:
        return FOPoly.from_terms(terms)
    except ParameterError as exc:
        raise ParseError(f"FO polynomial {poly!r}: {exc}") from None


_num = number_text  # the names used before they were shared with foanalysis.systems
_order_text = order_text

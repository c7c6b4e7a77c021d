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

The text is read by the one scanner of :mod:`foanalysis.systems.parse` (its ``poly`` rule), and
the polynomial is a :class:`~foanalysis.systems.quasipoly.QuasiPoly` without delays: :class:`FOPoly`
is that quasi-polynomial's ``(order, coefficient)`` view, kept because the stability results, the
Grunwald-Letnikov responses and :func:`parse_fo_poly` have returned it.  It holds no evaluation,
text or validation of its own.

Errors raise :class:`~foanalysis.errors.ParseError` giving the 1-based character position.
"""
from dataclasses import dataclass

from ..errors import ParameterError, ParseError, check_fraction
from .parse import parse_monomials
from .quasipoly import MAX_ORDER, MIN_ORDER_GAP, QuasiPoly, fraction_gcd, number_text, order_text

__all__ = ["FOPoly", "parse_fo_poly", "exact_order", "fraction_gcd"]

# the names this module has held, now shared with QuasiPoly
_MAX_ORDER = MAX_ORDER
_SHARED = (MIN_ORDER_GAP, fraction_gcd, number_text, order_text)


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
    return check_fraction(name, value, 0, MAX_ORDER)


@dataclass(frozen=True)
class FOPoly:
    """An FO pseudo-polynomial ``sum_k a_k s^{alpha_k}``, orders exact, terms by descending order.

    The ``(order, coefficient)`` view of a delay-free :class:`~foanalysis.systems.quasipoly.QuasiPoly`
    with orders >= 0 (:attr:`quasi`), which does its evaluation, text and checks.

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
        try:
            pairs = [tuple(pair) for pair in pairs]
        except TypeError:
            raise ParameterError(f"terms must be (order, coefficient) pairs, got {pairs!r}") from None
        for pair in pairs:
            if len(pair) != 2:
                raise ParameterError(f"terms must be (order, coefficient) pairs, got {pair!r}")
        # the orders' own range first (an FO pseudo-polynomial has none below 0), then the one type
        return cls(QuasiPoly.from_terms([(exact_order(o), c) for o, c in pairs]).pseudo_terms())

    @property
    def quasi(self):
        """The same polynomial as a :class:`~foanalysis.systems.quasipoly.QuasiPoly` (no delays)."""
        return QuasiPoly.from_fopoly(self)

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
        return self.quasi.is_integer_order

    def commensurate_order(self):
        """Exact base order ``q = gcd(alpha_k)`` (Fraction); 0 for a constant."""
        return self.quasi.commensurate_order()

    def __call__(self, s):
        """Evaluate ``P(s)`` on the principal branch ``s^a = |s|^a e^{j a arg s}``, vectorised.

        ``arg s`` in ``(-pi, pi]``; ``0^0 = 1``.

        Parameters
        ----------
        s : complex or array_like of complex
            The points.
        """
        return self.quasi(s)

    def __str__(self):
        return self.quasi.text(times=" ")

    def as_dict(self):
        """Plain-data form: orders as exact strings and floats, coefficients."""
        return {
            "text": str(self),
            "orders": [float(o) for o in self.orders],
            "orders_exact": [str(o) for o in self.orders],
            "coefficients": list(self.coefficients),
        }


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
    if isinstance(poly, (list, tuple)):
        return FOPoly.from_terms(poly)
    terms = parse_monomials(poly, "FO polynomial")
    try:
        return FOPoly.from_terms(terms)
    except ParameterError as exc:
        raise ParseError(f"FO polynomial {poly!r}: {exc}") from None


_num = number_text  # the names used before they were shared with foanalysis.systems
_order_text = order_text

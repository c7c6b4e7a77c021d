"""Quasi-polynomials ``sum_k c_k s^{a_k} exp(-L_k s)``: the one polynomial type of FO systems.

The numerators and denominators of :class:`~foanalysis.systems.FOTF`, the characteristic
polynomials of the stability tests and the time-stepping schemes are quasi-polynomials.  A delay
per term lets a loop closed around a delay (``1 + 2 exp(-0.3 s)/(1.5 s^0.8 + 1)``) stay an exact
object instead of a silent Pade approximation.  Orders ``a_k`` and delays ``L_k`` are held EXACT as
:class:`fractions.Fraction` (from their decimal text, ``1.798 -> 899/500``), so like terms
collect exactly and the commensurate base order is an exact gcd; coefficients are floats.

Orders may be negative inside a quasi-polynomial (``1 + 2 s^-0.5``); :class:`~foanalysis.systems.FOTF`
cancels the common power of ``s`` so that every stored order is ``>= 0``.  The delay-free case with
orders ``>= 0`` is an FO pseudo-polynomial (eq. 6's ``m_d s^alpha + b_d s + k_e``):
:meth:`QuasiPoly.pseudo_terms` checks it, and :class:`~foanalysis.systems.fopoly.FOPoly` is its
``(order, coefficient)`` view kept for the functions that have returned it.
"""
import math
from dataclasses import dataclass
from fractions import Fraction

from ..errors import ParameterError, check_fraction, check_real

__all__ = ["QuasiPoly", "exact_value", "fraction_gcd", "number_text", "order_text"]

# Orders beyond this are not physical (and s^1000 overflows every float at |s| > 2).
MAX_ORDER = Fraction(1000)
MAX_DELAY = Fraction(10**6)  # s
# Smallest positive order, and smallest gap between two orders, that double precision
# resolves: the argument principle works with ln w up to ~1/gap and with float orders, so
# orders closer than this (or s^1e-400, which is 0.0 as a float) are refused, not rounded.
MIN_ORDER_GAP = 1e-12


def exact_value(value, name):
    """A finite real number as an exact :class:`~fractions.Fraction` (floats by their shortest text).

    :func:`foanalysis.errors.check_fraction` with the arguments in this module's order.

    Parameters
    ----------
    value : int, float, Fraction or str
        The number.
    name : str
        Parameter name used in the error message.
    """
    return check_fraction(name, value)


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


def number_text(x):
    """Shortest text that round-trips the float (``0.8``, ``1000``, ``1e-05``).

    Parameters
    ----------
    x : float
        The number.
    """
    r = repr(float(x))
    return r[:-2] if r.endswith(".0") else r


def order_text(o):
    """Decimal text of an exact order if it terminates, else ``(p/q)``.

    Parameters
    ----------
    o : Fraction
        A non-negative order.
    """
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


@dataclass(frozen=True)
class QuasiPoly:
    """``sum_k c_k s^{a_k} exp(-L_k s)``; terms ``(order, delay, coef)`` by descending order, then delay.

    Build with :meth:`from_terms` (merges like terms, drops zeros, validates).  The empty sum is
    the zero quasi-polynomial.

    Attributes
    ----------
    terms : tuple of (Fraction, Fraction, float)
        ``(order, delay, coefficient)`` per term, exact orders and delays, sorted.
    """

    terms: tuple

    @classmethod
    def from_terms(cls, triples):
        """Build from ``(order, delay, coefficient)`` triples (``delay`` may be omitted: pairs).

        Parameters
        ----------
        triples : iterable of (order, delay, coefficient) or (order, coefficient)
            Exact orders and delays (:func:`exact_value`), finite real coefficients.

        Raises
        ------
        ParameterError
            On a non-finite coefficient, an order beyond +-1000, or a negative delay.
        """
        merged = {}
        for item in triples:
            if len(item) == 2:
                (order, coef), delay = item, 0
            else:
                order, delay, coef = item
            a = exact_value(order, "order")
            if abs(a) > MAX_ORDER:
                raise ParameterError(f"order must be in [-{MAX_ORDER}, {MAX_ORDER}], got {float(a):g}")
            L = exact_value(delay, "delay")
            if L < 0:
                raise ParameterError(f"delay must be >= 0 s (exp(-L s) with L >= 0 is causal), got {float(L):g}")
            if L > MAX_DELAY:
                # beyond this the phase w L of any frequency of interest leaves double precision
                raise ParameterError(f"delay must be in [0, {float(MAX_DELAY):g}] s, got {float(L):g}")
            c = check_real(f"coefficient of s^{a}", coef)
            merged[(a, L)] = merged.get((a, L), 0.0) + c
        terms = tuple((a, L, c) for (a, L), c in sorted(merged.items(), key=lambda k: (-k[0][0], k[0][1]))
                      if c != 0.0)
        return cls(terms)

    @classmethod
    def from_fopoly(cls, poly):
        """The quasi-polynomial of an :class:`~foanalysis.systems.fopoly.FOPoly` (the same terms).

        Parameters
        ----------
        poly : FOPoly
            The pseudo-polynomial.
        """
        return cls(tuple((o, Fraction(0), c) for o, c in poly.terms))

    # --- structure -------------------------------------------------------------------------
    @property
    def is_zero(self):
        return not self.terms

    @property
    def orders(self):
        return tuple(a for a, _, _ in self.terms)

    @property
    def delays(self):
        return tuple(L for _, L, _ in self.terms)

    @property
    def coefficients(self):
        return tuple(c for _, _, c in self.terms)

    @property
    def degree(self):
        """Highest order (Fraction); None for the zero quasi-polynomial."""
        return self.terms[0][0] if self.terms else None

    @property
    def has_delay(self):
        return any(L != 0 for L in self.delays)

    @property
    def is_integer_order(self):
        """True if every order is an integer (an ordinary polynomial, or quasi-polynomial)."""
        return all(a.denominator == 1 for a in self.orders)

    def commensurate_order(self):
        """Exact base order ``q = gcd(|a_k|)`` (Fraction); 0 for a constant or the zero polynomial."""
        return fraction_gcd(abs(a) for a in self.orders)

    def pseudo_terms(self):
        """``((order, coefficient), ...)`` of an FO pseudo-polynomial, checked.

        A pseudo-polynomial is delay-free, not zero, with orders ``>= 0`` that double precision
        tells apart (:data:`MIN_ORDER_GAP`): what the stability tests and the time-stepping schemes
        take.

        Raises
        ------
        ParameterError
            Naming what is not a pseudo-polynomial about it.
        """
        if self.has_delay:
            raise ParameterError(f"{self} has delayed terms: it is not an FO pseudo-polynomial")
        if self.is_zero:
            raise ParameterError("the FO polynomial is identically zero")
        if self.orders[-1] < 0:
            raise ParameterError(f"order must be in [0, {MAX_ORDER}], got {float(self.orders[-1]):g} "
                                 f"(an FO pseudo-polynomial has no negative powers of s)")
        _check_order_gaps(self.orders)
        return tuple((a, c) for a, _, c in self.terms)

    def to_fopoly(self):
        """The :class:`~foanalysis.systems.fopoly.FOPoly` view of a pseudo-polynomial (:meth:`pseudo_terms`)."""
        from .fopoly import FOPoly

        return FOPoly(self.pseudo_terms())

    def by_delay(self):
        """``{delay: QuasiPoly}`` of the delay-free parts, ``self = sum_L part_L exp(-L s)``."""
        groups = {}
        for a, L, c in self.terms:
            groups.setdefault(L, []).append((a, Fraction(0), c))
        return {L: QuasiPoly(tuple(t)) for L, t in sorted(groups.items())}

    # --- algebra -----------------------------------------------------------------------------
    def __add__(self, other):
        return QuasiPoly.from_terms(self.terms + other.terms)

    def __neg__(self):
        return QuasiPoly(tuple((a, L, -c) for a, L, c in self.terms))

    def __sub__(self, other):
        return self + (-other)

    def __mul__(self, other):
        if isinstance(other, QuasiPoly):
            pairs = [(a1 + a2, L1 + L2, c1, c2) for a1, L1, c1 in self.terms for a2, L2, c2 in other.terms]
        else:
            c = float(other)
            pairs = [(a, L, k, c) for a, L, k in self.terms]
        out = []
        for a, L, x, y in pairs:
            v = x * y
            if v == 0.0 and x != 0.0 and y != 0.0:
                # a product of non-zero coefficients below the float range: an error, not a lost term
                raise ParameterError(f"coefficient {x:g} * {y:g} of s^{a} underflows to 0")
            out.append((a, L, v))
        return QuasiPoly.from_terms(out)

    def shift(self, order=0, delay=0):
        """Multiply by ``s^order exp(-delay s)`` (exact; a negative delay advances).

        Parameters
        ----------
        order : number
            Power of ``s`` multiplied in (exact).
        delay : number
            Delay in s multiplied in as ``exp(-delay s)``.
        """
        if order == 0 and delay == 0:
            return self  # immutable: a 10^4-term polynomial is not rebuilt (and re-checked) for nothing
        return QuasiPoly(tuple((a + order, L + delay, c) for a, L, c in self.terms))

    # --- evaluation --------------------------------------------------------------------------
    def log_terms(self, logs, s):
        """``log c_k + a_k log s - L_k s`` per term, shape ``(K,) + s.shape`` (complex), and signs.

        Working with logs keeps ``s^1000`` and ``exp(-L s)`` at large ``|s|`` in range: callers
        subtract the largest real part before exponentiating.

        Parameters
        ----------
        logs : ndarray of complex
            ``log s`` (principal branch) at the points.
        s : ndarray of complex
            The points, same shape as ``logs``.
        """
        import numpy as np

        a = np.array([float(x) for x in self.orders]).reshape((-1,) + (1,) * logs.ndim)
        L = np.array([float(x) for x in self.delays]).reshape(a.shape)
        c = np.array(self.coefficients).reshape(a.shape)
        with np.errstate(invalid="ignore"):
            e = np.log(np.abs(c)) + a * logs - L * s
        return e, np.sign(c)

    def __call__(self, s):
        """``sum_k c_k s^{a_k} exp(-L_k s)`` on the principal branch, vectorised (may overflow).

        Parameters
        ----------
        s : complex or array_like of complex
            Points on the principal sheet.
        """
        import numpy as np

        s = np.asarray(s, dtype=complex)
        if self.is_zero:
            return np.zeros(s.shape, dtype=complex)
        with np.errstate(divide="ignore", invalid="ignore"):
            logs = np.log(s)
            e, sign = self.log_terms(logs, s)
            terms = sign * np.exp(e)
            # s = 0: s^0 = 1 (the term is its coefficient), s^a = 0 (a > 0), s^a = inf (a < 0)
            a = np.array([float(x) for x in self.orders]).reshape((-1,) + (1,) * s.ndim)
            c = np.array(self.coefficients).reshape(a.shape)
            at0 = np.where(a == 0, c, np.where(a > 0, 0.0, np.inf * sign))
            terms = np.where(s == 0, at0, terms)
        return terms.sum(axis=0)

    # python-control reads ``TransferFunction.num``/``.den`` as nested coefficient lists; an FOTF (a
    # TransferFunction subclass) hands it this quasi-polynomial: refuse by name, as a ValueError so
    # that ``StateSpace / G`` falls back to ``G.__rtruediv__`` (see systems/citizen.py)
    def __iter__(self):
        from .citizen import coefficients_refused

        raise coefficients_refused()

    def __getitem__(self, key):
        from .citizen import coefficients_refused

        raise coefficients_refused()

    # --- text --------------------------------------------------------------------------------
    def __str__(self):
        return self.text()

    def text(self, times="*"):
        """The quasi-polynomial as text in the grammar of :mod:`foanalysis.systems.parse`.

        Parameters
        ----------
        times : str
            Between a coefficient and its power of ``s``: ``"*"`` (``0.8*s^2.2``) or ``" "``
            (``0.8 s^2.2``, how FO pseudo-polynomials have printed).
        """
        if self.is_zero:
            return "0"
        parts = []
        for i, (a, L, c) in enumerate(self.terms):
            mag = abs(c)
            factors = []
            if a != 0:
                factors.append("s" if a == 1 else f"s^{_signed_order(a)}")
            if L != 0:
                factors.append(f"exp(-{order_text(L)}s)")
            if not factors:
                body = number_text(mag)
            else:
                body = ("" if mag == 1.0 else f"{number_text(mag)}{times}") + "*".join(factors)
            sign = "-" if c < 0 else "+"
            parts.append((("-" if c < 0 else "") if i == 0 else f" {sign} ") + body)
        return "".join(parts)


def _signed_order(a):
    text = order_text(abs(a))
    if a < 0:
        return f"(-{text.strip('()')})" if text.startswith("(") else f"-{text}"
    return text

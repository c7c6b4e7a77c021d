"""Routh-Hurwitz tables for polynomials with symbolic or numeric coefficients (eq. 18-19).

The routine builds the classical Routh array of ``a_n s^n + ... + a_0`` with exact sympy
arithmetic (numbers are converted exactly, floats to their binary rationals), handles the two
special cases of the textbook method and returns the table, its first column and the
stability conditions, plus a lambdified evaluator of those conditions over numpy grids.

Special cases
-------------
* **Zero first element, row not all zero**: the zero is replaced by a small positive symbol
  ``epsilon`` and the table continues; signs are then read in the limit ``epsilon -> 0+``.
* **Row of zeros**: the row is replaced by the coefficients of the derivative of the auxiliary
  polynomial formed from the row above; the roots of that auxiliary polynomial are symmetric
  about the origin (imaginary-axis pairs or RHP/LHP pairs), so the polynomial is not Hurwitz.

In the regular case the number of sign changes of the first column equals the number of
right-half-plane roots; the polynomial is Hurwitz iff every first-column entry is > 0 (for a
positive leading coefficient).

Symbolic entries are reduced with ``cancel`` only (no ``simplify``, which is slow); an entry is
treated as zero only when it cancels to 0 identically, so the conditions hold for generic values
of the symbols.  Entries that vanish for particular values (a boundary) show up as ``entry > 0``
conditions failing there.
"""
from dataclasses import dataclass, field

import sympy as sp

from ..errors import ParameterError, ParseError

__all__ = ["RouthResult", "routh_table", "routh_conditions"]

EPSILON = sp.Symbol("epsilon", positive=True)


def _as_sympy(c):
    """Exact sympy form of a coefficient (floats become their exact binary rationals)."""
    if isinstance(c, float):
        return sp.Rational(c)
    try:
        return sp.sympify(c)
    except (sp.SympifyError, TypeError):
        raise ParseError(f"coefficient must be a number or a sympy expression, got {c!r}") from None


def _coefficients(poly, s):
    """Return the coefficient list (highest power first) of ``poly`` in ``s``."""
    if isinstance(poly, (list, tuple)):
        coeffs = [_as_sympy(c) for c in poly]
    else:
        expr = _as_sympy(poly)
        if s is None:
            raise ParameterError("s must be given when poly is an expression, got None")
        try:
            coeffs = sp.Poly(sp.expand(expr), s).all_coeffs()
        except sp.PolynomialError:
            raise ParseError(f"poly must be a polynomial in {s}, got {expr}") from None
    while coeffs and coeffs[0] == 0:
        coeffs.pop(0)  # leading zeros do not change the polynomial
    if len(coeffs) < 2:
        raise ParameterError(f"poly must have degree >= 1, got {len(coeffs) - 1} (coefficients {coeffs})")
    return coeffs


def _sign_at_eps0(expr):
    """Sign of a numeric rational function of epsilon in the limit epsilon -> 0+ (0 if zero)."""
    num, den = sp.fraction(sp.cancel(sp.together(expr)))
    signs = []
    for part in (num, den):
        p = sp.Poly(part, EPSILON)
        low = [c for c in reversed(p.all_coeffs()) if c != 0]
        if not low:
            return 0
        signs.append(1 if low[0] > 0 else -1)
    return signs[0] * signs[1]


@dataclass(frozen=True)
class RouthResult:
    """Routh array of one polynomial.

    Attributes
    ----------
    coefficients : tuple of sympy.Expr
        ``a_n, ..., a_0`` (highest power first).
    table : tuple of tuple of sympy.Expr
        Rows ``s^n, s^(n-1), ..., s^0``; every row has ``ceil((n+1)/2)`` entries (zero padded).
    first_column : tuple of sympy.Expr
        First entry of each row.
    special : tuple of str
        Special cases met, e.g. ``"epsilon at s^3"`` or ``"auxiliary polynomial at s^2"``.
    auxiliary : tuple of sympy.Expr
        Auxiliary polynomials (in ``s``) used for rows of zeros.
    s : sympy.Symbol
        The polynomial variable.
    """

    coefficients: tuple
    table: tuple
    first_column: tuple
    special: tuple = ()
    auxiliary: tuple = ()
    s: sp.Symbol = field(default=sp.Symbol("s"))

    @property
    def row_labels(self):
        n = len(self.table) - 1
        return tuple(f"s^{n - i}" for i in range(n + 1))

    @property
    def conditions(self):
        """First-column entries ``> 0`` (the Hurwitz conditions for ``a_n > 0``, eq. 19)."""
        return tuple(sp.StrictGreaterThan(c, 0) for c in self.first_column)

    @property
    def free_symbols(self):
        out = set()
        for c in self.first_column:
            out |= c.free_symbols
        return sorted(out - {EPSILON}, key=lambda x: x.name)

    def _numeric_signs(self):
        if self.free_symbols:
            raise ParameterError(
                f"the polynomial must have numeric coefficients for a verdict, got symbols {self.free_symbols}"
            )
        return [_sign_at_eps0(c) for c in self.first_column]

    @property
    def sign_changes(self):
        """Sign changes of the first column (``epsilon -> 0+``) = number of RHP roots."""
        signs = [x for x in self._numeric_signs() if x != 0]
        return sum(1 for a, b in zip(signs, signs[1:]) if a != b)

    @property
    def hurwitz(self):
        """True iff every root has a negative real part (numeric coefficients only)."""
        signs = self._numeric_signs()
        # A special case always means a root with Re >= 0 (zero entry or symmetric aux roots).
        return not self.special and (all(x > 0 for x in signs) or all(x < 0 for x in signs))

    def evaluator(self, symbols=None):
        """Return ``f(*values) -> (stable, entries)`` evaluating the conditions over numpy grids.

        Parameters
        ----------
        symbols : sequence of sympy.Symbol, optional
            Argument order; default: the free symbols sorted by name.

        Returns
        -------
        callable
            ``f(*arrays)`` broadcasts its arguments and returns ``(stable, entries)``: a boolean
            array (all first-column entries > 0) and the array of entries, shape
            ``(n+1,) + broadcast shape``.
        """
        import numpy as np

        syms = list(self.free_symbols if symbols is None else symbols)
        used = set()
        for c in self.first_column:
            used |= c.free_symbols
        missing = sorted((used - set(syms)), key=lambda x: x.name)
        if missing:
            raise ParameterError(f"symbols must include every free symbol of the table, missing {missing}")
        # scipy before numpy: a coefficient with a special function (gamma(alpha), erf, a Bessel function) is
        # printed as scipy.special's ufunc; numpy alone has none and fails on arrays (TypeError, NameError)
        funcs = sp.lambdify(syms, list(self.first_column), modules=["scipy", "numpy"])

        def evaluate(*values):
            if len(values) != len(syms):
                raise ParameterError(f"evaluator takes {len(syms)} arrays ({syms}), got {len(values)}")
            arrays = np.broadcast_arrays(*[np.asarray(v, dtype=float) for v in values]) if values else []
            shape = arrays[0].shape if arrays else ()
            entries = np.stack([np.broadcast_to(np.asarray(e, dtype=float), shape) for e in funcs(*arrays)])
            return np.all(entries > 0, axis=0), entries

        return evaluate

    def as_dict(self):
        return {
            "coefficients": [str(c) for c in self.coefficients],
            "rows": list(self.row_labels),
            "table": [[str(c) for c in row] for row in self.table],
            "first_column": [str(c) for c in self.first_column],
            "special": list(self.special),
            "auxiliary": [str(a) for a in self.auxiliary],
        }


def routh_table(poly, s=None):
    """Routh array of a polynomial with symbolic or numeric coefficients (eq. 18).

    Paper: eq. 18

    Parameters
    ----------
    poly : sequence or sympy.Expr
        Coefficients ``[a_n, ..., a_0]`` (numbers or sympy expressions), or a polynomial
        expression in ``s``.
    s : sympy.Symbol, optional
        Variable of ``poly`` when it is an expression (also used to write auxiliary polynomials).

    Returns
    -------
    RouthResult

    Raises
    ------
    ParameterError
        Degree < 1.
    ParseError
        A coefficient or the expression cannot be read as a polynomial.

    Examples
    --------
    >>> r = routh_table([1, 2, 3, 4])
    >>> [str(c) for c in r.first_column]
    ['1', '2', '1', '4']
    """
    coeffs = _coefficients(poly, s)
    s = s if s is not None else sp.Symbol("s")
    n = len(coeffs) - 1
    width = n // 2 + 1
    rows = [coeffs[0::2], coeffs[1::2]]
    rows = [list(r) + [sp.Integer(0)] * (width - len(r)) for r in rows]
    special, aux = [], []
    # The s^(n-1) row itself may be all zero (odd/even polynomials): same remedy as below.
    for i in range(1, n + 1):
        if i >= 2:
            a, b = rows[i - 2], rows[i - 1]
            new = [sp.cancel((b[0] * a[j + 1] - a[0] * b[j + 1]) / b[0]) for j in range(width - 1)]
            rows.append(new + [sp.Integer(0)])
        row = rows[i]
        power = n - i
        if all(c == 0 for c in row):
            # Row of zeros: auxiliary polynomial of the row above (powers power+1, power-1, ...).
            above = rows[i - 1]
            p_aux = sum(c * s ** (power + 1 - 2 * k) for k, c in enumerate(above) if power + 1 - 2 * k >= 0)
            aux.append(p_aux)
            special.append(f"auxiliary polynomial at s^{power}")
            d = sp.Poly(sp.diff(p_aux, s), s).all_coeffs()
            d = d[0::2]  # derivative has powers power, power-2, ...
            rows[i] = list(d) + [sp.Integer(0)] * (width - len(d))
        elif row[0] == 0:
            special.append(f"epsilon at s^{power}")
            rows[i] = [EPSILON] + row[1:]
    table = tuple(tuple(r) for r in rows)
    return RouthResult(
        coefficients=tuple(coeffs),
        table=table,
        first_column=tuple(r[0] for r in table),
        special=tuple(special),
        auxiliary=tuple(aux),
        s=s,
    )


def routh_conditions(poly, s=None):
    """First-column conditions ``entry > 0`` of the Routh array of ``poly`` (eq. 19).

    Shorthand for ``routh_table(poly, s).conditions``; see :func:`routh_table`.

    Paper: eq. 19

    Parameters
    ----------
    poly : sympy expression or sequence
        The polynomial (or its coefficients, highest power first).
    s : sympy.Symbol, optional
        Its variable (found when omitted).
    """
    return routh_table(poly, s).conditions

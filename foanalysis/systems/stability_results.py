"""Result objects of the FO stability tests of :mod:`foanalysis.systems.stability` (plain data).

:class:`MatignonResult` and :class:`ArgumentPrincipleResult` replaced the dicts that
``matignon_test`` and ``argument_principle_test`` returned; ``as_dict()`` gives those dicts back
key for key (the ``stability fo --json`` document does not change) and indexing them like dicts
still works, with a ``DeprecationWarning`` (:class:`~foanalysis.results.DictAccess`).
"""
from dataclasses import dataclass
from fractions import Fraction

from .fopoly import FOPoly
from ..results import DictAccess

__all__ = ["MatignonResult", "ArgumentPrincipleResult", "FOStabilityResult"]


@dataclass(frozen=True)
class MatignonResult(DictAccess):
    """Evidence of :func:`matignon_test` (method 1 of the module docstring).

    Indexing it like the dict :func:`matignon_test` returned before (``m["n_unstable"]``) still
    works and emits a ``DeprecationWarning``.

    Attributes
    ----------
    applicable : bool
        False when the test was not attempted (degree or cost limits) or did not converge;
        then ``note`` says why and the verdict fields are None.
    base_order : str
        The exact base order ``q = gcd(alpha_k)`` as a fraction, "0" for a constant.
    base_order_float : float
    test_order : str
        The ``q`` of the theorem, ``<= 1`` (``q / ceil(q)`` for ``q > 1``).
    test_order_float : float
    degree_w : int
        Degree of ``Q`` in ``w = s^test_order``.
    threshold_rad : float
        ``test_order pi/2``: a root with ``|arg w|`` at or below it is unstable.
    note : str
        Why the test did not apply, or a remark ("constant: no zeros").
    root_solver : str
        Companion eigenvalues or Aberth-Ehrlich.
    stable : bool
    n_unstable : int
        Roots in ``w`` with ``|arg w| <= threshold`` (those at ``w = 0`` included, once per power).
    marginal : bool
        A root on the threshold (or at the origin).
    min_margin_rad : float
        Smallest ``|arg w| - threshold``.
    roots_w : list of [re, im]
        By increasing ``|arg|`` (all up to degree 64, else those on the principal sheet).
    abs_arg_rad : list of float
    roots_listed : str
    roots_s : list of [re, im]
        The zeros of ``P`` on the principal sheet, by decreasing real part.
    """

    applicable: bool
    base_order: str = None
    base_order_float: float = None
    test_order: str = None
    test_order_float: float = None
    degree_w: int = None
    threshold_rad: float = None
    note: str = None
    root_solver: str = None
    stable: bool = None
    n_unstable: int = None
    marginal: bool = None
    min_margin_rad: float = None
    roots_w: list = None
    abs_arg_rad: list = None
    roots_listed: str = None
    roots_s: list = None

    # A constant polynomial lists its keys in this order (the JSON of a constant, unchanged).
    _CONSTANT_KEYS = ("applicable", "stable", "base_order", "degree_w", "n_unstable", "marginal", "roots_w",
                      "abs_arg_rad", "roots_s", "note")

    def as_dict(self):
        """The keys that apply (None values are left out), in the order of the JSON of ``stability fo``."""
        names = self._CONSTANT_KEYS if self.degree_w == 0 else self.__dataclass_fields__
        return {k: getattr(self, k) for k in names if getattr(self, k) is not None}


@dataclass(frozen=True)
class ArgumentPrincipleResult(DictAccess):
    """Evidence of :func:`argument_principle_test` (method 2 of the module docstring).

    Indexing it like the dict :func:`argument_principle_test` returned before
    (``a["n_unstable"]``) still works and emits a ``DeprecationWarning``.

    Attributes
    ----------
    stable : bool
    n_unstable : int or None
        Zeros in ``|arg s| <= pi/2`` with multiplicity, a zero at ``s = 0`` counted once; None if a
        zero sits on the imaginary axis, where the count is ambiguous.
    zero_at_origin : bool
        A factor ``s^alpha_min`` with ``alpha_min > 0`` (the branch point is a zero).
    on_axis : bool
        A zero on the imaginary axis (the phase jumps by ~pi).
    winding_count : float
        The unrounded ``Z``.
    omega_range : list of float or None
        ``[log10 w_lo, log10 w_hi]`` of the axis scanned; None for a monomial (nothing scanned).
    n_points : int
        Frequency points used.
    omega_range_is : str
        The unit of ``omega_range``, ``"log10(rad/s)"`` (listed only with a range).
    """

    stable: bool
    n_unstable: object
    zero_at_origin: bool
    on_axis: bool
    winding_count: float
    omega_range: list
    n_points: int
    omega_range_is: str = "log10(rad/s)"

    def as_dict(self):
        """The JSON keys of ``stability fo`` (``omega_range_is`` only when there is a range)."""
        d = {"stable": self.stable, "n_unstable": self.n_unstable, "zero_at_origin": self.zero_at_origin,
             "on_axis": self.on_axis, "winding_count": self.winding_count, "omega_range": self.omega_range}
        if self.omega_range is not None:
            d["omega_range_is"] = self.omega_range_is
        d["n_points"] = self.n_points
        return d


@dataclass
class FOStabilityResult:
    """Verdict of :func:`fo_stability`; ``as_dict()`` gives plain JSON-ready data.

    Attributes
    ----------
    poly : FOPoly
    stable : bool
    method : {"matignon", "argument-principle"}
        The method whose verdict ``stable`` is.
    commensurate_order : Fraction or None
        The exact base order (None for a constant).
    matignon : MatignonResult
    argument_principle : ArgumentPrincipleResult
    """

    poly: FOPoly
    stable: bool
    method: str
    commensurate_order: Fraction = None
    matignon: MatignonResult = None
    argument_principle: ArgumentPrincipleResult = None

    @property
    def agree(self):
        """True/False if both methods ran and agree/disagree; None if only one ran."""
        if self.matignon is None or not self.matignon.applicable:
            return None
        return bool(self.matignon.stable == self.argument_principle.stable)

    def as_dict(self):
        """The ``foanalysis stability fo --json`` document."""
        q = self.commensurate_order
        mat = {} if self.matignon is None else self.matignon.as_dict()
        ap = {} if self.argument_principle is None else self.argument_principle.as_dict()
        return {
            "polynomial": str(self.poly),
            "stable": bool(self.stable),
            "commensurate_order": None if q is None else float(q),
            "commensurate_order_exact": None if q is None else str(q),
            "method": self.method,
            # Matignon's evidence at the top level: roots in w = s^q_test, |arg| vs q_test pi/2
            "test_order": mat.get("test_order_float"),
            "threshold_rad": mat.get("threshold_rad"),
            "roots_w": mat.get("roots_w"),
            "abs_arg_rad": mat.get("abs_arg_rad"),
            "roots_s": mat.get("roots_s"),
            "second_method": "argument-principle",
            "second_method_stable": bool(ap.get("stable")),
            "methods_agree": self.agree,
            "matignon": None if self.matignon is None else mat,
            "argument_principle": ap,
        }

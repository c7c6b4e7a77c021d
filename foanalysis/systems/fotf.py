"""FO transfer functions as objects: ``G = fotf("1", "0.8s^2.2 + 0.5s^0.9 + 1")``.

:class:`FOTF` (alias ``fotf``, the name FOMCON and Xue's FOTF toolbox use) holds
``G(s) = N(s) / D(s)`` with ``N``, ``D`` quasi-polynomials ``sum c_k s^{a_k} exp(-L_k s)``
(:class:`~foanalysis.systems.quasipoly.QuasiPoly`): real coefficients, orders and delays exact.
An integer-order system is an FOTF whose orders are integers, so python-control's
``TransferFunction`` objects and plain numbers compose with it.  Once python-control is imported an
FOTF *is* a ``control.TransferFunction`` (:mod:`foanalysis.systems.citizen` says why and how), so
``control.bode_plot(G)``, ``nyquist_plot``, ``nichols_plot``, ``frequency_response``, ``series``,
``parallel``, ``tf / G`` and ``control.feedback(G, tf)`` take it.

Normalisation rule (applied to every FOTF, so equal systems print equally):

1. the common power of ``s`` is cancelled: the lowest order over ``N`` and ``D`` is 0 (so a
   negative order never remains: ``1 + 2 s^-0.5`` is stored as ``(s^0.5 + 2) / s^0.5``);
2. the common delay is cancelled: ``D`` has a delay-free term, and ``N``'s smallest delay is the
   input/output delay :attr:`FOTF.delay` (a negative one would be a prediction: refused);
3. coefficients are kept as given (no monic scaling), and no common factor other than a power of
   ``s`` or a delay is cancelled (like python-control's ``tf``; there is no FO ``minreal``).

Arithmetic is exact: ``G + H = (N_G D_H + N_H D_G) / (D_G D_H)`` (``N_G + N_H`` over ``D`` when the
denominators are equal), ``feedback(G, H) = N_G D_H / (D_G D_H + N_G N_H)``.  A loop closed
around a delay keeps its delays inside ``D`` (a quasi-rational function): it evaluates, has
margins and norms exactly; what needs a delay-free ``D`` (poles, Matignon, time responses,
approximations) says so with a clear error instead of approximating silently.
"""
import functools
import math
import numbers
import operator
from fractions import Fraction

from ..errors import ParameterError
from .citizen import ControlCitizen, install, roots_or_not_implemented
from .quasipoly import QuasiPoly, exact_value

__all__ = ["FOTF", "fotf", "feedback", "series", "parallel", "as_fotf"]


class FOTF(ControlCitizen):
    """A SISO fractional-order transfer function ``N(s)/D(s)``, delays allowed.

    Parameters
    ----------
    num : str, number, FOTF, FOPoly, QuasiPoly or control.TransferFunction
        Numerator; a string alone is a whole system in the grammar of
        :mod:`foanalysis.systems.parse` (``"2*exp(-0.3s)/(1.5s^0.8 + 1)"``).
    den : same types, optional
        Denominator (default 1).
    delay : float, optional
        Input/output delay ``L >= 0`` s: the system is multiplied by ``exp(-L s)``.
    name : str, optional
        Name used for frequency responses and figures (default ``"G"``).

    Raises
    ------
    ParseError
        On a string outside the grammar.
    ParameterError
        On a zero denominator, a non-finite coefficient, a negative delay, a MIMO or
        discrete-time python-control system.

    Examples
    --------
    >>> G = fotf("1", "0.8s^2.2 + 0.5s^0.9 + 1")
    >>> s = fotf("s")
    >>> H = 1 / (0.8 * s**2.2 + 0.5 * s**0.9 + 1)
    >>> bool(abs(G(1j) - H(1j)) < 1e-15)
    True
    >>> fotf("2*exp(-0.3s)/(1.5s^0.8 + 1)")
    fotf('2*exp(-0.3s)', '1.5*s^0.8 + 1')
    """

    # numpy scalars and arrays defer to our reflected operators (np.float64(2) * G is an FOTF)
    __array_ufunc__ = None

    def __init__(self, num="1", den=None, delay=0.0, name=None):
        if den is None and isinstance(num, FOTF):
            g = num
        elif den is None and isinstance(num, str):
            from .parse import parse_system

            g = parse_system(num)
        else:
            g = as_fotf(num, "num") / as_fotf(1 if den is None else den, "den")
        L = exact_value(delay, "delay")
        if L < 0:
            raise ParameterError(f"delay must be >= 0 s, got {float(L):g}")
        self._num, self._den = g._num.shift(delay=L), g._den
        self.name = name if name is not None else getattr(g, "name", "G")

    # --- construction ------------------------------------------------------------------------
    @classmethod
    def from_quasipolys(cls, num, den, name="G"):
        """Normalised FOTF from two :class:`~foanalysis.systems.quasipoly.QuasiPoly` (module rule 1-2).

        Parameters
        ----------
        num, den : QuasiPoly
            Numerator and denominator (``den`` not identically zero).
        name : str
            The system's name.

        Returns
        -------
        FOTF
        """
        if den.is_zero:
            raise ParameterError("the denominator of a system must not be identically zero")
        self = cls.__new__(cls)
        self.name = name
        if num.is_zero:
            self._num, self._den = num, QuasiPoly.from_terms([(0, 0, 1.0)])
            return self
        # terms are sorted by descending order: the lowest is the last (no scan of 10^4 Fractions)
        low = min(num.terms[-1][0], den.terms[-1][0])
        lag = min(den.delays) if any(L.numerator for _, L, _ in den.terms) else 0
        num, den = num.shift(order=-low, delay=-lag), den.shift(order=-low, delay=-lag)
        if any(L.numerator < 0 for _, L, _ in num.terms):
            raise ParameterError(
                f"the system has a negative delay exp(+{float(-min(num.delays)):g} s) (a prediction, "
                "not causal); a delayed denominator cannot be divided out")
        self._num, self._den = num, den
        return self

    @classmethod
    def from_terms(cls, num, den=((1.0, 0),), delay=0.0, name="G"):
        """Build from ``(coefficient, order)`` pairs, as FOMCON's ``fotf(a, na, b, nb)`` does.

        Parameters
        ----------
        num, den : sequence of (coefficient, order)
            E.g. ``num=[(1.0, 0)]``, ``den=[(0.8, 2.2), (0.5, 0.9), (1.0, 0)]``; orders may be
            negative (a division), like terms are added.
        delay : float
            Input/output delay ``L >= 0`` s.
        name : str
            The system's name.

        Examples
        --------
        >>> G = fotf.from_terms(num=[(1, 0)], den=[(0.8, 2.2), (0.5, 0.9), (1, 0)], delay=0.1)
        >>> str(G)
        'exp(-0.1s) * (1) / (0.8*s^2.2 + 0.5*s^0.9 + 1)'
        """
        L = exact_value(delay, "delay")
        if L < 0:
            raise ParameterError(f"delay must be >= 0 s, got {float(L):g}")

        def poly(pairs, what):
            try:
                items = [(q, L if what == "num" else 0, c) for c, q in pairs]
            except (TypeError, ValueError):
                raise ParameterError(f"{what} must be a sequence of (coefficient, order) pairs, "
                                     f"got {pairs!r}") from None
            return QuasiPoly.from_terms(items)

        return cls.from_quasipolys(poly(num, "num"), poly(den, "den"), name=name)

    @classmethod
    def from_control(cls, sys, name=None):
        """An FOTF from a continuous-time SISO python-control system (orders are integers).

        Parameters
        ----------
        sys : control.TransferFunction or control.StateSpace
            Continuous-time, SISO.
        name : str, optional
            Name of the FOTF (default: the system's name).
        """
        import control
        import numpy as np

        if isinstance(sys, FOTF):  # an FOTF is a control.TransferFunction too: nothing to convert
            return FOTF(sys, name=name)
        if isinstance(sys, control.StateSpace):
            sys = control.ss2tf(sys)
        if not isinstance(sys, control.TransferFunction):
            raise ParameterError(f"expected a python-control TransferFunction or StateSpace, got "
                                 f"{type(sys).__name__}")
        if sys.ninputs != 1 or sys.noutputs != 1:
            raise ParameterError(f"only SISO systems are FO transfer functions, got "
                                 f"{sys.noutputs}x{sys.ninputs}")
        if sys.dt not in (0, None):
            raise ParameterError(f"only continuous-time systems (dt = 0) convert, got dt = {sys.dt}")

        def poly(coefs):
            c = np.atleast_1d(np.asarray(coefs, dtype=float))
            n = c.size - 1
            return QuasiPoly.from_terms([(n - i, 0, float(v)) for i, v in enumerate(c)])

        return cls.from_quasipolys(poly(sys.num[0][0]), poly(sys.den[0][0]), name=name or sys.name or "G")

    # --- structure ---------------------------------------------------------------------------
    @property
    def num(self):
        """Numerator quasi-polynomial (input/output delay included)."""
        return self._num

    @property
    def den(self):
        """Denominator quasi-polynomial (has a delay-free term)."""
        return self._den

    @property
    def delay(self):
        """Input/output delay ``L`` (Fraction, s): the smallest delay of the numerator."""
        return min(self._num.delays) if not self._num.is_zero else Fraction(0)

    @property
    def num_nodelay(self):
        """Numerator with the input/output delay taken out."""
        return self._num.shift(delay=-self.delay)

    @property
    def is_zero(self):
        return self._num.is_zero

    @property
    def is_monomial(self):
        """True for ``c s^a exp(-L s)`` (one term over one term)."""
        return len(self._num.terms) == 1 and len(self._den.terms) == 1

    @property
    def is_integer_order(self):
        """True when every order is an integer (a rational function, possibly with delays)."""
        return all(a.denominator == 1 for a in self._num.orders + self._den.orders)

    @property
    def has_loop_delay(self):
        """True when the denominator carries delays (a loop closed around a delay)."""
        return self._den.has_delay

    @property
    def relative_degree(self):
        """``deg D - deg N`` (Fraction): > 0 strictly proper, 0 biproper, < 0 improper."""
        if self.is_zero:
            return Fraction(10**9)
        return self._den.degree - self._num.degree

    def commensurate_order(self):
        """Exact base order ``q = gcd`` of every order of ``N`` and ``D`` (Fraction)."""
        from .fopoly import fraction_gcd

        return fraction_gcd([abs(a) for a in self._num.orders + self._den.orders])

    # --- evaluation --------------------------------------------------------------------------
    def __call__(self, s, squeeze=None, warn_infinite=True):
        """``G(s)`` at complex points on the principal branch ``|arg s| <= pi``, vectorised.

        Terms are combined in the log domain (the largest term scaled to 1), so high orders and
        large ``|s|`` neither overflow nor underflow.  Scalar in, complex out.

        Parameters
        ----------
        s : complex or array_like of complex
            Points on the principal sheet.
        squeeze : bool, optional
            python-control's convention: ``False`` gives shape ``(1, 1) + s.shape``, ``True``
            squeezes; ``None`` (default) gives the shape of ``s``.
        warn_infinite : bool
            Accepted for python-control; a pole evaluates to ``inf`` without a warning.
        """
        import numpy as np

        try:
            arr = np.asarray(s, dtype=complex)
        except (TypeError, ValueError):
            raise ParameterError(f"s must be complex numbers, got {s!r}") from None
        if np.isnan(arr).any():  # a NaN point is a caller's bug: say so rather than return NaN (issue 28)
            raise ParameterError(f"s must be complex numbers, got NaN in {s!r}")
        out = _evaluate(self._num, self._den, arr)
        if squeeze is False:
            return out.reshape((1, 1) + arr.shape)
        if squeeze:
            out = np.squeeze(out)
        return complex(out) if out.ndim == 0 else out

    def freqresp(self, omega):
        """``G(j omega)`` for real ``omega`` (rad/s; negative frequencies give the conjugate).

        Parameters
        ----------
        omega : array_like
            Real frequencies in rad/s.
        """
        import numpy as np

        w = np.asarray(omega, dtype=float)
        return _evaluate_axis(self._num, self._den, w)

    def frequency_response(self, omega, name=None, squeeze=None):
        """Exact response as a named ``control.FrequencyResponseData`` (python-control's plots take it).

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s, finite and > 0.
        name : str, optional
            Name of the ``FrequencyResponseData`` (default: the system's name).
        squeeze : bool, optional
            Stored in the result as python-control's ``LTI.frequency_response`` does (it shapes
            what the result unpacks to: ``mag, phase, omega``).
        """
        import control

        from .frequency import check_omega

        w = check_omega(omega)
        return control.FrequencyResponseData(self.freqresp(w), w, name=name or self.name, return_magphase=True,
                                             squeeze=squeeze)

    def phase(self, omega, deg=True):
        """Continuous (unwrapped) phase on a grid, anchored to the exact low-frequency asymptote.

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s, > 0.
        deg : bool
            Degrees (default) or radians.
        """
        from .frequency import continuous_phase

        return continuous_phase(self, omega, deg=deg)

    def dcgain(self, warn_infinite=False):
        """``G(0)`` (the limit ``s -> 0``), a real float: finite, 0, or +-inf for a pole at the origin.

        Real, as python-control's ``dcgain`` of a real system (real coefficients make ``G(0)`` real).

        Parameters
        ----------
        warn_infinite : bool
            Accepted for python-control (an infinite gain is returned without a warning).
        """
        return _limit_at_zero(self).real

    # --- arithmetic --------------------------------------------------------------------------
    def __neg__(self):
        return FOTF.from_quasipolys(-self._num, self._den, self.name)

    def __pos__(self):
        return self

    def __add__(self, other):
        other = _coerce(other)
        if other is NotImplemented:
            return other
        if self._den == other._den:
            return FOTF.from_quasipolys(self._num + other._num, self._den)
        return FOTF.from_quasipolys(self._num * other._den + other._num * self._den, self._den * other._den)

    __radd__ = __add__

    def __sub__(self, other):
        other = _coerce(other)
        return other if other is NotImplemented else self + (-other)

    def __rsub__(self, other):
        other = _coerce(other)
        return other if other is NotImplemented else other + (-self)

    def __mul__(self, other):
        other = _coerce(other)
        if other is NotImplemented:
            return other
        return FOTF.from_quasipolys(self._num * other._num, self._den * other._den)

    __rmul__ = __mul__

    def __truediv__(self, other):
        other = _coerce(other)
        if other is NotImplemented:
            return other
        if other.is_zero:
            raise ParameterError("division by a zero system")
        return FOTF.from_quasipolys(self._num * other._den, self._den * other._num)

    def __rtruediv__(self, other):
        other = _coerce(other)
        return other if other is NotImplemented else other / self

    def __pow__(self, k):
        """Integer powers of any system; rational powers of a monomial ``c s^a`` (``c > 0``)."""
        q = exact_value(k, "exponent")
        if q.denominator == 1:
            n = int(q)
            if abs(n) > 64:
                raise ParameterError(f"exponent must be an integer in [-64, 64], got {n}")
            result = FOTF.from_quasipolys(QuasiPoly.from_terms([(0, 0, 1.0)]), QuasiPoly.from_terms([(0, 0, 1.0)]))
            base = self if n >= 0 else 1 / self
            for _ in range(abs(n)):
                result = result * base
            return result
        if not self.is_monomial:
            raise ParameterError(f"only a monomial c s^a takes a fractional power, got ({self})^{q}")
        (a, L, c), (b, M, d) = self._num.terms[0], self._den.terms[0]
        ratio = c / d
        if ratio <= 0:
            raise ParameterError(f"a fractional power needs a positive coefficient, got ({self})^{q}")
        return FOTF.from_quasipolys(QuasiPoly.from_terms([((a - b) * q, (L - M) * q, ratio ** float(q))]),
                          QuasiPoly.from_terms([(0, 0, 1.0)]))

    def feedback(self, other=1, sign=-1, **kwargs):
        """Closed loop ``G / (1 - sign G H)`` (negative feedback by default), exactly.

        Parameters
        ----------
        other : FOTF, str, number or python-control system
            The feedback path ``H`` (default 1).
        sign : {-1, 1}
            -1 negative feedback (default), +1 positive.
        **kwargs
            ``name=`` of the closed loop (``control.feedback(G, H, name=...)`` passes it).
        """
        loop = feedback(self, other, sign)
        loop.update_names(**kwargs)
        return loop

    # --- text --------------------------------------------------------------------------------
    def __str__(self):
        L = self.delay
        lead = f"exp(-{_text(L)}s) * " if L != 0 else ""
        return f"{lead}({self.num_nodelay}) / ({self._den})"

    def __repr__(self):
        return f"fotf({str(self._num)!r}, {str(self._den)!r})"

    def _repr_latex_(self):
        """LaTeX of ``N(s)/D(s)`` for notebooks, as python-control's ``TransferFunction`` has."""
        return f"$$\\dfrac{{{_latex_poly(self._num)}}}{{{_latex_poly(self._den)}}}$$"

    # --- analyses (implemented in their own modules) -----------------------------------------
    def poles(self):
        """Poles on the principal sheet (commensurate orders; Matignon's ``w = s^q``), by real part."""
        from .roots import system_roots

        cache = self.__dict__.setdefault("_cache", {})
        if "poles" not in cache:
            cache["poles"] = roots_or_not_implemented(system_roots, self._den, "den", self)
        return cache["poles"].copy()

    def zeros(self):
        """Zeros on the principal sheet of the delay-free numerator (commensurate orders)."""
        from .roots import system_roots

        return roots_or_not_implemented(system_roots, self.num_nodelay, "num", self)

    def stability(self):
        """Full verdict of the denominator: :class:`~foanalysis.systems.roots.SystemStability` (cached)."""
        from .roots import system_stability

        cache = self.__dict__.setdefault("_cache", {})
        if "stability" not in cache:
            try:
                cache["stability"] = system_stability(self)
            except ParameterError:
                # the argument principle cannot grid every delayed axis; a family with a known
                # exact bound is still decided (issue 28: s^0.1 + exp(-2.98s))
                from .roots import SystemStability
                from .stability import delayed_two_term_stability

                r = delayed_two_term_stability(self._den)
                if r is None:
                    raise
                cache["stability"] = SystemStability(r["stable"], "delay bound (s^alpha + a exp(-tau s))",
                                                     r["n_unstable"], r)
        return cache["stability"]

    def is_stable(self):
        """True when ``D`` has no zero in ``|arg s| <= pi/2`` (Matignon + argument principle)."""
        return self.stability().stable

    def approximate(self, method="oustaloup", band=(1e-2, 1e3), order=5, **kw):
        """Integer-order python-control ``StateSpace`` with each ``s^a`` replaced by its filter.

        See :func:`foanalysis.approx.realise.approximate`; ``.approximation(...)`` returns the
        full result (zeros, poles, gain, the error against the exact response).

        Parameters
        ----------
        method : {"oustaloup", "refined_oustaloup", "cfe", "matsuda", "carlson"}
            The filter of each ``s^a``.
        band : (float, float)
            Filter band ``(wb, wh)`` in rad/s.
        order : int
            ``N``: ``2N+1`` zero/pole pairs per fractional power.
        **kw
            Passed on to :func:`~foanalysis.approx.realise.approximate` (``b``, ``d``, ``pade``,
            ``rolloff`` for an improper system);
            the deprecated ``wb``, ``wh``, ``N`` are still taken, with a DeprecationWarning.
        """
        return self.approximation(method, band, order, **kw).ss

    def discretise(self, dt, method="oustaloup-bilinear", order=5, band=None, **kw):
        """Discrete-time python-control ``StateSpace`` (``dt`` set), see :func:`foanalysis.approx.discretise.discretisation`.

        Parameters
        ----------
        dt : float
            Sample time in s.
        method : str
            One of ``foanalysis.approx.discretise.DISCRETE_METHODS``.
        order : int
            Oustaloup ``N`` (indirect) or the CFE/series order (direct).
        band : (float, float), optional
            Band in rad/s below Nyquist ``pi/dt``.
        **kw
            ``prewarp``, ``rolloff``.
        """
        from ..approx.discretise import discretise

        return discretise(self, dt, method=method, order=order, band=band, **kw)

    def approximation(self, method="oustaloup", band=(1e-2, 1e3), order=5, **kw):
        """:class:`~foanalysis.approx.realise.Approximation` of this system.

        Parameters
        ----------
        method : {"oustaloup", "refined_oustaloup", "cfe", "matsuda", "carlson"}
            The filter of each ``s^a``.
        band : (float, float)
            Filter band ``(wb, wh)`` in rad/s.
        order : int
            ``N``: ``2N+1`` zero/pole pairs per fractional power.
        **kw
            Passed on to :func:`~foanalysis.approx.realise.approximate`; the deprecated ``wb``,
            ``wh`` (band edges) and ``N`` (order) are still taken, with a DeprecationWarning.
        """
        from ..approx.realise import approximate
        from ..approx.oustaloup import DEFAULT_ORDER
        from ..deprecation import oustaloup_settings

        # the old spellings wb=, wh=, N= keep working with a DeprecationWarning (README, issue 28)
        band, order = oustaloup_settings(band, order, "FOTF.approximate", kw.pop("wb", None), kw.pop("wh", None),
                                         kw.pop("N", None), default_order=DEFAULT_ORDER)
        return approximate(self, method=method, band=band, order=order, **kw)

    def step_response(self, t, method="auto", ic=None, ic_form="caputo", tol=None):
        """Unit-step response at times ``t``; unpacks as ``t, y``.

        ``method``: "auto" (default: "exact" where its error estimate meets ``tol``, else
        "lubich3"; the choice in ``.method_choice``), "fast"/"gl" (Grunwald-Letnikov, first order,
        the paper's scheme), "lubich1|2|3" (convolution quadrature of order 1-3), "exact" (inverse
        Laplace, ~1e-14, any times >= 0); every result carries ``.error_estimate`` and
        ``.within_tol``.  ``ic``: initial conditions, Caputo (``y(0), y'(0)``) or with
        ``ic_form="rl"`` Riemann-Liouville (see :func:`foanalysis.time.responses.system_response`).

        Parameters
        ----------
        t : array_like
            Times in s (uniform from 0 for the stepping methods, any times >= 0 for "exact").
        method : str
            "auto", "fast"/"gl", "recursive", "lubich1"-"lubich3" or "exact".
        ic : sequence of float, optional
            Initial conditions (zero when omitted).
        ic_form : {"caputo", "rl"}
            How ``ic`` is read: Caputo values ``y(0), y'(0), ...`` or Riemann-Liouville.
        tol : float, optional
            Relative tolerance of the error estimate; given, it chooses the step of a stepping
            method (default: judged against 1e-8, the grid's step).
        """
        from ..time.responses import system_response

        return system_response(self, t, "step", method=method, ic=ic, ic_form=ic_form, tol=tol)

    def impulse_response(self, t, method="auto", ic=None, ic_form="caputo", tol=None):
        """Impulse response (strictly proper systems) at times ``t``; unpacks as ``t, y``.

        Parameters
        ----------
        t : array_like
            Times in s.
        method : str
            As in :meth:`step_response`.
        ic : sequence of float, optional
            Initial conditions.
        ic_form : {"caputo", "rl"}
            How ``ic`` is read.
        tol : float, optional
            As in :meth:`step_response`.
        """
        from ..time.responses import system_response

        return system_response(self, t, "impulse", method=method, ic=ic, ic_form=ic_form, tol=tol)

    def forced_response(self, t, u, method="auto", ic=None, ic_form="caputo", tol=None):
        """Response to input samples ``u`` on a uniform grid ``t``; unpacks as ``t, y``.

        Parameters
        ----------
        t : array_like
            Uniform times in s starting at 0.
        u : array_like
            Input samples ``u(t_n)``, same length as ``t``.
        method : str
            As in :meth:`step_response` ("auto" is "lubich3" here; "exact" only for ``u = 0``).
        ic : sequence of float, optional
            Initial conditions.
        ic_form : {"caputo", "rl"}
            How ``ic`` is read.
        tol : float, optional
            Relative tolerance the error estimate is judged against (default 1e-8).
        """
        from ..time.responses import system_response

        return system_response(self, t, "forced", u=u, method=method, ic=ic, ic_form=ic_form, tol=tol)

    def margins(self, omega_range=None):
        """:func:`foanalysis.analysis.margins.stability_margins` of this open loop.

        Parameters
        ----------
        omega_range : (float, float), optional
            Frequencies searched, rad/s (default: the corners widened by 3 decades).
        """
        from ..analysis.margins import stability_margins

        return stability_margins(self, omega_range=omega_range)

    def to_control(self):
        """The python-control ``TransferFunction`` of an integer-order, delay-free system."""
        import control
        import numpy as np

        if not self.is_integer_order or self._num.has_delay or self._den.has_delay:
            raise ParameterError(f"{self} has fractional orders or delays: use .approximate() for a "
                                 "python-control system")

        def coefs(p):
            n = int(p.degree)
            c = np.zeros(n + 1)
            for a, _, v in p.terms:
                c[n - int(a)] = v
            return c

        return control.tf(coefs(self._num), coefs(self._den))


fotf = FOTF
install()  # an FOTF is a control.TransferFunction once python-control is imported (citizen.py)


def _text(x):
    from .fopoly import order_text

    return order_text(x)


def _latex_poly(p):
    """LaTeX of a quasi-polynomial, terms as stored (descending order): ``0.8 s^{2.2} + e^{-0.3 s}``."""
    from .quasipoly import number_text

    if p.is_zero:
        return "0"
    parts = []
    for a, L, c in p.terms:
        factors = []
        if a != 0:
            factors.append("s" if a == 1 else f"s^{{{_text(a)}}}")
        if L != 0:
            factors.append(f"e^{{-{_text(L)} s}}")
        mag = abs(c)
        head = number_text(mag) if (mag != 1.0 or not factors) else ""
        if "e" in head:
            mant, exp = head.split("e")
            head = f"{mant} \\times 10^{{{int(exp)}}}"
        parts.append(("-" if c < 0 else "+", " ".join(([head] if head else []) + factors)))
    first_sign, first = parts[0]
    text = ("-" if first_sign == "-" else "") + first
    return text + "".join(f" {sg} {b}" for sg, b in parts[1:])


def as_fotf(value, name="system"):
    """``value`` as an :class:`FOTF` (numbers, strings, FOPoly, QuasiPoly, python-control systems).

    Parameters
    ----------
    value : FOTF, str, real number, FOPoly, QuasiPoly or python-control system
        What to convert.
    name : str
        The parameter name used in the error message.
    """
    g = _coerce(value)
    if g is NotImplemented:
        raise ParameterError(f"{name} must be a system (FOTF, string, real number or python-control "
                             f"system), got {type(value).__name__}")
    return g


def _coerce(value):
    from .fopoly import FOPoly

    one = QuasiPoly.from_terms([(0, 0, 1.0)])
    if isinstance(value, FOTF):
        return value
    if isinstance(value, bool):
        return NotImplemented
    if isinstance(value, numbers.Real):
        c = float(value)
        if not math.isfinite(c):
            raise ParameterError(f"a constant gain must be finite, got {c}")
        return FOTF.from_quasipolys(QuasiPoly.from_terms([(0, 0, c)]), one)
    if isinstance(value, numbers.Complex):
        raise ParameterError(f"systems have real coefficients, got the complex number {value}")
    if isinstance(value, str):
        from .parse import parse_system

        return parse_system(value)
    if isinstance(value, FOPoly):
        return FOTF.from_quasipolys(QuasiPoly.from_fopoly(value), one)
    if isinstance(value, QuasiPoly):
        return FOTF.from_quasipolys(value, one)
    mod = type(value).__module__ or ""
    if mod.startswith("control"):
        return FOTF.from_control(value)
    return NotImplemented


def feedback(sys1, sys2=1, sign=-1):
    """Closed loop ``sys1 / (1 - sign sys1 sys2)`` (python-control's convention), exactly.

    ``N_1 D_2 / (D_1 D_2 - sign N_1 N_2)``; delays in the loop stay exact in the denominator.

    Parameters
    ----------
    sys1, sys2 : FOTF, string, number or python-control system
    sign : {-1, 1}
        -1 negative feedback (default), +1 positive feedback.
    """
    if sign not in (-1, 1):
        raise ParameterError(f"sign must be -1 or +1, got {sign!r}")
    g, h = as_fotf(sys1, "sys1"), as_fotf(sys2, "sys2")
    den = g._den * h._den + (g._num * h._num) * float(-sign)
    return FOTF.from_quasipolys(g._num * h._den, den)


def series(*systems):
    """Product ``sys1 sys2 ...`` (series connection).

    Parameters
    ----------
    *systems : FOTF, str, number or python-control system
        At least one.
    """
    return _fold(operator.mul, systems, "series")


def parallel(*systems):
    """Sum ``sys1 + sys2 + ...`` (parallel connection).

    Parameters
    ----------
    *systems : FOTF, str, number or python-control system
        At least one.
    """
    return _fold(operator.add, systems, "parallel")


def _fold(op, systems, name):
    """``op(op(sys1, sys2), sys3) ...`` over FOTFs: the one loop of series and parallel."""
    if not systems:
        raise ParameterError(f"{name} needs at least one system")
    return functools.reduce(op, (as_fotf(s) for s in systems))


# --- exact evaluation ----------------------------------------------------------------------------
def _evaluate(num, den, s):
    """``N(s)/D(s)`` with both scaled by the largest term (log domain), any complex ``s``."""
    import numpy as np

    out = np.empty(s.shape, dtype=complex)
    if num.is_zero:
        out[...] = 0.0
        return out
    zero = s == 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        logs = np.log(np.where(zero, 1.0, s))
        en, sn = num.log_terms(logs, s)
        ed, sd = den.log_terms(logs, s)
        m = np.maximum(en.real.max(axis=0), ed.real.max(axis=0))
        n = (sn * np.exp(en - m)).sum(axis=0)
        d = (sd * np.exp(ed - m)).sum(axis=0)
        out[...] = n / d
    if zero.any():
        g = FOTF.from_quasipolys(num, den)
        out[zero] = _limit_at_zero(g)
    return out


def _evaluate_axis(num, den, w):
    """``N(j w)/D(j w)`` for real ``w``: one real exp per term and point, delays as phases."""
    import numpy as np

    if num.is_zero:
        return np.zeros(w.shape, dtype=complex)
    absw = np.abs(w)
    neg = w < 0
    zero = absw == 0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        logw = np.log(np.where(zero, 1.0, absw))

        def parts(p):
            a = np.array([float(x) for x in p.orders])[:, None]
            L = np.array([float(x) for x in p.delays])[:, None]
            c = np.array(p.coefficients)[:, None]
            logmag = np.log(np.abs(c)) + a * logw
            rot = np.sign(c) * np.exp(1j * a * (math.pi / 2))  # (j)^a on the principal branch
            return logmag, rot, L

        ln, rn, Ln = parts(num)
        ld, rd, Ld = parts(den)
        m = np.maximum(ln.max(axis=0), ld.max(axis=0))
        tn = np.exp(ln - m) * rn
        td = np.exp(ld - m) * rd
        if Ln.any():
            tn = tn * np.exp(-1j * Ln * absw)
        if Ld.any():
            td = td * np.exp(-1j * Ld * absw)
        out = tn.sum(axis=0) / td.sum(axis=0)
    out = np.where(neg, np.conj(out), out)
    if zero.any():
        out[zero] = _limit_at_zero(FOTF.from_quasipolys(num, den))
    return out


def _limit_at_zero(g):
    """``lim_{s -> 0} G(s)`` from the lowest-order terms (delays tend to 1)."""
    def low(p):
        a0 = min(p.orders)
        return a0, sum(c for a, _, c in p.terms if a == a0)

    if g.is_zero:
        return 0j
    an, cn = low(g._num)
    ad, cd = low(g._den)
    if cd == 0.0 or cn == 0.0:
        # the lowest-order terms cancel at s = 0 (e.g. 1 - exp(-s)): take the next-order limit
        raise ParameterError(f"G(0) of {g} is not determined by its lowest-order terms (they cancel at "
                             "s = 0)")
    if an > ad:
        return 0j
    if an < ad:
        return complex(math.copysign(math.inf, cn / cd), 0.0)
    return complex(cn / cd, 0.0)

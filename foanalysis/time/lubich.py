"""Lubich's fractional linear multistep methods (convolution quadrature) of order 1, 2, 3.

``D^alpha y(t_n) ~ h^-alpha sum_j w_j y_{n-j}`` with ``w_j`` the coefficients of ``delta_p(z)^alpha``,
``delta_p(z) = sum_{i=1}^p (1 - z)^i / i`` the generating polynomial of BDF-p (Lubich 1986):

* ``delta_1 = 1 - z``: the Grunwald-Letnikov weights of eq. 2 (:func:`foanalysis.time.weights.gl_weights`);
* ``delta_2 = (3/2) (1 - z)(1 - z/3)``;
* ``delta_3 = (11/6) (1 - z)(1 - z/z_1)(1 - z/z_2)``, ``z_{1,2} = (7 +- i sqrt 39)/4``;

so ``delta_p^alpha`` is a product of binomial series ``(1 - z/r)^alpha`` whose coefficients are the GL
weights scaled by ``r^-i``: one kernel, convolved by FFT.

For an LTI system ``num(s)/den(s)`` the scheme is convolution quadrature of the transfer function:
``Y(z) = G(delta_p(z)/h) F(z)`` with ``y_0`` the initial value and ``F`` the input samples ``n >= 1``,
solved as the lower-triangular Toeplitz system ``A * y = B * f`` by the fast solver of
:mod:`foanalysis.time.gl`.  A step (an input that jumps at t = 0) would cut BDF-2/3 back to first
order; the correction of Jin, Lazarov & Zhou (2017, SIAM J. Sci. Comput. 39, A3129) restores order p:
the first ``p - 1`` input samples get ``a_j u(0)`` added, ``a = (1/2)`` for p = 2 and
``(11/12, -5/12)`` for p = 3, the coefficients that make
``delta_p(z) (z/(1 - z) + sum_j a_j z^j) = 1 + O((1 - z)^p)`` (a test checks this identity with sympy).
A ramp start ``u'(0) != 0`` cuts BDF-3 back to second order as well (issue 28: measured 2.0 on
``1/(s^0.5 + 1)`` with ``u = t`` and ``u = sin t``): its identity
``delta_3(z)^2 (z/(1 - z)^2 + b_1 z) = 1 + O((1 - z)^3)`` needs ``b_1 = 1/12`` (``b = ()`` for p <= 2;
the ``t^2`` term and higher need nothing, a test checks both with sympy), so :func:`lubich_solve` also
adds ``b_1 (u_1 - u_0)`` to the first sample.  ``u_1 - u_0 = h u'(0) + h^2 u''(0)/2 + ...``: its error
is a multiple of ``z`` of size h^2, which ``delta_3^3`` (the ``t^2`` term's identity) turns into
``O((1 - z)^3)``, so order 3 holds, and the estimate is causal (the online kernel applies it at its
first step, and stays equal to this offline solve).  With both corrections the order is p for inputs
smooth on ``[0, t]``.  ``simulate_loop``'s external inputs and delayed systems (``time.delayed``)
carry the step correction alone: there BDF-3 stays second order for inputs with ``u'(0) != 0``.
"""
import numpy as np

from ..deprecation import renamed_kwargs
from ..errors import ParameterError, check_int
from ..systems.fopoly import parse_fo_poly
from .weights import lubich_weights, system_sequence

__all__ = ["lubich_weights", "lubich_system_sequence", "lubich_solve", "STARTING_CORRECTION", "SLOPE_CORRECTION",
           "ORDERS"]

ORDERS = (1, 2, 3)
# Jin, Lazarov & Zhou (2017), Table 1: a_j^{(k)} for the f(0) term, j = 1..k-1.
STARTING_CORRECTION = {1: (), 2: (0.5,), 3: (11.0 / 12.0, -5.0 / 12.0)}
# b_j of the h u'(0) term, j = 1..: from the identity of the module docstring (JLZ 2017 give the same).
SLOPE_CORRECTION = {1: (), 2: (), 3: (1.0 / 12.0,)}


@renamed_kwargs(h="dt")
def lubich_system_sequence(poly, n, dt, order):
    """``sum_k a_k dt^-alpha_k w_i^{(alpha_k)}``, i < n: the Toeplitz column of a pseudo-polynomial
    (``h``: deprecated keyword of the step ``dt``).

    Parameters
    ----------
    poly : str or FOPoly
        The pseudo-polynomial.
    n : int
        Length of the column.
    dt : float
        Step in s, > 0.
    order : {1, 2, 3}
        BDF order of the convolution quadrature.
    """
    p = parse_fo_poly(poly)
    return system_sequence([(c, float(o)) for o, c in p.terms], n, dt, f"lubich{order}")[0]


@renamed_kwargs(h="dt")
def lubich_solve(num, den, u, dt, order):
    """Samples ``y_1 .. y_M`` of ``num/den`` driven by ``u_0 .. u_M`` (``u_0`` the value at t = 0+), step ``dt``.

    Convolution quadrature with the starting corrections of the module docstring (the step
    ``u(0)`` and, for order 3, the slope ``u'(0)``); ``y_0`` is not computed here (it is the
    initial value).

    Parameters
    ----------
    num, den : str or FOPoly
        Numerator and denominator pseudo-polynomials.
    u : array_like
        Input samples ``u_0 .. u_M``.
    dt : float
        Step in s, > 0.
    order : {1, 2, 3}
        BDF order of the convolution quadrature.
    """
    order = check_int("order", order, lo=1, hi=3)
    u = np.asarray(u, dtype=float)
    m = u.size - 1
    if m < 1:
        raise ParameterError("a Lubich scheme needs at least 2 samples")
    f = u[1:].copy()
    for j, a in enumerate(STARTING_CORRECTION[order], start=1):
        if j <= m:
            f[j - 1] += a * u[0]
    if SLOPE_CORRECTION[order]:
        slope = u[1] - u[0]  # h u'(0) + O(h^2), enough for order 3 (module docstring)
        for j, b in enumerate(SLOPE_CORRECTION[order], start=1):
            if j <= m:
                f[j - 1] += b * slope
    from .sections import realise, solve_realisation

    # the cascade of low-order sections in s^q, not the expanded denominator (foanalysis.time.sections)
    return solve_realisation(realise(parse_fo_poly(num), parse_fo_poly(den), dt=dt, scheme=f"lubich{order}"), f, dt,
                             f"lubich{order}")

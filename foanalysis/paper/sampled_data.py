"""Exact sampled-data stability of the adaptive impedance loop (eq. 10-11) and the bound on sigma.

Model (reference ``method="zoh"``, the loop the paper's eq. 12-17 assume)
------------------------------------------------------------------------
Sign convention: ``e_f = f_e - f_d`` (measured minus desired), a spring environment
``f_e = -k_e e`` under ideal position tracking (the paper's hierarchical separation) and
``c = f_d - f_e = -e_f``.  The filter of eq. 10 with ``M = m_d / beta`` and
``B = b_d / (beta (1 - beta))`` is::

    M e'' + B (e' + rho) = e_f,

and the adaptive law as eq. 11 prints it (``update="previous"``)::

    rho_k = rho_{k-1} + sigma beta (1 - beta) c_{k-1} / b_d = rho_{k-1} + (sigma / B) c_{k-1}.

With ``update="current"`` the law uses ``c_k`` instead (no one-sample delay).  The force error
and ``rho`` are held over each period ``T`` (zero-order hold; the argument ``dt`` of the
functions, the toolkit's one name for a sample period) and the filter is integrated
exactly (matrix exponential), so the loop is a linear autonomous discrete system; a constant
``f_d`` only shifts its equilibrium.  Its state is ``x_k = (e_k, e'_k, r_k)`` with ``r_k`` the
value of ``rho`` that is already known at sample k (``rho_k`` for "previous", ``rho_{k-1}`` for
"current").  This is a negative feedback: near ``sigma = 0`` the integrator eigenvalue sits at
``z = 1 - sigma``, so the opposite sign of eq. 11 (``sigma < 0`` here) is unstable for every
``|sigma| > 0``.

Other discretisations of the filter (the adaptive law is discrete already) replace its exact
ZOH equivalent ``H_d(z)`` by ``H(w(z))`` with ``H(s) = 1 / (M s^2 + B s)`` and ``w`` the Tustin,
backward-Euler or forward-Euler map.  Every variant has the cubic characteristic polynomial::

    P(z) = (z - 1)^2 q(z) + k_e N(z) ((z - 1) + sigma d(z)),   H_d = N / ((z - 1) q),

with ``d(z) = 1`` ("previous") or ``d(z) = z`` ("current"); it is affine in sigma, so the exact
critical sigma is found from the Schur-Cohn (Jury) boundary conditions: a real root crossing
``z = -1`` (linear in sigma) or a complex pair crossing the unit circle (quadratic in sigma).

Relation to the paper's approximation ``S(s) = sum_{n>=1} e^{-nTs} ~ (1 - Ts) / (Ts)``:
``S = 1 / (z - 1)`` at ``z = e^{Ts}``, and ``(1 - Ts)/(Ts)`` is ``1 / (z - 1)`` under the
backward-Euler map ``z^{-1} = 1 - Ts`` (the Laurent series is ``1/(Ts) - 1/2 + Ts/12 - ...``;
backward Euler has ``-1`` where the truth has ``-1/2``; Tustin reproduces ``-1/2``, forward
Euler keeps only ``1/(Ts)``).  The characteristic polynomial of eq. 17 (corrected) is exactly
that of ``method="backward_euler", update="previous"`` written in ``w = (z - 1)/(T z)``;
:func:`foanalysis.paper.regions.s_domain_bounds` gives the Routh bounds of the three continuous approximations.
"""
import numpy as np

from .bounds import check_loop_params
from ..deprecation import renamed_kwargs
from ..errors import ParameterError, broadcast_shape, check_array

__all__ = [
    "METHODS",
    "SIGMA_MAX",
    "UPDATES",
    "zoh_matrices",
    "state_matrix",
    "characteristic_polynomial",
    "spectral_radius",
    "critical_sigma",
    "validate_model_args",
    "mass_damping",
]

METHODS = ("zoh", "tustin", "backward_euler", "forward_euler")
# Crossings are searched up to here.  sigma = 1 already moves rho by the whole force error / B
# per sample; far above, Tustin with the current-sample law tends to a marginal double root at
# z = -1 and the location of a crossing is decided by rounding.
SIGMA_MAX = 1e6
UPDATES = ("previous", "current")


@renamed_kwargs(T="dt")
def validate_model_args(beta, dt, m_d, b_d, k_e, sigma=None, method="zoh", update="previous"):
    """Validate and convert the model parameters; return float arrays (sigma first if given).

    Parameters
    ----------
    beta : float or array_like
        Percentage factor of eq. 9, ``alpha - 1``, in (0, 1).
    dt, m_d, b_d, k_e : float or array_like
        Sample period (s), desired mass, desired damping (N s/m), environment stiffness (N/m), > 0.
    sigma : float or array_like, optional
        Update rate, any real (checked finite).
    method : {"zoh", "tustin", "backward_euler", "forward_euler"}
        Discretisation of the eq. 10 filter ("zoh" is exact).
    update : {"previous", "current"}
        Force error sample in the adaptive law (eq. 11 prints "previous").

    Raises
    ------
    ParameterError
        ``beta`` outside (0, 1), ``dt``, ``m_d``, ``b_d`` or ``k_e`` not > 0, a NaN/inf anywhere,
        shapes that do not broadcast together, or an unknown ``method``/``update``.
    """
    if method not in METHODS:
        raise ParameterError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if update not in UPDATES:
        raise ParameterError(f"update must be one of {', '.join(UPDATES)}, got {update!r}")
    out = check_loop_params(beta, dt, m_d, b_d, k_e)
    if sigma is not None:
        out.insert(0, check_array("sigma", sigma))
    names = ("sigma",) * (sigma is not None) + ("beta", "dt", "m_d", "b_d", "k_e")
    broadcast_shape(**dict(zip(names, out)))
    return out


def mass_damping(beta, m_d, b_d):
    """Effective mass and damping of the eq. 10 filter: ``M = m_d / beta``, ``B = b_d / (beta (1 - beta))``.

    Parameters
    ----------
    beta : float or ndarray
        ``alpha - 1`` (eq. 9), in (0, 1); not validated here (callers validate once).
    m_d, b_d : float or ndarray
        Desired mass and damping.

    Returns
    -------
    tuple
        ``(M, B)``, broadcast.
    """
    return m_d / beta, b_d / (beta * (1.0 - beta))


def _phi_series(x, kind):
    """phi functions of the exact ZOH integral, accurate also for small x = (B/M) T.

    kind 1: (1 - e^{-x}) / x;  kind 2: (x - 1 + e^{-x}) / x^2;  kind 3: (1 - (1 + x) e^{-x}) / x^2.
    The direct formulas lose about eps / x^2 to cancellation, so below x = 1e-2 a Taylor
    series (error < x^8 / 8!) replaces them.
    """
    x = np.asarray(x, dtype=float)
    small = x < 1e-2
    xs = np.where(small, x, 0.0)
    xl = np.where(small, 1.0, x)
    n = np.arange(0, 9)
    fact = np.cumprod(np.r_[1.0, np.arange(1, 12)])  # fact[k] = k!
    powers = xs[..., None] ** n
    sign = (-1.0) ** n
    if kind == 1:
        direct = -np.expm1(-xl) / xl
        series = np.sum(sign * powers / fact[n + 1], axis=-1)
    elif kind == 2:
        direct = (xl + np.expm1(-xl)) / xl**2
        series = np.sum(sign * powers / fact[n + 2], axis=-1)
    else:
        direct = (-np.expm1(-xl) - xl * np.exp(-xl)) / xl**2
        # 1 - (1 + x) e^{-x} = sum_{k>=2} (-1)^k (k - 1) x^k / k!
        k = n + 2
        series = np.sum(sign * (k - 1) * powers / fact[k], axis=-1)
    return np.where(small, series, direct)


@renamed_kwargs(T="dt")
def zoh_matrices(beta, dt, m_d, b_d):
    """Exact ZOH discretisation of the eq. 10 filter ``M e'' + B e' = u`` over one period.

    Returns ``(Phi, Gamma)`` with shapes ``(..., 2, 2)`` and ``(..., 2)`` such that
    ``(e, e')_{k+1} = Phi (e, e')_k + Gamma u_k`` for ``u`` held constant on ``[kT, (k+1)T)``;
    ``Phi = expm(A T)``, ``Gamma = int_0^T expm(A t) dt b`` with ``A = [[0, 1], [0, -B/M]]``,
    ``b = (0, 1/M)``, in closed form (vectorised over broadcast parameters).

    Parameters
    ----------
    beta : float or array_like
        Percentage factor of eq. 9, ``alpha - 1``, in (0, 1).
    dt, m_d, b_d : float or array_like
        Sample period (s), desired mass, desired damping (N s/m), > 0.
    """
    beta, T, m_d, b_d = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (beta, dt, m_d, b_d)))
    M, B = mass_damping(beta, m_d, b_d)
    x = B / M * T
    f1 = _phi_series(x, 1)
    Phi = np.zeros(x.shape + (2, 2))
    Phi[..., 0, 0] = 1.0
    Phi[..., 0, 1] = T * f1
    Phi[..., 1, 1] = np.exp(-x)
    Gamma = np.stack([T**2 * _phi_series(x, 2) / M, T * f1 / M], axis=-1)
    return Phi, Gamma


@renamed_kwargs(T="dt")
def state_matrix(sigma, beta, dt, m_d, b_d, k_e, update="previous"):
    """Discrete state matrix of the exact ZOH loop, shape ``(..., 3, 3)`` (eq. 10-11).

    State ``x_k = (e_k, e'_k, r_k)``: ``u_k = -k_e (1 + sigma [update == "current"]) e_k - B r_k``,
    ``(e, e')_{k+1} = Phi (e, e')_k + Gamma u_k``, ``r_{k+1} = r_k + (sigma / B) k_e e_k``.

    Paper: eq. 10, eq. 11

    Parameters
    ----------
    sigma, beta, dt, m_d, b_d, k_e : float or array_like
        Broadcast together; validated (``dt`` is the sample period, the paper's ``T``).
    update : {"previous", "current"}
        Force error sample used by the adaptive law (eq. 11 prints "previous").
    """
    sigma, beta, T, m_d, b_d, k_e = np.broadcast_arrays(
        *validate_model_args(beta, dt, m_d, b_d, k_e, sigma=check_array("sigma", sigma), update=update)
    )
    M, B = mass_damping(beta, m_d, b_d)
    Phi, Gamma = zoh_matrices(beta, T, m_d, b_d)
    kp = k_e * (1.0 + sigma) if update == "current" else k_e
    A = np.zeros(sigma.shape + (3, 3))
    A[..., :2, :2] = Phi
    A[..., :2, 0] -= Gamma * kp[..., None]
    A[..., :2, 2] = -Gamma * B[..., None]
    A[..., 2, 0] = sigma * k_e / B
    A[..., 2, 2] = 1.0
    return A


def _filter_parts(method, beta, T, m_d, b_d):
    """Filter ``H_d = N / ((z - 1) q)`` written in ``y = z - 1``.

    Returns ``(q1, q_at_1), (N2, N1, N0)`` with ``q = q1 y + q_at_1`` and
    ``N = N2 y^2 + N1 y + N0``.  Working in ``y`` keeps every coefficient at its natural scale
    (``q(1) ~ T``, ``N(1) ~ T^2``): in z the loop's roots cluster near 1 for small T and the
    z-coefficients cancel to leading order.
    """
    M, B = mass_damping(beta, m_d, b_d)
    zero = np.zeros_like(M)
    T2 = T**2
    if method == "zoh":
        # ZOH equivalent of 1/(s (M s + B)): N(z) = T^2 (f2 z + f3) / M, q(z) = z - e^{-x}
        x = B / M * T
        q = (np.ones_like(M), -np.expm1(-x))
        N = (zero, T2 * _phi_series(x, 2) / M, T2 * _phi_series(x, 1) / M)  # f2 + f3 = f1
    elif method == "forward_euler":  # s -> (z - 1)/T: H = T^2 / ((z-1)(M (z-1) + B T))
        q = (M, B * T)
        N = (zero, zero, T2 + zero)
    elif method == "backward_euler":  # s -> (z - 1)/(T z): H = T^2 z^2 / ((z-1)((M + BT) z - M))
        q = (M + B * T, B * T)
        N = (T2 + zero, 2 * T2 + zero, T2 + zero)
    else:  # tustin, s -> (2/T)(z-1)/(z+1): H = T^2 (z+1)^2 / (2 (z-1)(2M (z-1) + BT (z+1)))
        q = (2.0 * (2.0 * M + B * T), 4.0 * B * T)
        N = (T2 + zero, 4 * T2 + zero, 4 * T2 + zero)
    return q, N


def _poly_parts(method, update, beta, T, m_d, b_d, k_e):
    """``P0, P1`` as y-coefficients ``(b3, b2, b1, b0)`` with ``P = P0 + sigma P1``, ``y = z - 1``.

    ``P = y^2 q(y) + k_e N(y) (y + sigma d)``, ``d = 1`` ("previous") or ``1 + y`` ("current").
    """
    (q1, qa), (N2, N1, N0) = _filter_parts(method, beta, T, m_d, b_d)
    k2, k1, k0 = k_e * N2, k_e * N1, k_e * N0
    zero = np.zeros_like(k0)
    P0 = (q1 + k2, qa + k1, k0, zero)
    if update == "previous":
        P1 = (zero, k2, k1, k0)
    else:
        P1 = (k2, k2 + k1, k1 + k0, k0)
    return P0, P1


def _y_coefficients(sigma, beta, T, m_d, b_d, k_e, method, update):
    sigma, beta, T, m_d, b_d, k_e = np.broadcast_arrays(
        *validate_model_args(beta, T, m_d, b_d, k_e, sigma=check_array("sigma", sigma), method=method, update=update)
    )
    P0, P1 = _poly_parts(method, update, beta, T, m_d, b_d, k_e)
    return np.stack([a + sigma * b for a, b in zip(P0, P1)], axis=-1)


@renamed_kwargs(T="dt")
def characteristic_polynomial(sigma, beta, dt, m_d, b_d, k_e, method="zoh", update="previous"):
    """Coefficients ``(c3, c2, c1, c0)`` of the loop's characteristic polynomial in z, shape ``(..., 4)``.

    ``P(z) = (z - 1)^2 q(z) + k_e N(z) ((z - 1) + sigma d(z))`` (see the module docstring);
    the scale is arbitrary (``c3 = 1`` for "zoh").

    Paper: eq. 10, eq. 11

    Parameters
    ----------
    sigma : float or array_like
        Update rate of eq. 11.
    beta : float or array_like
        Percentage factor of eq. 9, ``alpha - 1``, in (0, 1).
    dt, m_d, b_d, k_e : float or array_like
        Sample period (s), desired mass, desired damping (N s/m), environment stiffness (N/m), > 0.
    method : {"zoh", "tustin", "backward_euler", "forward_euler"}
        Discretisation of the eq. 10 filter ("zoh" is exact).
    update : {"previous", "current"}
        Force error sample in the adaptive law (eq. 11 prints "previous").
    """
    b3, b2, b1, b0 = np.moveaxis(_y_coefficients(sigma, beta, dt, m_d, b_d, k_e, method, update), -1, 0)
    # P = sum b_i (z - 1)^i
    return np.stack([b3, b2 - 3 * b3, b1 - 2 * b2 + 3 * b3, b0 - b1 + b2 - b3], axis=-1)


def _cubic_roots(c):
    """Roots of stacked cubics ``c[..., 0] x^3 + ... + c[..., 3]`` via batched companion eigvals."""
    c = np.asarray(c, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = c[..., 1:] / c[..., :1]
    comp = np.zeros(c.shape[:-1] + (3, 3))
    comp[..., 0, :] = -a
    comp[..., 1, 0] = 1.0
    comp[..., 2, 1] = 1.0
    bad = ~np.all(np.isfinite(comp), axis=(-2, -1))
    comp[bad] = 0.0
    roots = np.linalg.eigvals(comp)
    roots[bad] = np.inf
    return roots


def _span(v):
    """``0.004`` for a scalar, ``0.0005..0.02`` for an array (for messages)."""
    a = np.asarray(v, dtype=float)
    return f"{float(a):g}" if a.ndim == 0 else f"{np.nanmin(a):g}..{np.nanmax(a):g}"


def as_output(arr):
    """A 0-d result as a Python float, any other as the array (what the public functions return).

    Parameters
    ----------
    arr : array_like

    Returns
    -------
    float or numpy.ndarray
    """
    arr = np.asarray(arr)
    return float(arr) if arr.ndim == 0 else arr


@renamed_kwargs(T="dt")
def spectral_radius(sigma, beta, dt, m_d, b_d, k_e, method="zoh", update="previous"):
    """Spectral radius of the sampled adaptive impedance loop (eq. 10-11); < 1 means stable.

    Paper: eq. 10, eq. 11

    Parameters
    ----------
    sigma : float or array_like
        Update rate of eq. 11 (any real; ``sigma < 0`` is the opposite sign of the law).
    beta : float or array_like
        Percentage factor of eq. 9, in (0, 1).
    dt, m_d, b_d, k_e : float or array_like
        Sample period (s; the paper's ``T``, a deprecated keyword), desired mass, desired damping
        (N s/m), environment stiffness (N/m), > 0.
    method : {"zoh", "tustin", "backward_euler", "forward_euler"}
        Discretisation of the filter; "zoh" is exact (state matrix, batched ``eigvals``), the
        others use the roots of the characteristic polynomial (batched companion ``eigvals``).
    update : {"previous", "current"}
        Force error sample in the adaptive law (eq. 11 prints "previous").

    Returns
    -------
    float or ndarray
        ``max |z_i|`` over the closed-loop eigenvalues, broadcast shape of the inputs.

    Raises
    ------
    ParameterError
        On an out-of-range or non-finite parameter, or an unknown method/update.

    Examples
    --------
    >>> spectral_radius(0.05, 0.3, 0.004, 1, 44, 8000) < 1
    True
    """
    if method == "zoh":
        with np.errstate(all="ignore"):
            A = state_matrix(sigma, beta, dt, m_d, b_d, k_e, update=update)
        if not np.all(np.isfinite(A)):
            values = ", ".join(f"{n} = {_span(v)}" for n, v in
                               zip(("sigma", "beta", "dt", "m_d", "b_d", "k_e"), (sigma, beta, dt, m_d, b_d, k_e)))
            raise ParameterError(f"{values} make the sampled-data state matrix overflow double precision (inf or "
                                 "NaN); keep dt, m_d, b_d, k_e and sigma within physical magnitudes")
        eig = np.linalg.eigvals(A)
    else:
        eig = 1.0 + _cubic_roots(_y_coefficients(sigma, beta, dt, m_d, b_d, k_e, method, update))
    return as_output(np.max(np.abs(eig), axis=-1))


def _bilinear(u, w, i, j):
    """Coefficients (const, sigma, sigma^2) of ``b_i b_j`` with ``b = u + sigma w``."""
    return u[i] * u[j], u[i] * w[j] + w[i] * u[j], w[i] * w[j]


@renamed_kwargs(T="dt")
def critical_sigma(beta, dt, m_d, b_d, k_e, method="zoh", update="previous"):
    """Exact critical update rate: the loop is stable for ``0 < sigma < critical_sigma``.

    The characteristic polynomial is affine in sigma, ``P = P0 + sigma P1``; in ``y = z - 1``,
    ``P = b3 y^3 + b2 y^2 + b1 y + b0``.  At ``sigma = 0+`` the integrator root ``z = 1 - sigma``
    is inside, so the loop is stable there iff the proportional loop ``(z - 1) q + k_e N`` is
    (Jury test of a quadratic).  Stability is then lost at the first positive sigma where a root
    reaches the unit circle (Schur-Cohn/Jury boundary of a cubic): a real root at ``z = -1``,
    ``b0 - 2 b1 + 4 b2 - 8 b3 = 0`` (linear in sigma), or a complex pair ``z = e^{+-j theta}``,
    ``F = b1 b2 - b0 b3 - b1^2 + 2 b0 b1 - b0 b2 - b0^2 = 0`` with ``|b0 - b1 + 2 b3| < 2 |b3|``
    (quadratic in sigma; ``b1 b2 - b0 b3`` is the Routh term of the continuous limit).
    ``z = 1`` is a root only at ``sigma = 0``.

    Paper: eq. 11, eq. 20

    Parameters
    ----------
    beta, dt, m_d, b_d, k_e : float or array_like
        As in :func:`spectral_radius`; broadcast together.
    method, update : str
        As in :func:`spectral_radius`.

    Returns
    -------
    float or ndarray
        The critical sigma; 0 where no sigma > 0 is stable, inf where no crossing exists up to
        ``SIGMA_MAX = 1e6``.

    Examples
    --------
    >>> round(critical_sigma(0.3, 0.004, 1, 44, 8000), 4)
    0.1901
    """
    beta, T, m_d, b_d, k_e = np.broadcast_arrays(
        *validate_model_args(beta, dt, m_d, b_d, k_e, method=method, update=update)
    )
    u, w = _poly_parts(method, update, beta, T, m_d, b_d, k_e)
    # index 0..3 = b3..b0; alias for readability
    u = {3: u[0], 2: u[1], 1: u[2], 0: u[3]}
    w = {3: w[0], 2: w[1], 1: w[2], 0: w[3]}
    cands = []
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # real root at z = -1 (y = -2)
        pm_u = u[0] - 2 * u[1] + 4 * u[2] - 8 * u[3]
        pm_w = w[0] - 2 * w[1] + 4 * w[2] - 8 * w[3]
        # N(-1) = 0 for Tustin (a zero of (z + 1)^2): then sigma does not move P(-1) at all,
        # and a rounding-level pm_w must not become a spurious candidate.
        pm_scale = np.abs(w[0]) + 2 * np.abs(w[1]) + 4 * np.abs(w[2]) + 8 * np.abs(w[3])
        cands.append(np.where(np.abs(pm_w) > 1e-12 * pm_scale, -pm_u / pm_w, np.nan))
        # complex pair on |z| = 1: F(sigma) = A0 + A1 sigma + A2 sigma^2
        A = [0.0, 0.0, 0.0]
        for sgn, i, j in ((1, 1, 2), (-1, 0, 3), (-1, 1, 1), (2, 0, 1), (-1, 0, 2), (-1, 0, 0)):
            for n, coef in enumerate(_bilinear(u, w, i, j)):
                A[n] = A[n] + sgn * coef
        A0, A1, A2 = A
        disc = A1**2 - 4 * A2 * A0
        sq = np.sqrt(np.where(disc >= 0, disc, np.nan))
        qq = -0.5 * (A1 + np.copysign(sq, A1))  # cancellation-free quadratic roots
        for r in (qq / A2, A0 / qq):
            b3, b1, b0 = u[3] + r * w[3], u[1] + r * w[1], u[0] + r * w[0]
            # cos(theta) = (b0 - b1 + 2 b3) / (2 b3) must be inside (-1, 1); a margin rejects
            # the double root at z = -1 that Tustin with the current-sample update approaches as
            # sigma -> inf, where rounding would otherwise produce a spurious crossing.
            # The margin is on the z = -1 side only: near z = +1 (tiny beta) cos(theta) -> 1 is a
            # genuine crossing.
            cos_t = (b0 - b1 + 2 * b3) / (2 * b3)
            valid = (cos_t < 1.0) & (cos_t > -(1 - 1e-9))
            cands.append(np.where(valid, r, np.nan))
    cands = np.stack(cands, axis=-1)
    cands = np.where(np.isfinite(cands) & (cands > 0) & (cands <= SIGMA_MAX), cands, np.inf)
    crit = np.min(cands, axis=-1)
    # sigma = 0+: proportional loop y q(y) + k_e N(y) = g2 y^2 + g1 y + g0, Jury in z = 1 + y
    g2, g1, g0 = u[3], u[2], u[1]
    s = np.sign(g2)
    p_stable = (s * g0 > 0) & (s * (g0 - 2 * g1 + 4 * g2) > 0) & (s * (g0 - g1) < 0) & (s * (g0 - g1 + 2 * g2) > 0)
    crit = np.where(p_stable, crit, 0.0)
    return as_output(crit)

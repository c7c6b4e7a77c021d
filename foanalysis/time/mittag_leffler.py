"""The Mittag-Leffler function ``E_{alpha,beta}(z) = sum_k z^k / Gamma(alpha k + beta)``.

Evaluated by ``pymittagleffler`` (Garrappa's 2015 algorithm: Laplace-transform inversion on an
optimal contour, with the residues of the singularities), which this module validates and
vectorises.  It was checked before it was trusted (tests): ``E_1(z) = e^z``, ``E_2(-z^2) = cos z``,
``E_{1/2}(z) = e^{z^2} erfc(-z)``, and mpmath series at 120 digits for orders 0.3-1.9 on the real line
and in the complex plane, to 1e-13 relative where the value is not tiny.  It is what the closed form
of the step response of ``1/(s^alpha + 1)``, ``1 - E_alpha(-t^alpha)``, needs.

Far from the origin (``|z|^(1/alpha) >= 40``) the library returns NaN where the value overflows and
0 where it underflows below 1e-200 (issue 28: ``E_{1/2}(1e300)`` was NaN), so there the module uses
the asymptotic expansion instead (Gorenflo, Kilbas, Mainardi and Rogosin, *Mittag-Leffler
Functions*, Thm 4.3-4.4; the same residues Garrappa's contour picks up)::

    E_{a,b}(z) = (1/a) sum_m s_m^(1-b) exp(s_m)  -  sum_{k=1}^{K} z^-k / Gamma(b - a k),

over the roots ``s_m = |z|^(1/a) exp(i (arg z + 2 pi m) / a)`` of ``s^a = z`` on the principal sheet
(``|arg z + 2 pi m| <= a pi``).  The algebraic series diverges; truncated at its smallest term its
error is about ``exp(-|z|^(1/a))`` of its first term; cut at ``k = 40/a``, below 1e-17 beyond the switch.  A value whose
modulus exceeds the float range is returned as ``inf`` (times the phase of its exponential term)
with a ``RuntimeWarning`` naming the argument.
"""
import warnings

from ..errors import ParameterError, check_range, check_real

__all__ = ["mittag_leffler"]

# |z|^(1/alpha) from which the asymptotic expansion is used: its truncation error there is
# ~exp(-40) = 4e-18 of the leading term, and the library is still accurate just below it.
_SWITCH = 40.0


def _root(z, log_s, alpha, m):
    """The root ``s_m`` of ``s^alpha = z``; exact arithmetic where the order allows it.

    The polar form rounds ``arg z`` (``cos(pi/2) = 6e-17``), an error that ``exp(s)`` multiplies by
    ``|s|``: ``E_1(1e8 i)`` would be off by 6e-9.  For the orders 1/2, 1 and 2 the root is a product
    or a square root of ``z`` instead.
    """
    import numpy as np

    if alpha == 1.0:
        return z
    if alpha == 0.5:
        return z * z
    if alpha == 2.0:
        return np.sqrt(z) if m == 0 else -np.sqrt(z)
    return np.exp(log_s)


def _asymptotic(z, alpha, beta):
    """The asymptotic expansion of ``E_{alpha,beta}`` at large ``|z|`` (1-D complex array).

    Returns the values and a boolean mask of the entries whose modulus overflows.
    """
    import numpy as np
    from scipy.special import rgamma

    r = np.abs(z)
    theta = np.angle(z)
    log_r = np.log(r)
    # Exponential part: residues at the roots of s^alpha = z inside the principal sheet.  The
    # moduli are kept as logarithms, so an overflowing value is known with its phase (to the
    # extent the rounded z fixes it: beyond |s| ~ 1e15 the phase of exp(s) is noise).
    mags, phases = [], []
    with np.errstate(over="ignore", invalid="ignore"):
        for m in (-1, 0, 1):
            phi = theta + 2 * np.pi * m
            # Strict for m != 0: on the cut (alpha = 1 or 2) that root is the m = 0 one again.
            inside = np.abs(phi) <= alpha * np.pi if m == 0 else np.abs(phi) < alpha * np.pi
            log_s = log_r / alpha + 1j * phi / alpha
            s = _root(z, log_s, alpha, m)
            pre = -np.log(alpha) + (1 - beta) * log_s
            # Log-modulus and unit phase apart: adding Im s (~1e8) to the small phase of the
            # prefactor in one logarithm would round the phase to ulp(1e8) = 1.5e-8.
            mag = pre.real + s.real
            phase = np.exp(1j * pre.imag) * np.exp(1j * s.imag)
            # An |s| beyond the float range on the imaginary axis gives inf * 0: no usable term.
            keep = inside & ~np.isnan(mag)
            mags.append(np.where(keep, mag, -np.inf))
            phases.append(np.where(keep, phase, 0.0))
    mags, phases = np.array(mags), np.array(phases)
    peak = np.max(mags, axis=0)
    over = peak > 709.0
    safe = np.where(np.isfinite(peak), peak, 0.0)
    with np.errstate(under="ignore", invalid="ignore", over="ignore"):
        scaled = np.sum(np.exp(mags - safe) * phases, axis=0)
        expo = np.where(over, 0.0, scaled * np.exp(np.where(over, 0.0, safe)))
    expo = np.where(np.isnan(expo), 0.0, expo)
    # Algebraic part: -sum z^-k / Gamma(beta - alpha k).  Its envelope Gamma(alpha k)/|z|^k falls
    # until alpha k ~ |z|^(1/alpha) >= _SWITCH, and is ~1e-18 of the first term at alpha k = _SWITCH,
    # so a fixed cut there is safe.  (A cut at the first term that grows would stop too early: the
    # factor sin(pi (beta - alpha k)) of 1/Gamma makes single terms dip.)
    alg = np.zeros_like(z)
    inv = 1 / z
    power = np.ones_like(z)
    with np.errstate(under="ignore"):
        for k in range(1, int(_SWITCH / alpha) + 2):
            power = power * inv
            alg = alg - power * rgamma(beta - alpha * k)
    out = expo + alg
    if over.any():
        top = phases[np.argmax(mags, axis=0), np.arange(z.size)]
        # A phase lost to rounding (|Im s| beyond the float range) leaves both components infinite.
        cos = np.where(np.isfinite(top.real), top.real, 1.0)
        sin = np.where(np.isfinite(top.imag), top.imag, 1.0)
        big = np.empty(z.shape, complex)  # set by parts: 1j * inf would be nan + inf j
        big.real = np.where(cos == 0, 0.0, np.copysign(np.inf, cos))
        big.imag = np.where(sin == 0, 0.0, np.copysign(np.inf, sin))
        out = np.where(over, big, out)
    return out, over


def mittag_leffler(z, alpha, beta=1.0):
    """``E_{alpha,beta}(z)``, vectorised over ``z``.

    Parameters
    ----------
    z : complex or array_like
        Arguments, anywhere in the complex plane (finite).
    alpha : float
        Order, ``0 < alpha <= 2`` (the orders of FO systems here; the algorithm is validated there).
    beta : float
        Second parameter, real (default 1).

    Returns
    -------
    complex ndarray (or complex for a scalar ``z``)
        A value beyond the float range is ``inf`` in the components its phase makes nonzero
        (``E_{1/2}(1e300) = inf + 0j``), with a ``RuntimeWarning``.

    Raises
    ------
    ParameterError
        On ``alpha`` outside (0, 2], a non-finite ``beta`` or ``z``.

    Warns
    -----
    RuntimeWarning
        When a value overflows, or (should the library fail) is NaN; the warning names the
        argument.

    Notes
    -----
    For ``|z|^(1/alpha) >= 40`` the asymptotic expansion (module docstring) replaces the contour
    algorithm, which returns NaN where the value overflows and 0 where it is below 1e-200.

    Examples
    --------
    >>> import math
    >>> abs(mittag_leffler(-1.0, 2.0) - math.cos(1.0)) < 1e-15
    True
    >>> abs(mittag_leffler(-1e300, 0.5) * 1e300 - 1 / math.sqrt(math.pi)) < 1e-15
    True
    """
    import numpy as np
    import pymittagleffler

    alpha = check_range("alpha", alpha, 0, 2, hi_open=False, why="for mittag_leffler")
    beta = check_real("beta", beta)
    try:
        arr = np.asarray(z, dtype=complex)
    except (TypeError, ValueError):
        raise ParameterError(f"z must be complex numbers, got {z!r}") from None
    if not np.all(np.isfinite(arr)):
        raise ParameterError("z must be finite, got NaN or inf")
    flat = arr.ravel()
    out = np.empty(flat.shape, complex)
    # |z|^(1/alpha) in logarithms: it overflows for |z| = 1e300 and small alpha.
    with np.errstate(divide="ignore"):
        far = np.log(np.abs(flat)) / alpha >= np.log(_SWITCH)
    near = ~far
    if near.any():
        out[near] = np.asarray(pymittagleffler.mittag_leffler(flat[near], alpha, beta), dtype=complex)
    over = np.zeros(flat.shape, bool)
    if far.any():
        out[far], over[far] = _asymptotic(flat[far], alpha, beta)
    if over.any():
        warnings.warn(f"mittag_leffler overflows (modulus beyond 1.8e308, returned as inf) at "
                      f"z = {flat[over][0]!r} (alpha = {alpha}, beta = {beta}; {int(over.sum())} value(s))",
                      RuntimeWarning, stacklevel=2)
    bad = np.isnan(out)
    if bad.any():
        warnings.warn(f"mittag_leffler returned NaN at z = {flat[bad][0]!r} (alpha = {alpha}, "
                      f"beta = {beta}; {int(bad.sum())} value(s))", RuntimeWarning, stacklevel=2)
    out = out.reshape(arr.shape)
    return complex(out) if arr.ndim == 0 else out

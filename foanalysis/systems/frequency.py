"""Frequency grids and the continuous phase of FO systems.

The phase of ``G(j w)`` is reported continuous (unwrapped) and anchored at the exact
low-frequency asymptote ``arg(c_N / c_D) + (a_N - a_D) pi/2`` of the lowest-order terms, so
``1/s^2.2`` reads -198 deg (not +162 deg) and a delay keeps turning the phase down.
"""
import math

from ..errors import ParameterError, check_array, check_real

__all__ = ["check_omega", "continuous_phase", "default_range", "fractional_power", "OMEGA_RANGE"]

OMEGA_RANGE = (1e-30, 1e30)  # rad/s: every term of a system with orders <= 10 stays finite in logs


def check_omega(omega, name="omega"):
    """Frequencies as a 1-D float array, finite, > 0 and inside :data:`OMEGA_RANGE`.

    Parameters
    ----------
    omega : array_like
        The frequencies, rad/s.
    name : str
        Parameter name used in the error message.
    """
    import numpy as np

    w = np.ravel(check_array(name, omega, lo=0, why="rad/s"))
    if w.size == 0:
        raise ParameterError(f"{name} must hold at least one frequency")
    # beyond this w^alpha and the filter products leave double precision (NaN, not numbers)
    return check_array(name, w, *OMEGA_RANGE, lo_open=False, hi_open=False, why="rad/s")


def _low_asymptote_phase(g):
    """Phase (rad) of ``G(j w)`` as ``w -> 0``: lowest-order terms, delays -> 1."""
    def low(p):
        a0 = min(p.orders)
        return a0, sum(c for a, _, c in p.terms if a == a0)

    an, cn = low(g.num)
    ad, cd = low(g.den)
    base = 0.0 if cn / cd > 0 else -math.pi
    return base + float(an - ad) * math.pi / 2


def continuous_phase(g, omega, deg=True):
    """Unwrapped phase of ``g(j omega)`` along increasing ``omega``.

    The input/output delay contributes ``-omega L`` exactly; the rest is unwrapped along a lead-in
    grid (100 points per decade) from the low end of :func:`default_range`, where the exact
    low-frequency asymptote holds, through the samples, and shifted by a multiple of 360 deg onto
    that asymptote.  Samples must resolve phase steps below 180 deg.

    Parameters
    ----------
    g : FOTF
        The system.
    omega : array_like
        Frequencies in rad/s, > 0 (any order).
    deg : bool
        Degrees (default) or radians.
    """
    import numpy as np

    w = check_omega(omega)
    order = np.argsort(w, kind="stable")
    ws = w[order]
    L = float(g.delay)
    # continue the phase from where the low-frequency asymptote holds up to the first sample, so a
    # grid that starts beyond a -180 deg crossing still reads the phase continued from w = 0
    lo = default_range(g)[0] if not g.is_zero else ws[0]
    lead = np.logspace(math.log10(lo), math.log10(ws[0]), max(2, int(100 * math.log10(ws[0] / lo)) + 2))[:-1] \
        if ws[0] > lo else np.zeros(0)
    wall = np.concatenate((lead, ws))
    core = g.freqresp(wall) * (np.exp(1j * L * wall) if L else 1.0)
    ph = np.unwrap(np.angle(core))
    if not g.is_zero:
        anchor = _low_asymptote_phase(g)
        ph = ph + 2 * math.pi * round((anchor - ph[0]) / (2 * math.pi))
    ph = ph[lead.size:] - L * ws
    out = np.empty_like(ph)
    out[order] = ph
    return np.degrees(out) if deg else out


def _corners(poly):
    """Frequencies where two terms of one quasi-polynomial are equal in size."""
    terms = [(float(a), abs(c)) for a, _, c in poly.terms]
    out = []
    for i, (ai, ci) in enumerate(terms):
        for aj, cj in terms[i + 1:]:
            if ai != aj:
                out.append(math.exp((math.log(ci) - math.log(cj)) / (aj - ai)))
    return out


def _asymptote_crossing(g, end):
    """Where ``|G(jw)| = 1`` on the low (``end = -1``) or high (``end = 1``) asymptote of ``G``."""
    def pick(p):
        a = p.degree if end > 0 else min(p.orders)
        return float(a), abs(sum(c for o, _, c in p.terms if o == a))

    an, cn = pick(g.num)
    ad, cd = pick(g.den)
    if an == ad or cn == 0 or cd == 0:
        return None
    return math.exp((math.log(cn) - math.log(cd)) / (ad - an))


def default_range(g, decades=3.0):
    """A frequency range ``(lo, hi)`` covering every corner of ``g``, widened by ``decades``.

    Corners: where two terms of ``N`` (or of ``D``) are equal in size, ``1/L`` for each delay, and
    the gain crossings of the low- and high-frequency asymptotes of ``G`` where those asymptotes
    hold (below every corner, above every corner).

    Parameters
    ----------
    g : FOTF
        The system.
    decades : float
        How far the range extends beyond the outermost corners.
    """
    if g.is_zero:
        from ..errors import ParameterError

        raise ParameterError("the zero system has no corner frequencies to choose a range from; give the "
                             "frequency range (--omega-range)")
    inner = _corners(g.num) + _corners(g.den) + [1.0 / float(L) for L in set(g.num.delays + g.den.delays) if L > 0]
    corners = list(inner)
    lo_x, hi_x = _asymptote_crossing(g, -1), _asymptote_crossing(g, 1)
    if lo_x is not None and (not inner or lo_x <= min(inner)):
        corners.append(lo_x)
    if hi_x is not None and (not inner or hi_x >= max(inner)):
        corners.append(hi_x)
    corners = [c for c in corners if OMEGA_RANGE[0] < c < OMEGA_RANGE[1]] or [1.0]
    f = 10.0 ** decades
    lo = max(min(corners) / f, OMEGA_RANGE[0] * 10)
    hi = min(max(corners) * f, OMEGA_RANGE[1] / 10)
    return lo, hi


def fractional_power(omega, alpha):
    """Return ``(j omega)^alpha`` on the principal branch, vectorised.

    Parameters
    ----------
    omega : array_like
        Angular frequencies in rad/s (any sign).
    alpha : float
        Real order.

    Returns
    -------
    ndarray of complex
        ``|omega|^alpha exp(j sign(omega) alpha pi / 2)`` (eq. 8); 0 at ``omega = 0`` for
        ``alpha > 0``.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(fractional_power([1.0, -4.0], 1.5), 12)   # e^{+-j 3 pi/4} |w|^1.5
    array([-0.70710678+0.70710678j, -5.65685425-5.65685425j])
    """
    import numpy as np

    omega = np.asarray(omega, dtype=float)
    alpha = check_real("alpha", alpha)
    # cos/sin of the exact angle avoid the rounding of (1j*w)**alpha near integer alpha.
    angle = np.sign(omega) * alpha * math.pi / 2.0
    with np.errstate(divide="ignore"):
        mag = np.abs(omega) ** alpha
    return mag * (np.cos(angle) + 1j * np.sin(angle))

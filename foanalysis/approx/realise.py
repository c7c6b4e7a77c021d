"""Integer-order approximations of FO systems, handed to python-control in an accurate form.

Each fractional power ``s^a = s^n s^f`` (``n = floor a``, ``0 < f < 1``) is replaced by
``s^n O_f(s)``, ``O_f`` the Oustaloup or refined Oustaloup filter of
:mod:`foanalysis.approx.oustaloup` on the band ``(wb, wh)`` with ``2N+1`` zero/pole pairs.  Terms of the
same fractional part share one filter, so a quasi-rational ``N/D`` becomes

    ``P(s) = Pi(s) + sum_i w_i / (s - p_i)``   for ``P = N`` and ``P = D``,

a polynomial ``Pi`` of low degree plus partial fractions over the filters' poles (residues as
products of ratios of neighbouring roots, which stay O(1)).  The zeros of ``P`` are the
eigenvalues of a companion-arrowhead linearisation of size ``deg Pi + #poles`` (balanced by
LAPACK), each polished by Newton steps on ``P`` evaluated in product form.  No polynomial of high
degree is ever multiplied out, so N = 20 on a band of 8 decades keeps full accuracy (the roots
agree with mpmath; tests), where ``control.zpk`` polynomials or cascaded-filter state spaces do not.

The result is a python-control ``StateSpace``: a cascade of second-order sections (scipy's
``zpk2sos`` pairing, analog), diagonally balanced.  python-control's ``step_response``,
``stability_margins`` and ``feedback`` then work on it.
"""
import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError, check_int, check_pair, check_positive
from .defaults import DEFAULT_BAND, DEFAULT_ORDER

__all__ = ["Approximation", "approximate", "pseudo_rational_roots", "second_order_sections", "zpk_to_ss",
           "METHODS"]

METHODS = ("oustaloup", "refined_oustaloup", "cfe", "matsuda", "carlson", "charef")


def _filters(method, band, order, b, d):
    from . import methods
    from .oustaloup import oustaloup_zpk, refined_oustaloup_zpk

    if method not in METHODS:
        raise ParameterError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    def build(f):
        if method == "oustaloup":
            return oustaloup_zpk(float(f), band, order)
        if method == "refined_oustaloup":
            return refined_oustaloup_zpk(float(f), band, order, b=b, d=d)
        if method == "charef":
            return _charef_filter(float(f), band, order)
        # biproper filters of s^f from :mod:`.methods` (N zeros and poles; carlson: iterations)
        return getattr(methods, f"{method}_zpk")(float(f), band, order)

    return build


def _charef_filter(f, band, order):
    """Charef's filter of ``s^f``, ``0 < f < 1``: the fractional zero ``pT^f (1 + s/pT)^f`` with ``pT = wb/100``.

    ``(1 + s/pT)^f = (1 + s/pT) / (1 + s/pT)^(1 - f)``: one real zero at ``-pT`` times Charef's
    singularity-function approximation of the fractional pole of order ``1 - f``
    (:func:`.methods.charef_zpk`, reaching ``10 wh``), whose ripple ``y`` is chosen so that about
    ``2 order + 1`` poles cover the band (Oustaloup's count): ``y = 10 a (1 - a) log10(10 wh / pT) / (2 order)``,
    ``a = 1 - f``.  Above ``pT`` it is ``s^f`` within the ripple (0.3 deg of phase from ``pT`` at ``wb``).
    """
    from .methods import charef_zpk

    wb, wh = band
    a, pt = 1.0 - f, wb / 100.0
    ripple = 10.0 * a * (1.0 - a) * math.log10(10.0 * wh / pt) / (2 * order)
    z, p, k = charef_zpk(a, pt, (wb, 10.0 * wh), ripple_db=ripple)
    # (1 + s/pT) pT^f * k prod(s - z)/prod(s - p): the leading coefficient k pT^(f - 1)
    return np.concatenate((z, [-pt])), p, k * pt ** (f - 1.0)


def _groups(poly):
    """``{f: [(n, c), ...]}``: terms ``c s^(n + f)`` grouped by fractional part ``f`` (Fraction)."""
    out = {}
    for a, _, c in poly.terms:
        n = math.floor(a)
        out.setdefault(a - n, []).append((n, c))
    return out


def _partial_fractions(zeros, poles, gain):
    """``gain prod (s - z)/(s - p) = gain (1 + sum r_i/(s - p_i))`` for equal counts, distinct poles."""
    z = np.asarray(zeros, dtype=complex)
    p = np.asarray(poles, dtype=complex)
    diff_z = p[:, None] - z[None, :]
    diff_p = p[:, None] - p[None, :]
    np.fill_diagonal(diff_p, 1.0)
    return np.prod(diff_z / diff_p, axis=1)  # products of ratios of neighbours: O(1) factors


def _poly_eval(coefs, s):
    """``sum_n coefs[n] s^n`` (ascending coefficients), vectorised."""
    out = np.zeros_like(s)
    for c in coefs[::-1]:
        out = out * s + c
    return out


def _expand(groups, filters):
    """Polynomial part (ascending coefficients) and ``(poles, residues)`` of ``P = sum s^n O_f``."""
    deg = max(n for terms in groups.values() for n, _ in terms)
    pi = np.zeros(deg + 1, dtype=complex)
    poles, resid = [], []
    for f, terms in groups.items():
        m = np.zeros(deg + 1, dtype=complex)
        for n, c in terms:
            m[n] += c
        if f == 0:
            pi += m
            continue
        fz, fp, k = filters[f]
        nz = len(fp)
        fz = np.asarray(fz, dtype=complex)[:nz]  # the fractional part: as many zeros as poles
        r = _partial_fractions(fz, fp, 1.0)
        pi += k * m
        for pole, ri in zip(np.asarray(fp, dtype=complex), r):
            # M(s)/(s - p) = M(p)/(s - p) + Q(s): synthetic division gives Q's coefficients
            q = np.zeros(deg + 1, dtype=complex)
            acc = 0j
            for j in range(deg, 0, -1):
                acc = acc * pole + m[j]
                q[j - 1] = acc
            pi += k * ri * q
            poles.append(pole)
            resid.append(k * ri * _poly_eval(m, np.array([pole]))[0])
    return pi, np.array(poles, dtype=complex), np.array(resid, dtype=complex)


def _direct(groups, filters, s):
    """``P(s)`` and ``P'(s)`` in product form (full accuracy), vectorised over ``s``."""
    val = np.zeros(s.shape, dtype=complex)
    der = np.zeros(s.shape, dtype=complex)
    for f, terms in groups.items():
        if f == 0:
            o, do = np.ones_like(s), np.zeros_like(s)
        else:
            fz, fp, k = filters[f]
            fz = np.asarray(fz, dtype=complex)[:len(fp)]
            fp = np.asarray(fp, dtype=complex)
            o = k * np.prod((s[:, None] - fz[None, :]) / (s[:, None] - fp[None, :]), axis=1)
            do = o * (np.sum(1.0 / (s[:, None] - fz[None, :]), axis=1)
                      - np.sum(1.0 / (s[:, None] - fp[None, :]), axis=1))
        for n, c in terms:
            sn = s**n
            val += c * sn * o
            der += c * (n * s ** (n - 1) * o if n else 0.0) + c * sn * do
    return val, der


def pseudo_rational_roots(poly, filters, newton_steps=4):
    """Zeros of ``P(s) = sum_k c_k s^{n_k} O_{f_k}(s)`` (module docstring), sorted.

    Parameters
    ----------
    poly : QuasiPoly
        Delay-free, orders >= 0.
    filters : dict
        ``{f: (zeros, poles, gain)}`` of the filter of ``s^f`` for every fractional part ``f``.
    newton_steps : int
        Newton polishing steps on the exact product form after the eigenvalues.
    """
    groups = _groups(poly)
    pi, p, w = _expand(groups, filters)
    nz = np.flatnonzero(np.abs(pi) > 0)
    m = int(nz[-1]) if nz.size else -1
    M = p.size
    if m < 0 and M == 0:
        return np.zeros(0, dtype=complex)
    scale = np.sqrt(np.abs(w))
    scale = np.where(scale > 0, scale, 1.0)
    if m <= 0:
        # P = pi_0 + sum w_i/(s - p_i): roots are eig(diag(p) - (1/pi_0) 1 w^T), balanced
        if m < 0:
            return np.zeros(0, dtype=complex)
        A = np.diag(p) - np.outer(scale, (w / scale) / pi[0])
    else:
        size = m + M
        A = np.zeros((size, size), dtype=complex)
        A[np.arange(m - 1), np.arange(1, m)] = 1.0         # s u_j = u_{j+1}
        A[m - 1, :m] = -pi[:m] / pi[m]                      # pi_m s u_{m-1} = -sum pi_j u_j - sum w_i y_i
        A[m - 1, m:] = -(w / scale) / pi[m]
        A[np.arange(m, size), np.arange(m, size)] = p       # s y_i = p_i y_i + u_0
        A[m:, 0] = scale
    roots = np.linalg.eigvals(A)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(newton_steps):
            f, df = _direct(groups, filters, roots)
            step = np.where(np.isfinite(f / df) & (roots != 0), f / df, 0.0)
            ok = np.abs(step) < 0.1 * np.maximum(np.abs(roots), 1e-300)  # stay near this root
            roots = np.where(ok, roots - step, roots)
    roots = _near_pole_roots(roots, groups, filters, pi, p, w)
    roots = np.where(np.abs(roots.imag) <= 1e-12 * np.abs(roots), roots.real, roots)
    # exact zeros at the origin: P(0) = 0 when every term has n >= 1 or a filter zero at 0
    if _vanishes_at_zero(groups, filters):
        roots[np.argmin(np.abs(roots))] = 0.0
    return _conjugate_symmetric(roots)


def _conjugate_symmetric(roots):
    """Roots of a real polynomial as exact conjugate pairs (upper half mirrored), real when real."""
    upper = roots[roots.imag > 0]
    real = roots[roots.imag == 0].real
    lower = roots[roots.imag < 0]
    if upper.size != lower.size:  # pragma: no cover - round-off left a pair unpaired
        return np.sort_complex(roots)
    if upper.size == 0:
        return np.sort(real)
    return np.sort_complex(np.concatenate((real.astype(complex), upper, np.conj(upper))))


def _near_pole_roots(roots, groups, filters, pi, poles, resid, steps=8):
    """Roots that sit next to a filter pole ``p_i``, found as offsets ``d = z - p_i``.

    Near ``p_i``, ``P(s) = w_i/(s - p_i) + R_i(s)`` with ``R_i`` smooth (the other partial
    fractions and the polynomial part), so ``d = -w_i / R_i(p_i + d)`` converges in a few steps and
    keeps ``d`` to full relative accuracy, where the eigenvalue (accurate only to ~eps ||A||, far
    coarser than ``d``) and Newton on ``P`` (whose pole is next door) do not.  A root is replaced
    only when its relative residual ``|P| / sum |terms|`` falls.
    """
    if poles.size == 0:
        return roots
    dist = np.abs(roots[:, None] - poles[None, :])
    near = np.argmin(dist, axis=1)
    cand = np.flatnonzero(dist[np.arange(roots.size), near] < 0.05 * np.abs(poles[near]))
    if cand.size == 0:
        return roots

    def residual(z):
        val, _ = _direct(groups, filters, z)
        size = np.zeros(z.shape)
        for f, terms in groups.items():
            for n, c in terms:
                size += np.abs(_direct({f: [(n, c)]}, filters, z)[0])
        return np.abs(val) / np.maximum(size, 1e-300)

    out = roots.copy()
    i = near[cand]
    pc, wc = poles[i], resid[i]
    d = roots[cand] - pc
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for _ in range(steps):
            z = pc + d
            rest = _poly_eval(pi, z) + np.sum(np.where(np.arange(poles.size)[None, :] == i[:, None], 0.0,
                                                       resid[None, :] / (z[:, None] - poles[None, :])), axis=1)
            d = np.where(np.isfinite(rest) & (rest != 0), -wc / rest, d)
        better = residual(pc + d) < residual(roots[cand])
    out[cand[better]] = (pc + d)[better]
    return out


def _vanishes_at_zero(groups, filters):
    for f, terms in groups.items():
        has_zero_filter = f != 0 and np.any(np.asarray(filters[f][0])[:len(filters[f][1])] == 0)
        if any(n == 0 for n, _ in terms) and not has_zero_filter:
            return False
    return True


def _factors(roots):
    """Real polynomial factors of a conjugate-symmetric root set: ``(coefficients, roots)`` pairs,
    one per conjugate pair (degree 2), per two adjacent real roots (degree 2) and at most one
    leftover real root (degree 1)."""
    r = np.asarray(roots, dtype=complex)
    out = [(np.array([1.0, -2.0 * z.real, abs(z) ** 2]), np.array([z, np.conj(z)])) for z in r[r.imag > 0]]
    real = np.sort(r[r.imag == 0].real)
    for a, b in zip(real[0:-1:2], real[1::2]):
        out.append((np.array([1.0, -(a + b), a * b]), np.array([a, b], dtype=complex)))
    if real.size % 2:
        out.append((np.array([1.0, -real[-1]]), real[-1:].astype(complex)))
    return out


def second_order_sections(zeros, poles, gain):
    """Factor ``gain * prod(s - z) / prod(s - p)`` into proper real sections of degree <= 2.

    Each pole factor (conjugate pair, two real poles, or one real pole) takes the nearest unused
    zero factor of no higher degree; the sections run from the pole farthest from the imaginary
    axis to the nearest (the ordering and nearest-zero pairing of scipy's ``zpk2sos``, written
    here because ``zpk2sos(analog=True)`` fails on some sets of right-half-plane zeros, e.g. a
    Pade delay with a real pole).  The gain sits in the first section.

    Parameters
    ----------
    zeros, poles : array_like of complex
        Conjugate-symmetric root sets, ``len(zeros) <= len(poles)``.
    gain : float
        The leading coefficient.

    Returns
    -------
    list of (ndarray, ndarray)
        ``(b, a)`` per section, highest power first, ``len(b) <= len(a)``; ``a`` monic.
    """
    pf = sorted(_factors(poles), key=lambda f: -np.min(np.abs(f[1].real)))
    zf = _factors(zeros)
    num = [None] * len(pf)
    # degree-2 zero factors first (they need a degree-2 pole factor), then the degree-1 one
    for k in sorted(range(len(zf)), key=lambda k: -zf[k][0].size):
        c, zr = zf[k]
        free = [i for i in range(len(pf)) if num[i] is None and pf[i][0].size >= c.size]
        i = min(free, key=lambda i: np.min(np.abs(pf[i][1][:, None] - zr[None, :])))
        num[i] = c
    sections = [(np.ones(1) if b is None else b, a) for b, (a, _) in zip(num, pf)]
    if sections:
        sections[0] = (float(gain) * sections[0][0], sections[0][1])
    return sections


def zpk_to_ss(zeros, poles, gain):
    """A python-control ``StateSpace``: cascade of analog second-order sections, balanced.

    Parameters
    ----------
    zeros, poles : array_like of complex
        Conjugate-symmetric root sets.
    gain : float
        The leading coefficient of ``gain * prod(s - z) / prod(s - p)``.

    Returns
    -------
    control.StateSpace

    Raises
    ------
    ParameterError
        If there are more zeros than poles (an improper system has no state space).
    """
    import control
    from scipy.linalg import matrix_balance

    z, p = np.asarray(zeros, dtype=complex), np.asarray(poles, dtype=complex)
    if z.size > p.size:
        raise ParameterError(f"the approximation has {z.size} zeros and {p.size} poles: an improper "
                             "system has no state-space realisation")
    if p.size == 0:
        return control.ss([], [], [], [[float(gain)]])
    blocks = [control.tf2ss(control.tf(b, a)) for b, a in second_order_sections(z, p, gain)]
    sys = blocks[0]
    for blk in blocks[1:]:
        sys = control.series(sys, blk)
    A, B, C, D = (np.asarray(x, dtype=float) for x in (sys.A, sys.B, sys.C, sys.D))
    if A.size:
        _, (scale, _perm) = matrix_balance(A, separate=True, permute=False)
        T = np.diag(scale)
        Ti = np.diag(1.0 / scale)
        A, B, C = Ti @ A @ T, Ti @ B, C @ T
    return control.ss(A, B, C, D)


@dataclass
class Approximation:
    """An integer-order approximation of an FO system (:func:`approximate`).

    Attributes
    ----------
    system : FOTF
        The exact system.
    method : str
    band : (float, float)
    order : int
        ``N`` (``2N+1`` zero/pole pairs per fractional power).
    zeros, poles : ndarray
    gain : float
    ss : control.StateSpace
        Cascade of second-order sections, balanced (accurate at N = 20, wide bands).
    filters : dict
        ``{f: (zeros, poles, gain)}``: the filter of ``s^f`` for each fractional part ``f``.
    pade : (ndarray, ndarray) or None
        Numerator and denominator of the Pade approximation of the delay, if any.
    rolloff : (float, int) or None
        ``(wf, m)``: the ``m`` real poles at ``-wf`` added to make an improper realisation proper
        (``(wf / (s + wf))^m``, unit DC gain); None when none were needed.
    """

    system: object
    method: str
    band: tuple
    order: int
    zeros: np.ndarray
    poles: np.ndarray
    gain: float
    ss: object
    filters: dict
    pade: object = None
    rolloff: object = None

    @property
    def roll_off(self):
        """What the realisation does above the band: ``{"corner", "poles_added", "relative_degree",
        "slope_db_per_decade", "gain_at_infinity"}``.

        ``relative_degree`` is ``#poles - #zeros`` of the realisation (0: biproper, its gain tends
        to ``gain_at_infinity``; > 0: it rolls off at ``-20 relative_degree`` dB/decade), whatever
        the exact system does; ``corner`` is the roll-off poles' frequency (None without them).
        """
        rel = int(self.poles.size - self.zeros.size)
        wf, m = self.rolloff if self.rolloff is not None else (None, 0)
        return {"corner": wf, "poles_added": int(m), "relative_degree": rel,
                "slope_db_per_decade": 0.0 - 20.0 * rel, "gain_at_infinity": float(abs(self.gain)) if rel == 0 else 0.0}

    @property
    def tf(self):
        """``control.zpk`` of the zeros, poles and gain (polynomials: loses accuracy at high order)."""
        import control

        return control.zpk(self.zeros, self.poles, self.gain)

    def response(self, omega):
        """The approximation at ``j omega``: each ``s^f`` replaced by its filter, in product form.

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s.
        """
        w = np.asarray(omega, dtype=float)
        s = 1j * w
        g = self.system
        n, _ = _direct(_groups(g.num_nodelay), self.filters, s)
        d, _ = _direct(_groups(g.den), self.filters, s)
        out = n / d
        if self.pade is not None:
            pn, pd = self.pade
            out = out * np.polyval(pn, s) / np.polyval(pd, s)
        if self.rolloff is not None:
            wf, m = self.rolloff
            out = out / (1.0 + s / wf) ** m
        return out

    def error(self, omega):
        """Errors against the exact response: ``{"omega", "mag_db", "phase_deg", "max_mag_db", "max_phase_deg"}``.

        Parameters
        ----------
        omega : array_like
            Frequencies in rad/s, finite and > 0.
        """
        from ..systems.frequency import check_omega

        w = check_omega(omega)
        ratio = self.response(w) / self.system.freqresp(w)
        mag = 20 * np.log10(np.abs(ratio))
        ph = np.degrees(np.angle(ratio))
        return {"omega": w, "mag_db": mag, "phase_deg": ph,
                "max_mag_db": float(np.max(np.abs(mag))), "max_phase_deg": float(np.max(np.abs(ph)))}


def approximate(system, method="oustaloup", band=DEFAULT_BAND, order=DEFAULT_ORDER, b=10.0, d=9.0, pade=None,
                rolloff=None):
    """Replace every fractional power of ``system`` by its Oustaloup-type filter.

    Parameters
    ----------
    system : FOTF or str
        The FO system.
    method : {"oustaloup", "refined_oustaloup", "cfe", "matsuda", "carlson", "charef"}
        The filter of each ``s^f`` (:mod:`.oustaloup`, :mod:`.methods`; ``"charef"``: the
        fractional zero ``(wb/100)^f (1 + 100 s/wb)^f`` by Charef's singularity functions).
    band : (float, float)
        Filter band ``(wb, wh)`` in rad/s, ``0 < wb < wh``.
    order : int
        ``N`` in 1..50: ``2N+1`` zero/pole pairs per fractional power (Oustaloup); ``N`` pairs,
        1..12 (CFE, Matsuda); Newton iterations, 1..3 (Carlson, fractional parts ``1/m`` only);
        about ``2N+1`` poles over the band (Charef, which sets its ripple from it).
    b, d : float
        Weights of the refined filter (Xue et al.: 10 and 9).
    pade : int, optional
        Order of a Pade approximant of the input/output delay.  Without it a system with a
        delay is refused (a delay is not rational; nothing is approximated silently).
    rolloff : float, optional
        Corner ``wf`` (rad/s, > 0; above the band, e.g. ``10 wh``) of the real poles added to an
        improper realisation (an FOPID ``Kp + Ki s^-lam + Kd s^mu``, ``s^1.5``): as many as it has
        zeros beyond its poles, ``(wf / (s + wf))^m``, so it becomes biproper.  A realisation that is
        already proper (``s^0.5``: biproper) needs none; ``.roll_off`` states what happens above
        the band either way.

    Returns
    -------
    Approximation
        ``.ss`` is the python-control ``StateSpace``; ``.error(omega)`` the error against the
        exact response.

    Raises
    ------
    ParameterError
        On a delay without ``pade``, delays inside the loop, an improper realisation without
        ``rolloff``, a bad band or order.

    Examples
    --------
    >>> from foanalysis.systems import fotf
    >>> ap = approximate(fotf("1/(s^1.5 + 1)"), order=5)
    >>> bool(ap.error([0.1, 1.0, 10.0])["max_mag_db"] < 0.1)
    True
    """
    from ..systems.fotf import as_fotf

    g = as_fotf(system)
    from .oustaloup import check_band

    wb, wh = check_band(*check_pair("band", band))
    order = check_int("order", order, lo=1, hi=50)
    if g.den.has_delay:
        raise ParameterError(f"{g} has delays inside the loop: approximate the open loop (with pade=N) "
                             "and close it with control.feedback")
    if g.is_zero:
        raise ParameterError("the zero system needs no approximation")
    if rolloff is not None:
        rolloff = check_positive("rolloff", rolloff)
    pade_tf = None
    if g.delay != 0:
        if pade is None:
            raise ParameterError(f"{g} has a delay of {float(g.delay):g} s: pass pade=N for a Pade "
                                 "approximant of order N (a delay is not rational)")
        import control

        pade = check_int("pade", pade, lo=1, hi=20)
        try:
            with np.errstate(all="ignore"):
                pade_tf = control.pade(float(g.delay), pade)
        except (ZeroDivisionError, OverflowError):
            pade_tf = None
        if pade_tf is None or not all(np.all(np.isfinite(c)) for c in pade_tf):
            raise ParameterError(f"the delay {float(g.delay):g} s has no Pade approximant of order {pade} in double "
                                 "precision (its coefficients overflow or divide by zero)")
    build = _filters(method, (wb, wh), order, b, d)
    fracs = {a - math.floor(a) for a in g.num.orders + g.den.orders} - {0}
    filters = {f: build(f) for f in sorted(fracs)}
    num, den = g.num_nodelay, g.den
    gn, gd = set(_groups(num)) - {0}, set(_groups(den)) - {0}
    zeros = [pseudo_rational_roots(num, filters)] + [np.asarray(filters[f][1], dtype=complex) for f in gd - gn]
    poles = [pseudo_rational_roots(den, filters)] + [np.asarray(filters[f][1], dtype=complex) for f in gn - gd]
    if pade_tf is not None:
        zeros.append(np.roots(pade_tf[0]).astype(complex))
        poles.append(np.roots(pade_tf[1]).astype(complex))
    zeros, poles = (_conjugate_symmetric(np.concatenate(x).astype(complex)) for x in (zeros, poles))
    excess = zeros.size - poles.size
    if excess > 0 and rolloff is None:
        raise ParameterError(f"{g} is improper (relative degree {float(g.relative_degree):g} < 0): its realisation has "
                             f"{zeros.size} zeros and {poles.size} poles, no state-space realisation; pass rolloff=wf "
                             f"(rad/s, e.g. {10 * wh:g}) for {excess} real pole(s) at -wf above the band")
    roll = None
    if excess > 0:
        roll = (rolloff, excess)
        poles = _conjugate_symmetric(np.concatenate((poles, np.full(excess, -rolloff, dtype=complex))))
    ap = Approximation(g, method, (wb, wh), order, zeros, poles, 1.0, None, filters,
                       pade=None if pade_tf is None else (np.asarray(pade_tf[0], float), np.asarray(pade_tf[1], float)),
                       rolloff=roll)
    # gain from one evaluation in product form in the middle of the band
    s0 = 1j * math.sqrt(wb * wh)
    shape = np.exp(np.sum(np.log(s0 - zeros)) - np.sum(np.log(s0 - poles)))  # logs: 80 factors of 1e8
    ap.gain = float((ap.response([math.sqrt(wb * wh)])[0] / shape).real)
    ap.ss = zpk_to_ss(zeros, poles, ap.gain)
    return ap

"""A realisation's second-order sections run in reduced precision: float32 and fixed point, against float64.

Every format runs the sections exactly as :mod:`.export` writes them (transposed direct form II,
``scipy.signal.sosfilt``'s order)::

    y = b0 x + w0;   w0 = b1 x - a1 y + w1;   w1 = b2 x - a2 y

* ``"float64"``, ``"float32"``: ``sosfilt`` with the coefficients and the input cast to the type
  (scipy then computes in that type: every product and sum rounded to it);
* ``"qM.N"`` (``"q15"`` is ``"q0.15"``): signed fixed point with ``M`` integer and ``N`` fraction
  bits (a word of ``1 + M + N`` bits, range ``[-2^M, 2^M - 2^-N]``).  Coefficients, the input, the
  states and every section's output are stored in it: each stored value is the exact sum of exact
  products (a wide accumulator, as a DSP's MAC unit has) rounded to the nearest multiple of
  ``2^-N`` (ties upwards) and saturated to the range (saturations are counted, not wrapped).

The error reported is ``max |y_fmt - y_float64|`` over the run and that divided by ``max |y_float64|``.

Section forms (:func:`split_sections`): ``scipy.signal.zpk2sos`` pairs two real poles into one
second-order section (``"paired"``, the default of :attr:`.discretise.DiscreteApproximation.sos`).
Two real poles near ``z = 1`` (a band that reaches far below Nyquist) then sit in ``a1 ~ -2``,
``a2 ~ 1``, whose rounding moves them by ``~ sqrt(eps)`` relative to ``1 - p``: in float32 the
20-pole ``s^0.5`` filter on 0.01..100 rad/s at dt = 0.01 s is 0.19 off after a step.  ``"split"``
keeps each real pole in a first-order row ``[b0, b1, 0, 1, -p, 0]`` (rounding moves it by
``eps``) and only complex pairs in second-order rows: 9e-5 on the same filter (benchmarks/).
The rows run in ``sosfilt`` and in the exported code unchanged.
"""
import re

import numpy as np

from ..errors import ParameterError, check_int

__all__ = ["run_sections", "precision_report", "parse_format", "split_sections", "DEFAULT_FORMATS", "SECTION_FORMS"]

SECTION_FORMS = ("paired", "split")

DEFAULT_FORMATS = ("float32", "q7.24")
_Q = re.compile(r"^q(?:(\d+)\.)?(\d+)$")


def parse_format(fmt):
    """``("float", dtype)`` or ``("fixed", M, N)`` of a format name (module docstring).

    Parameters
    ----------
    fmt : str
        ``"float64"``, ``"float32"``, ``"qM.N"`` or ``"qN"`` (``M = 0``), ``1 + M + N <= 64``.
    """
    if fmt in ("float64", "float32"):
        return ("float", np.dtype(fmt))
    m = _Q.match(str(fmt).lower()) if isinstance(fmt, str) else None
    if not m:
        raise ParameterError(f"format must be float64, float32 or qM.N (M integer and N fraction bits, e.g. q15, "
                             f"q7.24), got {fmt!r}")
    M, N = int(m.group(1) or 0), int(m.group(2))
    if not 1 <= 1 + M + N <= 64 or N < 1:
        raise ParameterError(f"format {fmt} must have N >= 1 fraction bits and a word 1 + M + N of at most 64 bits, "
                             f"got M = {M}, N = {N}")
    return ("fixed", M, N)


def split_sections(zeros, poles, gain):
    """Rows ``[b0, b1, b2, 1, a1, a2]`` with each real pole in its own first-order row (module docstring).

    Complex pole pairs form second-order rows; each complex zero pair goes to the nearest complex
    pole pair still without zeros (or, without one, to the two nearest real poles, merged into one
    row), then each real zero to the nearest row with room.  Rows run from the poles farthest from
    the unit circle to the nearest (``zpk2sos``'s order); each row is scaled to a peak gain of 1 on
    the unit circle (257 points) and the rest of the gain sits in the first.

    Parameters
    ----------
    zeros, poles : array_like of complex
        Conjugate-symmetric z-plane roots, no more zeros than poles.
    gain : float

    Returns
    -------
    ndarray
        ``(n_rows, 6)``.
    """
    z, p = np.asarray(zeros, dtype=complex), np.asarray(poles, dtype=complex)
    if z.size > p.size:
        raise ParameterError(f"sections need no more zeros than poles, got {z.size} zeros and {p.size} poles")
    rows = [{"p": [c, np.conj(c)], "z": []} for c in p[p.imag > 0]] + [{"p": [complex(r)], "z": []}
                                                                        for r in np.sort(p[p.imag == 0].real)]
    for c in sorted(z[z.imag > 0], key=abs):
        free = [f for f in rows if len(f["p"]) == 2 and not f["z"]]
        if not free:
            single = sorted((f for f in rows if len(f["p"]) == 1 and not f["z"]), key=lambda f: abs(f["p"][0] - c))
            a, b = single[:2]
            rows = [f for f in rows if f is not a and f is not b] + [{"p": a["p"] + b["p"], "z": []}]
            free = rows[-1:]
        min(free, key=lambda f: abs(f["p"][0] - c))["z"] = [c, np.conj(c)]
    for r in np.sort(z[z.imag == 0].real):
        room = [f for f in rows if len(f["z"]) < len(f["p"])]
        min(room, key=lambda f: min(abs(q - r) for q in f["p"]))["z"].append(complex(r))
    rows.sort(key=lambda f: max(abs(q) for q in f["p"]))
    out = np.zeros((len(rows), 6))
    for i, f in enumerate(rows):
        a = np.real(np.poly(f["p"]))
        b = np.concatenate((np.zeros(len(f["p"]) - len(f["z"])), np.real(np.poly(f["z"])) if f["z"] else [1.0]))
        out[i, : b.size], out[i, 3: 3 + a.size] = b, a
    if len(out):
        # each row scaled to a peak gain of 1 on the unit circle (L-infinity scaling: no row's signal
        # outgrows the input), the rest of the gain in the first row
        z = np.exp(-1j * np.linspace(0.0, np.pi, 257))
        peak = np.max(np.abs((out[:, :1] + out[:, 1:2] * z + out[:, 2:3] * z**2)
                             / (out[:, 3:4] + out[:, 4:5] * z + out[:, 5:6] * z**2)), axis=1)
        peak = np.where(np.isfinite(peak) & (peak > 0), peak, 1.0)
        out[:, :3] /= peak[:, None]
        out[0, :3] *= gain * np.prod(peak)
    return out


def _fixed(sos, x, M, N):
    """The sections in fixed point ``qM.N`` (module docstring): output as floats, and the saturation count."""
    one = 1 << N
    lo, hi = -(1 << (M + N)), (1 << (M + N)) - 1
    sat = 0

    def q(v):  # a real (float) to the format: nearest, ties up, saturated
        nonlocal sat
        r = int(np.floor(v * one + 0.5))
        if r < lo or r > hi:
            sat += 1
            return lo if r < lo else hi
        return r

    def store(acc):  # an exact accumulator (2N fraction bits) to the format
        nonlocal sat
        r = (acc + (one >> 1)) >> N
        if r < lo or r > hi:
            sat += 1
            return lo if r < lo else hi
        return r

    coef = [[q(c) for c in (row[0], row[1], row[2], row[4], row[5])] for row in sos]
    w = [[0, 0] for _ in coef]
    out = np.empty(x.size)
    for n, xv in enumerate(x):
        v = q(xv)
        for (b0, b1, b2, a1, a2), st in zip(coef, w):
            y = store(b0 * v + (st[0] << N))
            st[0] = store(b1 * v - a1 * y + (st[1] << N))
            st[1] = store(b2 * v - a2 * y)
            v = y
        out[n] = v / one
    return out, sat


def run_sections(sos, x, fmt="float64"):
    """Run second-order sections on ``x`` in the format ``fmt``; ``(y, saturations)``.

    Parameters
    ----------
    sos : array_like
        Rows ``[b0, b1, b2, 1, a1, a2]``.
    x : array_like
        Input samples.
    fmt : str
        ``"float64"``, ``"float32"`` or ``"qM.N"`` (:func:`parse_format`).

    Returns
    -------
    y : ndarray
        Output as float64 (the values the format holds).
    saturations : int
        Stored values clipped to the fixed-point range (0 for floats).
    """
    from scipy.signal import sosfilt

    sos = np.asarray(sos, dtype=float)
    x = np.asarray(x, dtype=float)
    kind = parse_format(fmt)
    if kind[0] == "float":
        return sosfilt(sos.astype(kind[1]), x.astype(kind[1])).astype(float), 0
    return _fixed(sos, x, kind[1], kind[2])


def precision_report(sos, n_steps=10_000, formats=DEFAULT_FORMATS, signal="step", seed=0):
    """Each format's error against float64 over ``n_steps`` samples: ``{fmt: {"max_error", "relative_error",
    "saturations"}}`` plus ``"peak"`` (``max |y_float64|``), ``"n_steps"`` and ``"signal"``.

    Parameters
    ----------
    sos : array_like
        The realisation's sections.
    n_steps : int
        Samples, 1..10^7 (fixed point runs in Python: about 10^5 section updates per second).
    formats : sequence of str
        Formats (:func:`parse_format`).
    signal : {"step", "noise"} or array_like
        A unit step, seeded uniform noise in [-1, 1], or the samples themselves.
    seed : int
        Seed of ``"noise"``.
    """
    from scipy.signal import sosfilt

    if isinstance(signal, str):
        n_steps = check_int("n_steps", n_steps, lo=1, hi=10_000_000)
        if signal == "step":
            x = np.ones(n_steps)
        elif signal == "noise":
            x = np.random.default_rng(seed).uniform(-1.0, 1.0, n_steps)
        else:
            raise ParameterError(f"signal must be 'step', 'noise' or an array of samples, got {signal!r}")
        name = signal
    else:
        x = np.asarray(signal, dtype=float)
        if x.ndim != 1 or x.size == 0 or not np.all(np.isfinite(x)):
            raise ParameterError(f"signal must be a non-empty 1-D array of finite samples, got shape {x.shape}")
        name = "given"
    if isinstance(formats, str):
        formats = (formats,)
    for f in formats:
        parse_format(f)  # every name checked before any run
    ref = sosfilt(np.asarray(sos, dtype=float), x)
    peak = float(np.max(np.abs(ref)))
    out = {"peak": peak, "n_steps": int(x.size), "signal": name}
    for f in formats:
        y, sat = run_sections(sos, x, f)
        err = float(np.max(np.abs(y - ref)))
        out[f] = {"max_error": err, "relative_error": err / peak if peak > 0 else float("inf"), "saturations": sat}
    return out

"""Step response of ``1/(s^1.3 + 1)`` by the GL scheme: fast Toeplitz solve against the O(N^2) recursion.

* ours: ``foanalysis.time.gl.step_response(..., method="fast")`` (the default; at the time of
  writing a divide-and-conquer lower-triangular Toeplitz solve, halves coupled by FFT
  convolutions, 128-sample leaves solved densely, O(N log^2 N));
* baseline: the same function with ``method="recursive"``, the full-memory recursion
  ``y_n = (r_n - sum_{i>=1} A_i y_{n-i}) / A_0`` (O(N^2); each step is one BLAS dot over the
  whole history, i.e. already the fastest form of that recursion in numpy).

Horizon 10 s, ``dt = 10 / N``.  Exact: ``y(t) = 1 - E_1.3(-t^1.3)`` (Mittag-Leffler), summed in
mpmath at 40 digits at t = 0.5, 1, 2, 5, 10; the series oracle is checked first against the closed
forms ``E_1(-x) = e^-x`` and ``E_2(-x^2) = cos x``.  Errors are the max absolute error at those
points (the GL scheme is first order in dt, so the error shrinks ~10x from N = 10^4 to 10^5).
"""
import math

from _timing import make_row, side_by_side, time_once

__all__ = ["run", "mittag_leffler"]

ALPHA = 1.3
T_END = 10.0
POINTS = (0.5, 1.0, 2.0, 5.0, 10.0)


def mittag_leffler(a, z, dps=40):
    """``E_a(z) = sum_k z^k / Gamma(a k + 1)`` in mpmath (series; fine for |z| <= ~30 at 40 digits)."""
    import mpmath as mp

    with mp.workdps(dps):
        z = mp.mpf(z)
        total, k = mp.mpf(0), 0
        while True:
            term = z**k / mp.gamma(a * k + 1)
            total += term
            if k > 10 and abs(term) < mp.mpf(10) ** (-dps + 5) * max(1, abs(total)):
                return float(total)
            k += 1


def _check_oracle():
    for x in (0.5, 3.0, 10.0):
        assert abs(mittag_leffler(1.0, -x) - math.exp(-x)) < 1e-14, "E_1 oracle"
        assert abs(mittag_leffler(2.0, -x * x) - math.cos(x)) < 1e-14, "E_2 oracle"


def _ml_errors(y, dt):
    import numpy as np

    idx = [round(p / dt) for p in POINTS]
    exact = np.array([1.0 - mittag_leffler(ALPHA, -p**ALPHA) for p in POINTS])
    return float(np.max(np.abs(np.asarray(y)[idx] - exact)))


def _sizes_rows(quick):
    import numpy as np
    from foanalysis.time.gl import step_response

    rows = []
    for n in (10_000, 100_000):
        dt = T_END / n
        fast = lambda: step_response("1", f"s^{ALPHA} + 1", T_END, dt)  # noqa: E731
        slow = lambda: step_response("1", f"s^{ALPHA} + 1", T_END, dt, method="recursive")  # noqa: E731
        note = ""
        if n <= 10_000:
            med, res = side_by_side({"fast": fast, "rec": slow}, repeats=5 if quick else 9)
            t_fast, t_rec, y_fast, y_rec = med["fast"], med["rec"], res["fast"].y, res["rec"].y
            target = 20.0
        else:
            med, res = side_by_side({"fast": fast}, repeats=3 if quick else 5)
            t_fast, y_fast = med["fast"], res["fast"].y
            if quick:
                # --quick: time the recursion at N0 and scale by (N/N0)^2 (its cost is O(N^2); it
                # underestimates once the history leaves the cache).
                n0 = 50_000
                t0, r0 = time_once(lambda: step_response("1", f"s^{ALPHA} + 1", T_END, T_END / n0,
                                                         method="recursive"))
                t_rec = t0 * (n / n0) ** 2
                y_rec = None
                note = f"recursion EXTRAPOLATED from one run at N={n0} ({t0:.2f} s) by (N/{n0})^2; "
            else:
                t_rec, r = time_once(slow)  # one run: ~10 s on this machine
                y_rec = r.y
                note = "recursion timed on ONE run; "
            target = None
        if y_rec is not None:
            diff = float(np.max(np.abs(y_fast - y_rec)))
            note += f"max |fast - recursive| = {diff:.1e} over all {n + 1} samples"
            peer_err = _ml_errors(y_rec, dt)
        else:
            peer_err = None
            note += "fast vs recursive agreement not checked at this size in --quick"
        rows.append(make_row(f"step 1/(s^{ALPHA}+1), GL", n, "step_response (fast)",
                             "step_response (recursive, O(N^2))", t_fast, t_rec, _ml_errors(y_fast, dt), peer_err,
                             "max abs error vs 1 - E_1.3(-t^1.3) (mpmath) at t=0.5,1,2,5,10",
                             target=target, note=note))
    return rows


def run(quick=False):
    _check_oracle()
    return _sizes_rows(quick)


if __name__ == "__main__":
    import json

    print(json.dumps(run(quick=True), indent=1))

"""GL fractional derivative of a sampled signal, N = 10^5: ours against differint's ``GL``.

Input: ``f(t) = t^2`` sampled at ``N`` points on ``[0, 1]`` (``h = 1/(N-1)``), order 0.5.
Exact: ``D^0.5 t^2 = Gamma(3) / Gamma(2.5) t^1.5`` (Riemann-Liouville = GL limit, lower terminal 0).

* ours: :func:`foanalysis.approx.oustaloup.gl_derivative` (zero-padded FFT convolution, eq. 1-2);
* peer: ``differint.differint.GL(0.5, f, 0.0, 1.0, N)`` (differint 1.0.0).  Its source multiplies
  ``rfft(coeffs)`` by ``rfft(f)`` of the same length ``N`` and inverts, i.e. a *circular*
  convolution.  We verify that rather than assume it: its output is compared with the linear GL
  sum folded modulo N (``lin[n] + lin[n + N]``), which is what a length-N circular convolution is.

Errors are the max absolute error over every sample against the closed form.
"""
import math

from _timing import make_row, side_by_side

__all__ = ["run"]

ALPHA = 0.5


def _exact(t):
    return math.gamma(3.0) / math.gamma(3.0 - ALPHA) * t ** (2.0 - ALPHA)


def run(quick=False):
    import numpy as np
    from scipy.signal import fftconvolve

    import differint.differint as df
    from foanalysis.time.gl import gl_derivative
    from foanalysis.time.weights import gl_weights

    n = 100_000
    t = np.linspace(0.0, 1.0, n)
    h = t[1] - t[0]
    f = t**2
    exact = _exact(t)
    med, res = side_by_side(
        {"ours": lambda: gl_derivative(f, ALPHA, h),
         "differint": lambda: df.GL(ALPHA, f, 0.0, 1.0, n)},
        repeats=5 if quick else 15,
    )
    ours, peer = res["ours"], np.asarray(res["differint"])
    err_ours = np.abs(ours - exact)
    err_peer = np.abs(peer - exact)

    # Circular-convolution check: fold the full linear GL sum modulo N (independent of both codes'
    # FFT lengths) and compare with differint's output.
    lin = fftconvolve(f, gl_weights(ALPHA, n)) / h**ALPHA  # length 2N - 1
    folded = lin[:n].copy()
    folded[: n - 1] += lin[n:]
    circ_dev = float(np.max(np.abs(peer - folded)) / np.max(np.abs(folded)))
    # Samples where differint is worse than 10x the scheme's own error at that sample (plus a floor).
    wrong = int(np.sum(err_peer > 10 * err_ours + 1e-12))
    # Observed order of our scheme: error at N/2 against N.
    n2 = n // 2
    t2 = np.linspace(0.0, 1.0, n2)
    err_half = float(np.max(np.abs(gl_derivative(t2**2, ALPHA, t2[1]) - _exact(t2))))
    order = math.log(err_half / float(err_ours.max())) / math.log((n - 1) / (n2 - 1))
    # The usual cure for circular convolution, zero-padding the input to 2N samples (same step),
    # does not work here: differint's filter grows with the input (2N coefficients), so the
    # wrap-around still reaches back into the data, only with smaller coefficients.
    padded = np.concatenate((f, np.zeros(n)))
    med_pad, res_pad = side_by_side({"pad": lambda: df.GL(ALPHA, padded, 0.0, (2 * n - 1) * h, 2 * n)},
                                    repeats=3 if quick else 7)
    err_pad = float(np.max(np.abs(np.asarray(res_pad["pad"])[:n] - exact)))
    # differint with an odd number of points: irfft of the default length drops one sample.
    odd = np.linspace(0.0, 1.0, 1001) ** 2
    odd_len = len(df.GL(ALPHA, odd, 0.0, 1.0, 1001))
    # An array passed without num_points: the filter keeps the default 100 taps.
    try:
        df.GL(ALPHA, odd)
        default_np = "works"
    except Exception as exc:  # differint raises numpy's broadcast ValueError
        default_np = f"fails ({type(exc).__name__})"

    note = (f"differint = circular convolution (rel. dev. from folded linear sum {circ_dev:.1e}); "
            f"{wrong} of {n} samples off by >10x our error (last-sample error {err_peer[-1]:.1e}, "
            f"ours {err_ours[-1]:.1e}; max differint error at t={t[np.argmax(err_peer)]:.3g}); "
            f"our observed order {order:.2f} (GL is O(h)); differint on 1001 points returns "
            f"{odd_len} samples; an array without num_points {default_np}; zero-padding the input to 2N does not cure differint "
            f"(its filter grows to 2N taps): max error {err_pad:.1e}, {med_pad['pad'] * 1e3:.1f} ms")
    return [make_row("gl_derivative D^0.5 t^2", n, "gl_derivative (FFT, zero-padded)", "differint.GL",
                     med["ours"], med["differint"], float(err_ours.max()), float(err_peer.max()),
                     "max abs error vs Gamma closed form, every sample", target=1.0, note=note)]


if __name__ == "__main__":
    import json

    print(json.dumps(run(quick=True), indent=1))

"""Causal convolutions and lower-triangular Toeplitz solves: the linear algebra of every time-stepping scheme.

A convolution-quadrature scheme (Grunwald-Letnikov, Lubich) of an FO system is ``A * y = B * u``
with causal sequences ``A``, ``B``: :func:`causal_convolve` forms ``B * u`` and :func:`toeplitz_solve`
solves for ``y`` in O(N log^2 N); :func:`recursive_solve` is the O(N^2) full-memory reference.
"""
__all__ = ["causal_convolve", "kernel_convolver", "series_inverse", "toeplitz_solve", "recursive_solve"]


def causal_convolve(a, b, n):
    """First ``n`` samples of the linear convolution ``a * b`` (zero-padded FFT).

    Parameters
    ----------
    a, b : ndarray
        The sequences.
    n : int
        Samples kept.
    """
    import numpy as np

    from scipy.fft import fft, ifft, irfft, next_fast_len, rfft

    a = a[:n]
    b = b[:n]
    # Direct convolution beats an FFT for short blocks (measured crossover near 2^15 products).
    if a.size * b.size <= _DIRECT:
        return np.convolve(a, b)[:n]
    if np.iscomplexobj(a) or np.iscomplexobj(b):
        size = next_fast_len(a.size + b.size - 1)
        return ifft(fft(a, size) * fft(b, size))[:n]
    size = next_fast_len(a.size + b.size - 1, real=True)
    return irfft(rfft(a, size) * rfft(b, size), size)[:n]


def kernel_convolver(g, n):
    """``x -> causal_convolve(g, x, n)`` with the spectrum of ``g`` computed once.

    For a kernel applied to several signals (the equal sections of a multiple pole): each call then
    costs two FFTs instead of three.

    Parameters
    ----------
    g : ndarray
        The kernel (real or complex), at least ``n`` samples.
    n : int
        Samples kept, the length of every signal.
    """
    import numpy as np

    from scipy.fft import fft, ifft, irfft, next_fast_len, rfft

    g = np.asarray(g)[:n]
    if n * n <= _DIRECT:
        return lambda x: np.convolve(g, x)[:n]
    if np.iscomplexobj(g):
        size = next_fast_len(2 * n - 1)
        spectrum = fft(g, size)
        return lambda x: ifft(spectrum * fft(x, size))[:n]
    size = next_fast_len(2 * n - 1, real=True)
    spectrum = rfft(g, size)

    def apply(x):
        if np.iscomplexobj(x):  # (a complex signal after a complex zero: real and imaginary parts)
            return apply(x.real) + 1j * apply(x.imag)
        return irfft(spectrum * rfft(x, size), size)[:n]

    return apply



def series_inverse(a, n):
    """First ``n`` coefficients of ``1 / a(x)`` (power series): the impulse response of ``A``.

    Solved as ``a * g = delta`` by :func:`toeplitz_solve` (Newton's doubling iteration
    ``g <- g (2 - a g)`` was tried first and is numerically unstable here: with FFT products,
    its error is multiplied by ``||g||_1`` at every doubling, and for lightly damped FO
    systems ``||g||_1 ~ 1e6`` -- it diverged for ``s^2 + 0.2 s + 1`` at 1000 samples).

    Parameters
    ----------
    a : array_like
        Coefficients of ``a(x)``, ``a[0] != 0``.
    n : int
        Coefficients wanted.
    """
    import numpy as np

    d = np.zeros(n)
    d[0] = 1.0
    return toeplitz_solve(np.asarray(a, dtype=float), d)



_LEAF = 128  # samples per densely solved block (the module docstring and toeplitz_solve say so)



_DIRECT = 65536  # direct convolution below this many products (faster than an FFT there)



def toeplitz_solve(A, r):
    """Solve the lower-triangular Toeplitz system ``A * y = r`` (``y_n`` from ``r_0..r_n``).

    Divide and conquer: solve the first half, subtract its effect on the second half with
    one convolution (FFT for long blocks), solve the second half; blocks of 128 samples are
    solved densely.
    O(N log^2 N) work, and round-off behaves like forward substitution (each ``y_n`` is
    computed from its own residual), unlike power-series Newton inversion.

    Parameters
    ----------
    A : ndarray, shape (>= N,)
        First column of the Toeplitz matrix, ``A[0] != 0`` (real or complex).
    r : ndarray, shape (N,)
        Right-hand side (real or complex; the result is complex if either is).

    Returns
    -------
    ndarray, shape (N,)
    """
    import numpy as np
    from scipy.fft import fft, ifft, irfft, next_fast_len, rfft
    from scipy.linalg import solve_triangular, toeplitz

    cplx = np.iscomplexobj(A) or np.iscomplexobj(r)
    dtype = complex if cplx else float
    r = np.array(r, dtype=dtype)
    n = r.size
    A = np.concatenate((np.asarray(A[:n], dtype=dtype), np.zeros(max(0, n - A.size), dtype=dtype)))
    leaf = min(_LEAF, n)
    T = toeplitz(A[:leaf], np.zeros(leaf, dtype=dtype))  # every leaf block has the same matrix
    y = np.zeros(n, dtype=dtype)
    spectra = {}  # block length -> (FFT size, FFT of A[:length]): A's part is reused at every level
    forward, inverse = (fft, lambda x, size: ifft(x, size)) if cplx else (rfft, irfft)

    def correction(length, yb):
        # first `length` samples of A[:length] * yb; only the tail beyond len(yb) is used
        if length * yb.size <= _DIRECT:
            return np.convolve(A[:length], yb)[:length]
        if length not in spectra:
            size = next_fast_len(length + yb.size - 1, real=not cplx)
            spectra[length] = (size, forward(A[:length], size))
        size, fa = spectra[length]
        return inverse(fa * forward(yb, size), size)[:length]

    def solve(lo, hi):
        if hi - lo <= leaf:
            k = hi - lo
            y[lo:hi] = solve_triangular(T[:k, :k], r[lo:hi], lower=True, check_finite=False)
            return
        mid = (lo + hi) // 2
        solve(lo, mid)
        # effect of y[lo:mid] on r[mid:hi]: sum_j A[k - j] y[j]
        r[mid:hi] -= correction(hi - lo, y[lo:mid])[mid - lo:]
        solve(mid, hi)

    solve(0, n)
    return y



def recursive_solve(A, r):
    """Full-memory recursion ``y_n = (r_n - sum_{i>=1} A_i y_{n-i}) / A_0``, O(N^2) reference.

    Parameters
    ----------
    A : ndarray, shape (N,)
        The lower-triangular Toeplitz system's first column, ``A[0] != 0``.
    r : ndarray, shape (N,)
        Right-hand side.
    """
    import numpy as np

    n = r.size
    y = np.zeros(n, dtype=complex if np.iscomplexobj(A) or np.iscomplexobj(r) else float)
    a_rev = A[::-1]  # a_rev[n-1-i] = A[i]: the history sum is one contiguous slice
    for k in range(n):
        hist = np.dot(a_rev[n - 1 - k: n - 1], y[:k]) if k else 0.0
        y[k] = (r[k] - hist) / A[0]
    return y

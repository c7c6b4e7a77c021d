"""The one online (sample-by-sample) FO operator: a lower-triangular Toeplitz system solved as it runs.

Every time-stepped FO law of the toolkit is ``sum_i A_i x_{n-i} = u_n`` with the system sequence
``A = sum_k c_k h^-a_k w^{(a_k)}`` (:func:`system_sequence`), ``w`` the Grunwald-Letnikov weights of
eq. 2 (``scheme="gl"``) or Lubich's BDF-p weights (``"lubich2"``, ``"lubich3"``,
:mod:`foanalysis.time.lubich`).  Offline, the whole sequence is solved at once by
:func:`foanalysis.time.gl.toeplitz_solve`; online, :class:`OnlineToeplitz` takes one sample at a time:

* :meth:`OnlineToeplitz.solve` — implicit update ``x_n = (u_n - sum_{i>=1} A_i x_{n-i}) / A_0``
  (the impedance filter of the contact simulator, the quadruped's FO admittance);
* :meth:`OnlineToeplitz.apply` — explicit operator ``sum_{i>=0} A_i x_{n-i}`` on a pushed sample
  (the quadruped's direct FO impedance, a GL derivative in real time).

Full memory (O(n) per sample, one dot product over the history) or a short-memory window of
``memory`` past samples (the "forgetting factor" of Sec. 2.1).  Batched: ``A`` has one row per
channel (or one row shared by all).

The kernel takes the expanded sequence, not the cascade of :mod:`foanalysis.time.sections` (a
cascade would cost one history sum per section and sample).  For the laws it runs, the impedance
polynomials ``m_d s^alpha + b_d s + k_d`` of the simulator and the quadruped (``alpha <= 2``), that
form is well conditioned: it agrees with the sectioned realisation to 1e-12 at the simulator's
``dt = 4 ms`` and to 5e-10 at ``dt = 1e-4`` for ``alpha = 1.1 .. 2`` with ``k_d = b_d^2/(4 m_d)``
(checked in ``tests/time/test_sections.py``).  High-order systems belong to the offline responses.
"""
import numpy as np

from ..errors import ParameterError, check_int
from .weights import SCHEMES, system_sequence

__all__ = ["OnlineToeplitz", "system_sequence", "SCHEMES"]



class OnlineToeplitz:
    """Sample-by-sample solution of ``sum_i A_i x_{n-i} = u_n`` (see module docstring).

    Parameters
    ----------
    A : ndarray, shape (L,) or (B, L)
        System sequence; ``A_0 != 0`` for :meth:`solve`.  Its length bounds the memory used.
    n_steps : int
        Samples that will be taken (sizes the history).
    channels : int, optional
        Number of channels when ``A`` is one shared row (default 1).
    memory : int, optional
        Past samples kept in the sums (short memory); None = all (full memory).
    """

    def __init__(self, A, n_steps, channels=1, memory=None):
        A = np.asarray(A, dtype=float)
        self.n_steps = check_int("n_steps", n_steps, lo=1)
        self.memory = None if memory is None else check_int("memory", memory, lo=1)
        self.shared = A.ndim == 1
        self.channels = check_int("channels", channels, lo=1) if self.shared else A.shape[0]
        L = A.shape[-1] - 1 if self.memory is None else min(A.shape[-1] - 1, self.memory)
        # reversed past coefficients A_L .. A_1: the history sum is one dot product over a slice
        self._past_rev = A[..., 1:L + 1][..., ::-1].copy()
        self.A0 = A[..., 0].copy()
        self.L = L
        # one row per channel: each channel's history is contiguous, so the history sum is one
        # row-wise dot product whose value does not depend on the other channels of the batch
        # (with the history as columns, einsum's summation order changed with the channel count:
        # a design study's numbers then depended on its chunking), and it is cache-friendly
        self.hist = np.zeros((self.channels, self.n_steps))
        self.n = 0

    def past(self):
        """``sum_{i=1}^{min(n, L)} A_i x_{n-i}`` for the next sample ``n``, per channel."""
        k = min(self.n, self.L)
        if k == 0:
            return np.zeros(self.channels)
        window = self.hist[:, self.n - k:self.n]  # x_{n-k} .. x_{n-1}, one row per channel
        coef = self._past_rev[..., self.L - k:]  # A_k .. A_1
        if self.shared:
            return np.einsum("bi,i->b", window, coef)
        return np.einsum("bi,bi->b", coef, window)

    def _push(self, x):
        if self.n >= self.n_steps:
            raise ParameterError(f"history full: n_steps must be > {self.n_steps} for this run")
        self.hist[:, self.n] = x
        self.n += 1

    def solve(self, u):
        """Implicit update: the new sample ``x_n = (u_n - past) / A_0``, pushed and returned.

        Parameters
        ----------
        u : array_like
            The right-hand side ``u_n`` per channel.
        """
        x = (np.asarray(u, dtype=float) - self.past()) / self.A0
        self._push(x)
        return x

    def apply(self, x):
        """Explicit operator: push ``x_n`` and return ``sum_{i>=0} A_i x_{n-i}``.

        Parameters
        ----------
        x : array_like
            The new sample ``x_n`` per channel.
        """
        x = np.asarray(x, dtype=float).reshape(self.channels)
        out = self.past() + self.A0 * x
        self._push(x)
        return out

    @property
    def last(self):
        """The newest sample (zeros before the first)."""
        return self.hist[:, self.n - 1].copy() if self.n else np.zeros(self.channels)

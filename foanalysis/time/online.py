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

:class:`OnlineToeplitz` takes an expanded sequence; :class:`OnlineSystem` steps a whole system
``num/den`` on the cascade of :mod:`foanalysis.time.sections`, equal to the offline response to
round-off (a block of a loop that is stepped sample by sample).  The paper's laws stay on the
expanded sequence (a cascade would cost one history sum per section and sample); for them, the impedance
polynomials ``m_d s^alpha + b_d s + k_d`` of the simulator and the quadruped (``alpha <= 2``), that
form is well conditioned: it agrees with the sectioned realisation to 1e-12 at the simulator's
``dt = 4 ms`` and to 5e-10 at ``dt = 1e-4`` for ``alpha = 1.1 .. 2`` with ``k_d = b_d^2/(4 m_d)``
(checked in ``tests/time/test_sections.py``).  High-order systems belong to the offline responses.
"""
import math

import numpy as np

from ..errors import ParameterError, check_int
from .sections import group_output
from .weights import SCHEMES, system_sequence

__all__ = ["OnlineToeplitz", "OnlineSystem", "system_sequence", "SCHEMES"]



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


class OnlineSystem:
    """``y_n`` of ``num(s)/den(s)`` driven by ``u_n``, one sample at a time, on the sectioned realisation.

    The online form of :func:`foanalysis.time.responses.stepped_response`: the same scheme (GL or
    Lubich's BDF-p with its starting correction), the same cascade of first-order sections in
    ``s^q`` (:mod:`foanalysis.time.sections`), so a high-order block of a loop stepped sample by
    sample is as well conditioned as the offline response, and equal to it to round-off.  Each
    fractional section keeps its full history (O(n) per sample and section); integer-order
    sections are first-order recursions (O(1)).

    Parameters
    ----------
    num, den : str or FOPoly
        Pseudo-polynomials, ``den`` of the higher (or equal) order.
    dt : float
        Step in s, > 0.
    n_steps : int
        Samples that will be taken (sizes the histories).
    scheme : {"gl", "lubich1", "lubich2", "lubich3"}

    Examples
    --------
    >>> sysn = OnlineSystem("1", "s^2 + 2 s + 1", 1e-2, 1001, scheme="lubich2")
    >>> y = [sysn.step(1.0) for _ in range(1001)]
    >>> round(y[-1], 6)   # 1 - 11 e^-10 = 0.9995006
    0.999501
    """

    def __init__(self, num, den, dt, n_steps, scheme="gl"):
        from ..errors import check_positive
        from ..systems.fopoly import parse_fo_poly
        from .lubich import SLOPE_CORRECTION, STARTING_CORRECTION
        from .sections import realise

        if scheme not in SCHEMES:
            raise ParameterError(f"scheme must be one of {', '.join(SCHEMES)}, got {scheme!r}")
        nump, denp = parse_fo_poly(num), parse_fo_poly(den)
        if nump.degree > denp.degree:
            raise ParameterError(f"num/den must be proper: the order of num ({float(nump.degree):g}) must be <= "
                                 f"that of den ({float(denp.degree):g})")
        self.dt = check_positive("dt", dt)
        self.n_steps = check_int("n_steps", n_steps, lo=1)
        self.scheme = scheme
        self.p = 1 if scheme == "gl" else int(scheme[-1])
        self.lubich = scheme != "gl"
        self.strictly_proper = nump.degree < denp.degree
        self.direct = 0.0
        if self.lubich and not self.strictly_proper:
            from .responses import split_feedthrough

            # as offline: the feedthrough G(inf) exactly, the scheme on the strictly proper rest
            self.direct, rest = split_feedthrough(nump.quasi, denp.quasi)
            nump = None if rest.is_zero else rest.to_fopoly()
        self.correction = STARTING_CORRECTION[self.p] if self.lubich else ()
        self.slope_correction = SLOPE_CORRECTION[self.p] if self.lubich else ()
        self.zero_rest = nump is None
        self.n = 0
        self.n_inner = 0  # samples fed to the realisation (Lubich's start at t_1)
        self.u0 = 0.0
        if not self.zero_rest:
            self.real = realise(nump, denp, dt=self.dt, scheme=scheme)  # the offline choice, the same numbers
            self._build(self.real)

    # --- stages ----------------------------------------------------------------------------
    def _build(self, real):
        from .sections import BDF_POLYNOMIALS, factor_roots, pole_groups

        n = self.n_steps
        self.kind = "expanded" if not real.sectioned else ("integer" if real.q == 1 else "fractional")
        if self.kind == "expanded":
            self.A = system_sequence([(c, float(o)) for o, c in real.den], n, self.dt, self.scheme)[0]
            self.B = system_sequence([(c, float(o)) for o, c in real.num], n, self.dt, self.scheme)[0]
            self.hx, self.hy = np.zeros(n), np.zeros(n)
        elif self.kind == "integer":
            self.stages = []
            zeros = list(real.zeros)
            for k, root in enumerate(real.poles):
                cp, rho = factor_roots(root, self.dt, self.p)
                zpoly = None
                if k < len(zeros):
                    zpoly = np.array(BDF_POLYNOMIALS[self.p], dtype=complex) / self.dt
                    zpoly[0] -= zeros[k]
                self.stages.append({"zpoly": zpoly, "zhist": np.zeros(self.p + 1, dtype=complex), "cp": cp,
                                    "inv": 1.0 / np.asarray(rho), "state": np.zeros(len(rho), dtype=complex)})
        else:
            W = system_sequence([(1.0, float(real.q))], n, self.dt, self.scheme)[0]
            self.W_rev = W[1:][::-1].copy()  # W_{n-1} .. W_1: the history sum is one dot product
            self.W0 = W[0]
            self.groups = []
            for poles, zeros in pole_groups(real.zeros, real.poles):
                # complex histories throughout: a complex zero on a real pole's section makes the
                # signals after it complex (their imaginary parts cancel only at the end)
                p = poles[0] if poles else None
                self.groups.append({"p": p, "poles": poles, "zeros": zeros,
                                    "A0": None if p is None else self.W0 - p, "hist": np.zeros(n, dtype=complex)})
        self.gain = real.gain

    def _fractional(self, x, n):
        y = x * self.gain
        for g in self.groups:
            past = 0.0 if n == 0 else np.dot(self.W_rev[self.n_steps - 1 - n:], g["hist"][:n])
            if not g["poles"]:
                # a zero without a pole of its own (as offline): the operator lambda - z applied to y
                g["hist"][n] = y
                y = past + (self.W0 - g["zeros"][0]) * y
                continue
            v = (y - past) / g["A0"]
            g["hist"][n] = v
            y = group_output(g["poles"], g["zeros"], y, v)
        return float(np.real(y))

    def _integer(self, x):
        y = complex(x * self.gain)
        for st in self.stages:
            if st["zpoly"] is not None:
                st["zhist"] = np.roll(st["zhist"], 1)
                st["zhist"][0] = y
                y = complex(np.dot(st["zpoly"], st["zhist"]))
            y = y / st["cp"]
            for i, inv in enumerate(st["inv"]):
                y = y + st["state"][i] * inv
                st["state"][i] = y
        return float(y.real)

    def _expanded(self, x, n):
        self.hx[n] = x
        acc = np.dot(self.B[:n + 1], self.hx[n::-1])
        if n:
            acc -= np.dot(self.A[1:n + 1], self.hy[n - 1::-1])
        y = acc / self.A[0]
        self.hy[n] = y
        return float(y)

    def _advance(self, x):
        k = self.n_inner
        self.n_inner = k + 1
        if k >= self.n_steps:
            raise ParameterError(f"history full: n_steps must be > {self.n_steps} for this run")
        if self.kind == "expanded":
            return self._expanded(x, k)
        if self.kind == "integer":
            return self._integer(x)
        return self._fractional(x, k)

    def step(self, u):
        """Take the input sample ``u_n`` and return the output ``y_n``.

        Parameters
        ----------
        u : float
            The input at ``t_n = n dt``.
        """
        u = float(u)
        if not math.isfinite(u):
            raise ParameterError(f"u must be a finite number, got {u!r}")
        n = self.n
        if n >= self.n_steps:
            raise ParameterError(f"history full: n_steps must be > {self.n_steps} for this run")
        self.n += 1
        if not self.lubich:
            y = self._advance(u)
            return 0.0 if (n == 0 and self.strictly_proper) else y
        if n == 0:
            self.u0 = u
            return self.direct * u
        f = u + (self.correction[n - 1] * self.u0 if n - 1 < len(self.correction) else 0.0)
        if n - 1 < len(self.slope_correction):  # lubich3's slope term b_1 (u_1 - u_0), as offline
            f += self.slope_correction[n - 1] * (u - self.u0)
        return self.direct * u + (0.0 if self.zero_rest else self._advance(f))

"""Discrete-time impedance filters of the position-based scheme, batched over parameter sets.

Every filter maps the force input ``u = e_f - w`` (force error ``e_f = f_e - f_d`` minus the
adaptive compensation force ``w``, see :mod:`foanalysis.paper.simulation.loop`) to the position
correction ``e``; the position command is ``x_c = x_r - e``.  State arrays carry a leading batch
dimension ``B``.  All filters share one timing: the correction ``e_k`` applied over
``[t_k, t_k+1)`` depends on inputs up to ``u_{k-1}`` (one-sample computation delay, as in the
zero-order-hold model of the stability analysis).

Realisations (``kind``)
-----------------------
``io``         ``m_d e'' + b_d e' + k_d e = u`` (eq. 3; eq. 5 with ``k_d = 0``), exact ZOH.
``eq10``       ``(m_d/beta) e'' + b_d/(beta(1-beta)) e' + k_d e = u`` (eq. 10; ``k_d`` term added
               for FO-IC), exact ZOH.  This is the filter the paper's stability derivation assumes.
``beta_mapped`` eq. 9: ``e = [beta/(m_d s^2 + b_d s + k_d) + (1-beta)/(b_d s + k_d)] u``, two parallel
               branches, exact ZOH.  (Eq. 9 and eq. 10 are different filters: see the tests.)  The
               old name ``beta`` is accepted with a DeprecationWarning.
``oustaloup``  ``m_d s^alpha e = m_d s^(alpha-1) (s e)`` with ``s^(alpha-1)`` replaced by Oustaloup's
               filter (``foanalysis.approx.oustaloup.oustaloup_zpk``), realised as a chain of first-order
               sections ``(s - z)/(s - p)`` (bidiagonal state matrix, never polynomial
               coefficients), closed with ``b_d e' + k_d e`` and discretised by exact ZOH (batched
               matrix exponential of the well-conditioned section realisation).
``gl``         ``m_d D^alpha e + b_d e' + k_d e = u`` with the Grunwald-Letnikov operator (eq. 1-2,
               lower terminal t = 0 where e = 0) and a backward difference for ``e'``, solved
               explicitly for the newest sample: ``m_d T^-alpha sum_i C_i e_{k+1-i} + b_d (e_{k+1}
               - e_k)/T + k_d e_{k+1} = u_k``.  Full memory by default (O(k) per step), or a
               short-memory window of ``memory`` samples.  First-order accurate in T.  The default.
``lubich2``,   the same law with Lubich's BDF-2 / BDF-3 convolution weights for ``D^alpha`` and ``d/dt``
``lubich3``    (:mod:`foanalysis.time.lubich`): second/third order in T for smooth inputs.
"""
import numpy as np

from ...deprecation import oustaloup_settings, realisation_name, renamed_kwargs
from ...errors import ParameterError, check_int, check_positive
from ...approx.oustaloup import DEFAULT_BAND, DEFAULT_ORDER, oustaloup_zpk
from ...time.weights import gl_weights

__all__ = ["REALISATIONS", "LinearFilter", "GLFilter", "make_filter", "zoh_discretise"]

REALISATIONS = ("gl", "oustaloup", "beta_mapped", "eq10", "lubich2", "lubich3")


@renamed_kwargs(T="dt")
def zoh_discretise(A, Bu, dt):
    """Exact zero-order-hold discretisation, batched: ``Phi = e^{A dt}``, ``Gamma = int_0^dt e^{As} ds Bu``.

    Parameters
    ----------
    A : ndarray, shape (B, n, n)
    Bu : ndarray, shape (B, n)
    dt : float
        Sample period (``T``: deprecated keyword).

    Returns
    -------
    Phi : ndarray, shape (B, n, n)
    Gamma : ndarray, shape (B, n)
    """
    from scipy.linalg import expm

    nb, n, _ = A.shape
    aug = np.zeros((nb, n + 1, n + 1))
    aug[:, :n, :n] = A * dt
    aug[:, :n, n] = Bu * dt
    E = expm(aug)  # batched over the leading axis
    return E[:, :n, :n], E[:, :n, n]


class LinearFilter:
    """A batched linear filter ``x' = A x + Bu u``, ``e = C x``, discretised exactly (ZOH).

    Parameters
    ----------
    A : ndarray, shape (B, n, n)
        State matrices.
    Bu : ndarray, shape (B, n)
        Input vectors.
    C : array_like, shape (n,) or (B, n)
        Output row ``e = C x``.
    dt : float
        Sample period in s.
    """

    @renamed_kwargs(T="dt")
    def __init__(self, A, Bu, C, dt):
        self.Phi, self.Gamma = zoh_discretise(A, Bu, dt)
        self.C = np.broadcast_to(np.asarray(C, dtype=float), Bu.shape).copy()
        self.x = np.zeros(Bu.shape)

    def output(self):
        """Current correction ``e_k``, shape (B,)."""
        return np.einsum("bn,bn->b", self.C, self.x)

    def update(self, u):
        """Advance one sample with ``u_k`` held over the period.

        Parameters
        ----------
        u : ndarray, shape (B,)
            The input ``u_k`` of each batch member.
        """
        self.x = np.einsum("bij,bj->bi", self.Phi, self.x) + self.Gamma * u[:, None]


class GLFilter:
    """Batched time-stepped realisation of ``m_d D^alpha e + b_d e' + k_d e = u`` (eq. 1-2, 6).

    The one online FO kernel (:class:`foanalysis.time.online.OnlineToeplitz`) with the system sequence
    ``m_d T^-alpha w^(alpha) + b_d T^-1 w^(1) + k_d``: Grunwald-Letnikov weights and a backward
    difference for ``e'`` (``scheme="gl"``, the paper's eq. 1-2, first order), or Lubich's BDF-p
    weights for both (``"lubich2"``, ``"lubich3"``; no starting correction online, the input is not
    known in advance).  Each update solves for the newest sample.

    Paper: eq. 1, eq. 2, eq. 6

    Parameters
    ----------
    m_d, b_d, k_d, alpha : ndarray, shape (B,)
        Impedance parameters per batch member.
    dt : float
        Sample period in s.
    n_steps : int
        Samples to be simulated (history length).
    memory : int, optional
        Short-memory window in samples (None: full memory).
    scheme : {"gl", "lubich2", "lubich3"}
        Convolution weights of ``D^alpha`` and ``d/dt``.
    """

    @renamed_kwargs(T="dt")
    def __init__(self, m_d, b_d, k_d, alpha, dt, n_steps, memory=None, scheme="gl"):
        from ...time.online import OnlineToeplitz
        from ...time.weights import system_sequence

        length = n_steps + 2 if memory is None else min(n_steps + 2, check_int("memory", memory, lo=1) + 1)
        A = system_sequence([(m_d, alpha), (b_d, 1.0), (k_d, 0.0)], length, dt, scheme)
        if A.shape[0] != m_d.shape[0]:
            A = np.repeat(A, m_d.shape[0], axis=0)
        self.kernel = OnlineToeplitz(A, n_steps + 1)
        self.e = np.zeros(m_d.shape[0])

    def output(self):
        return self.e.copy()

    def update(self, u):
        """Advance one sample: solve for the newest correction ``e_k+1`` with ``u_k``.

        Parameters
        ----------
        u : ndarray, shape (B,)
            The input ``u_k`` of each batch member.
        """
        self.e = self.kernel.solve(u)


def _two_state(M, Bd, K):
    nb = M.shape[0]
    A = np.zeros((nb, 2, 2))
    A[:, 0, 1] = 1.0
    A[:, 1, 0] = -K / M
    A[:, 1, 1] = -Bd / M
    Bu = np.zeros((nb, 2))
    Bu[:, 1] = 1.0 / M
    return A, Bu, np.array([1.0, 0.0])


def _beta_mapped(m_d, b_d, k_d, beta):
    nb = m_d.shape[0]
    A = np.zeros((nb, 3, 3))
    A[:, 0, 1] = 1.0
    A[:, 1, 0] = -k_d / m_d
    A[:, 1, 1] = -b_d / m_d
    A[:, 2, 2] = -k_d / b_d
    Bu = np.stack([np.zeros(nb), beta / m_d, (1.0 - beta) / b_d], axis=1)
    return A, Bu, np.array([1.0, 0.0, 1.0])


def _oustaloup(m_d, b_d, k_d, alpha, band, order):
    """State (e, xi_1..xi_n): xi' = A_o xi + 1 v, s^f v ~ g (v + d . xi), v = e'."""
    nb = m_d.shape[0]
    uniq, inv = np.unique(alpha, return_inverse=True)
    zpk = [oustaloup_zpk(a - 1.0, band, order) for a in uniq]  # one filter per distinct order
    p = np.stack([z[1] for z in zpk])[inv]                # (B, n) poles
    d = p - np.stack([z[0] for z in zpk])[inv]            # (B, n) p - z of each section
    g = np.array([z[2] for z in zpk])[inv]                # (B,)
    n = 1 + p.shape[1]
    lower = np.tril(np.ones((n - 1, n - 1)), -1)
    Ao = lower[None, :, :] * d[:, None, :]
    Ao[:, np.arange(n - 1), np.arange(n - 1)] = p
    D = m_d * g + b_d
    # v = (u - k_d e - m_d g d . xi) / D
    v_row = np.concatenate(((-k_d / D)[:, None], -(m_d * g / D)[:, None] * d), axis=1)  # (B, n)
    A = np.zeros((nb, n, n))
    A[:, 0, :] = v_row
    A[:, 1:, 1:] = Ao
    A[:, 1:, :] += v_row[:, None, :]
    Bu = np.repeat((1.0 / D)[:, None], n, axis=1)
    C = np.zeros(n)
    C[0] = 1.0
    return A, Bu, C


@renamed_kwargs(T="dt")
def make_filter(kind, m_d, b_d, k_d, alpha, dt, n_steps, memory=None, band=DEFAULT_BAND, order=DEFAULT_ORDER, N=None):
    """Build a batched impedance filter.

    Paper: eq. 1, eq. 2, eq. 3, eq. 9, eq. 10

    Parameters
    ----------
    kind : {"io", "gl", "lubich2", "lubich3", "oustaloup", "beta_mapped", "eq10"}
        Realisation (module docstring; ``"beta"`` is the deprecated name of ``"beta_mapped"``).
    m_d, b_d, k_d, alpha : ndarray, shape (B,)
        Impedance parameters per batch member; ``beta = alpha - 1``.
    dt : float
        Sample period (``T``: deprecated keyword).
    n_steps : int
        Number of samples to be simulated (GL history length).
    memory : int, optional
        GL short-memory window in samples (None = full memory).
    band : (float, float)
        Oustaloup band ``(wb, wh)`` in rad/s; default (1e-2, 1e3) (Nyquist is pi/T = 785 rad/s).
    order : int
        Oustaloup order N (2N+1 sections).
    N : int, optional
        Deprecated spelling of ``order``.

    Returns
    -------
    LinearFilter or GLFilter

    Raises
    ------
    ParameterError
        Unknown ``kind``, or ``alpha`` outside (1, 2) for the beta-based forms.
    """
    T = check_positive("dt", dt)
    kind = realisation_name(kind, "make_filter(kind)")
    band, order = oustaloup_settings(band, order, "make_filter", N=N, default_order=DEFAULT_ORDER)
    m_d, b_d, k_d, alpha = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (m_d, b_d, k_d, alpha)))
    m_d, b_d, k_d, alpha = (np.atleast_1d(v).astype(float) for v in (m_d, b_d, k_d, alpha))
    if kind == "io":
        return LinearFilter(*_two_state(m_d, b_d, k_d), T)
    if kind in ("gl", "lubich2", "lubich3"):
        return GLFilter(m_d, b_d, k_d, alpha, T, n_steps, memory, scheme=kind)
    if kind in ("beta_mapped", "eq10", "oustaloup"):
        if np.any(alpha <= 1.0) or np.any(alpha >= 2.0):
            bad = alpha[(alpha <= 1.0) | (alpha >= 2.0)][0]
            raise ParameterError(f"alpha must be in (1, 2) for the {kind} realisation (beta = alpha - 1 in (0, 1)), got {bad:g}")
        beta = alpha - 1.0
        if kind == "eq10":
            return LinearFilter(*_two_state(m_d / beta, b_d / (beta * (1.0 - beta)), k_d), T)
        if kind == "beta_mapped":
            return LinearFilter(*_beta_mapped(m_d, b_d, k_d, beta), T)
        return LinearFilter(*_oustaloup(m_d, b_d, k_d, alpha, band, order), T)
    raise ParameterError(f"realisation must be one of io, {', '.join(REALISATIONS)}, got {kind!r}")

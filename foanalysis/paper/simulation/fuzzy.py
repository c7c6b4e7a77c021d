"""Mamdani fuzzy scheduler of the update rate ``sigma`` (Sec. 3.4, Table 1, eq. 21-23), vectorised.

Choices the paper leaves open (documented, not tuned):

* **Universe.**  Inputs and output live on the fuzzy universe ``[-10, 10]`` ("a threshold of 10",
  Sec. 3.4) with seven triangular sets NB, NM, NS, ZO, PS, PM, PB centred at ``-10, -20/3, ..., 10``,
  each of half-width ``10/3`` (neighbours cross at 0.5; the outer sets peak at the universe edges).
  Inputs are clipped to the universe, so NB/PB act as shoulders.
* **Input scaling.**  ``x = 10 e_f / X_ef`` and ``dx = 10 de_f / X_def`` with ``X_ef = |F_d|``
  (the force error at first contact is ``-F_d``, so the largest error just reaches the edge) and
  ``X_def = 10 |F_d| / s`` (a change of ``F_d`` within ~0.1 s, the closed-loop contact time scale):
  30 N and 300 N/s at the paper's ``F_d = 30 N`` (:func:`input_scales`).  The simulator takes
  ``F_d`` from its scenario; a scheduler built directly defaults to the paper's.
* **Output mapping.**  Eq. 22-23 as printed (``sigma = (B_sigma/10) sigma*``) would map the
  negative sets onto negative update rates, i.e. positive feedback.  Table 1 gives NB for large
  errors (contact transient) and PB near zero error (steady tracking), matching Sec. 2.2's "low
  update rate at contact, high in steady state", so we map NB..PB affinely onto
  ``[sigma_min, sigma_max]`` (Sec. 4.1's range, ``[0, 0.05]``):
  ``sigma = sigma_min + (sigma_max - sigma_min) (sigma* + 10) / 20`` (with ``sigma_min = 0``,
  ``Q_sigma = sigma_max/10`` of eq. 22 applied to ``(sigma* + 10)/2``); sigma is clipped into
  ``[sigma_min, sigma_max]``.
* **Defuzzification.**  ``"centroid"`` (default): Mamdani min implication, max aggregation, centre
  of gravity of the aggregated set on a grid of ``n_grid`` points -- what the text says
  ("center of gravity").  ``"weighted"``: eq. 21 as printed, a weighted average of the output-set
  centres with rule weights ``A_j(e_f) B_j(de_f)`` (product).  We default to the centroid because the
  text names it and because eq. 21 is not a centre of gravity of any set.
"""
import numpy as np

from ...errors import ParameterError, check_int, check_positive
from ..params import PAPER_SCENARIO

__all__ = ["LABELS", "RULE_TABLE", "CENTRES", "DEFAULT_DEFUZZ", "input_scales", "memberships", "FuzzyScheduler"]

LABELS = ("NB", "NM", "NS", "ZO", "PS", "PM", "PB")
CENTRES = np.linspace(-10.0, 10.0, 7)
_HALF_WIDTH = 10.0 / 3.0
DEFAULT_DEFUZZ = "centroid"  # what the text says ("center of gravity"); "weighted" is eq. 21

# Table 1 exactly as printed: rows e_f NB..PB, columns de_f NB..PB.
RULE_TABLE = (
    ("NB", "NB", "NM", "PM", "NM", "NB", "NB"),
    ("NB", "NB", "NM", "PM", "NM", "NB", "NB"),
    ("NM", "NM", "NS", "PS", "NS", "NM", "NM"),
    ("NM", "ZO", "PM", "PB", "PM", "ZO", "NM"),
    ("NM", "NM", "NS", "PS", "NS", "NM", "NM"),
    ("NB", "NB", "NM", "PM", "NM", "NB", "NB"),
    ("NB", "NB", "NM", "PM", "NM", "NB", "NB"),
)
_RULE_IDX = np.array([[LABELS.index(c) for c in row] for row in RULE_TABLE])


def input_scales(F_d):
    """The default input scales ``(X_ef, X_def) = (|F_d|, 10 |F_d| / s)`` for the force step ``F_d``.

    Parameters
    ----------
    F_d : float
        Desired force step in N.

    Returns
    -------
    (float, float)
        ``X_ef`` in N, ``X_def`` in N/s.

    Examples
    --------
    >>> input_scales(30.0)
    (30.0, 300.0)
    """
    return abs(F_d), 10.0 * abs(F_d)


def memberships(x):
    """Grades of the seven triangular sets at ``x`` (clipped to [-10, 10]); shape ``x.shape + (7,)``.

    Paper: Fig. 4

    Parameters
    ----------
    x : float or array_like
        Points of the fuzzy universe.
    """
    x = np.clip(np.asarray(x, dtype=float), -10.0, 10.0)
    return np.clip(1.0 - np.abs(x[..., None] - CENTRES) / _HALF_WIDTH, 0.0, 1.0)


class FuzzyScheduler:
    """Table-1 scheduler ``sigma(e_f, de_f)`` in ``[sigma_min, sigma_max]`` (Sec. 3.4).

    Paper: Table 1, eq. 21, eq. 22, eq. 23

    Parameters
    ----------
    sigma_max : float
        Upper update rate (``--sigma`` of the fuzzy controllers), >= ``sigma_min``.
    X_ef : float, optional
        Force-error scale in N; default ``|F_d|`` of the paper's scenario, 30 N.
    X_def : float, optional
        Force-error-rate scale in N/s; default ``10 |F_d|`` per second, 300 N/s.
    defuzz : {"centroid", "weighted"}
        Centre of gravity (default) or eq. 21 weighted average.
    n_grid : int
        Points of the output universe for the centroid (default 201).
    sigma_min : float
        Lower update rate, the image of NB, in [0, sigma_max] (default 0;
        :attr:`foanalysis.paper.params.ContactScenario.sigma_min` in the simulator).

    Examples
    --------
    >>> s = FuzzyScheduler(0.05)
    >>> round(float(s(0.0, 0.0)), 4)   # ZO, ZO -> PB alone: centroid 10 - 10/9 -> 0.05 * 18.89 / 20
    0.0472
    """

    def __init__(self, sigma_max, X_ef=None, X_def=None, defuzz=DEFAULT_DEFUZZ, n_grid=201, sigma_min=0.0):
        self.sigma_max = check_positive("sigma_max", sigma_max, allow_zero=True)
        self.sigma_min = check_positive("sigma_min", sigma_min, allow_zero=True)
        if self.sigma_min > self.sigma_max:
            raise ParameterError(f"sigma_min must be in [0, sigma_max={self.sigma_max:g}], got {self.sigma_min:g}")
        default_ef, default_def = input_scales(PAPER_SCENARIO.F_d)
        self.X_ef = check_positive("X_ef", default_ef if X_ef is None else X_ef)
        self.X_def = check_positive("X_def", default_def if X_def is None else X_def)
        if defuzz not in ("centroid", "weighted"):
            raise ParameterError(f"defuzz must be one of centroid, weighted, got {defuzz!r}")
        self.defuzz = defuzz
        self.grid = np.linspace(-10.0, 10.0, check_int("n_grid", n_grid, lo=3))
        self._out_mf = memberships(self.grid).T  # (7, n_grid)

    def firing(self, e_f, de_f):
        """Rule strengths (min t-norm), shape ``(..., 7, 7)`` (rows e_f sets, columns de_f sets).

        Paper: Table 1

        Parameters
        ----------
        e_f : float or array_like
            Force error ``f_e - f_d`` in N.
        de_f : float or array_like
            Its rate in N/s (broadcast with ``e_f``).
        """
        mu_e = memberships(10.0 * np.asarray(e_f, dtype=float) / self.X_ef)
        mu_d = memberships(10.0 * np.asarray(de_f, dtype=float) / self.X_def)
        if self.defuzz == "weighted":
            return mu_e[..., :, None] * mu_d[..., None, :]
        return np.minimum(mu_e[..., :, None], mu_d[..., None, :])

    def crisp(self, e_f, de_f):
        """Defuzzified output ``sigma*`` on the fuzzy universe [-10, 10].

        Paper: eq. 21

        Parameters
        ----------
        e_f : float or array_like
            Force error ``f_e - f_d`` in N.
        de_f : float or array_like
            Its rate in N/s (broadcast with ``e_f``).
        """
        w = self.firing(e_f, de_f)
        flat = w.reshape(w.shape[:-2] + (49,))
        if self.defuzz == "weighted":
            c = CENTRES[_RULE_IDX.ravel()]
            return np.sum(flat * c, axis=-1) / np.sum(flat, axis=-1)
        # strength of each output set = max over the rules that conclude it
        strength = np.stack([np.max(np.where(_RULE_IDX.ravel() == j, flat, 0.0), axis=-1)
                             for j in range(7)], axis=-1)
        agg = np.max(np.minimum(strength[..., :, None], self._out_mf), axis=-2)
        # centre of gravity of the piecewise-linear interpolant of the sampled set (exact per segment)
        y0, y1 = self.grid[:-1], self.grid[1:]
        m0, m1 = agg[..., :-1], agg[..., 1:]
        hstep = y1 - y0
        area = np.sum(hstep * (m0 + m1), axis=-1) / 2.0
        moment = np.sum(hstep * ((2 * y0 + y1) * m0 + (y0 + 2 * y1) * m1), axis=-1) / 6.0
        return moment / area

    def __call__(self, e_f, de_f):
        """``sigma`` in ``[sigma_min, sigma_max]`` (eq. 22-23 with the affine map of the module docstring).

        Paper: eq. 22, eq. 23, Fig. 5

        Parameters
        ----------
        e_f : float or array_like
            Force error ``f_e - f_d`` in N.
        de_f : float or array_like
            Its rate in N/s (broadcast with ``e_f``).
        """
        s_star = self.crisp(e_f, de_f)
        lo, hi = self.sigma_min, self.sigma_max
        return np.clip(lo + (hi - lo) * (s_star + 10.0) / 20.0, lo, hi)

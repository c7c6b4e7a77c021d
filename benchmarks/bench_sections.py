"""Sectioned realisation against the expanded form: the cost of stepping high-order systems right.

* ours: :func:`foanalysis.time.sections.solve_realisation` on :func:`~foanalysis.time.sections.realise`
  (a cascade of first-order sections in ``s^q``; integer orders as first-order recursions);
* baseline: the same function on the expanded form (``realise(..., max_degree=0)``), i.e. the
  scheme as it ran before the sections: one Toeplitz solve of ``sum_k a_k dt^-alpha_k w^(alpha_k)``.

Both run the Grunwald-Letnikov scheme on the same step input at equal N (horizon 10 s).  Exact
values: ``1/(s^1.3+1)`` by the Mittag-Leffler series (mpmath, 40 digits), ``1/(s+1)^6`` by
``1 - e^-t sum_{j<6} t^j/j!``, ``1/(s^0.8+1)^5``, ``1/(0.8s^2.2+0.5s^0.9+1)`` and the five distinct
poles ``1/((s^0.8+1)*(s^0.8+2)*(s^0.8+3)*(s^0.8+4)*(s^0.8+5))`` by mpmath's Talbot inversion at 30
digits.  "ours" is what the toolkit runs at that step: the sections, or the expanded form where
:func:`foanalysis.time.sections.expanded_roundoff` judges it well conditioned; where every pole is
stable for the scheme (:func:`foanalysis.time.sections.contour_applies`, all the systems here) the
sections' whole kernel comes from its generating function on a circle (one FFT,
:func:`foanalysis.time.sections.contour_kernel`) and one FFT convolution, no Toeplitz solve.  The
last rows are the error-against-step curves of old and new on ``1/(s+1)^6``, GL and BDF3.
"""
import math

from _timing import make_row, side_by_side

__all__ = ["run"]

T_END = 10.0
POINTS = (0.5, 1.0, 2.0, 5.0, 10.0)
DISTINCT5 = "1/((s^0.8+1)*(s^0.8+2)*(s^0.8+3)*(s^0.8+4)*(s^0.8+5))"  # five distinct FO poles


def _exact(name):
    import mpmath as mp

    if name == "1/(s+1)^6":
        return [float(1 - mp.exp(-x) * mp.fsum(mp.mpf(x) ** j / mp.factorial(j) for j in range(6))) for x in POINTS]
    if name == "1/(s^1.3+1)":
        from bench_step import mittag_leffler

        return [1.0 - mittag_leffler(1.3, -x**1.3) for x in POINTS]
    den = {"1/(s^0.8+1)^5": lambda s: (s ** mp.mpf(0.8) + 1) ** 5,
           "1/(0.8s^2.2+0.5s^0.9+1)": lambda s: mp.mpf(0.8) * s ** mp.mpf(2.2) + mp.mpf(0.5) * s ** mp.mpf(0.9) + 1,
           DISTINCT5: lambda s: mp.fprod(s ** mp.mpf(0.8) + k for k in range(1, 6))}[name]
    with mp.workdps(30):
        return [float(mp.invertlaplace(lambda s: 1 / (s * den(s)), x, method="talbot")) for x in POINTS]


def _solvers(name, n, scheme):
    import numpy as np

    from foanalysis.systems import fotf
    from foanalysis.time.sections import realise, solve_realisation

    from foanalysis.time.lubich import STARTING_CORRECTION

    g = fotf(name)
    num, den = g.num.to_fopoly(), g.den.to_fopoly()
    dt = T_END / n
    # ours: what the toolkit runs at this step (sections, or the expanded form where it is well conditioned)
    new, old = realise(num, den, dt=dt, scheme=scheme), realise(num, den, max_degree=0)
    if scheme == "gl":
        u = np.ones(n + 1)
        return (lambda: solve_realisation(new, u, dt, scheme)), (lambda: solve_realisation(old, u, dt, scheme)), dt, new
    # Lubich: y_1.. from the corrected right-hand side (as foanalysis.time.lubich.lubich_solve), y_0 = 0
    f = np.ones(n)
    for j, a in enumerate(STARTING_CORRECTION[int(scheme[-1])], start=1):
        f[j - 1] += a

    def lubich(real):
        return np.concatenate(([0.0], solve_realisation(real, f, dt, scheme)))

    return (lambda: lubich(new)), (lambda: lubich(old)), dt, new


def _err(y, dt, exact):
    import numpy as np

    with np.errstate(all="ignore"):
        got = np.array([y[round(p / dt)] for p in POINTS])
        e = float(np.max(np.abs(got - np.array(exact))))
    return e if math.isfinite(e) else float("inf")


def run(quick=False):
    import warnings

    rows = []
    for name in ("1/(s^1.3+1)", "1/(s+1)^6", "1/(s^0.8+1)^5", "1/(0.8s^2.2+0.5s^0.9+1)", DISTINCT5):
        exact = _exact(name)
        for n in ((10_000,) if quick else (10_000, 100_000)):
            ours, base, dt, real = _solvers(name, n, "gl")
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                med, res = side_by_side({"new": ours, "old": base}, repeats=3 if quick else 7)
            rows.append(make_row(f"sections {name}, GL", n, f"sectioned ({real.describe()})",
                                 "expanded form (the scheme before)", med["new"], med["old"],
                                 _err(res["new"], dt, exact), _err(res["old"], dt, exact),
                                 "max abs error at t=0.5,1,2,5,10", target=1 / 1.5,
                                 note="target: the sections cost at most 1.5x the expanded form"))
    exact = _exact("1/(s+1)^6")
    for scheme in ("gl", "lubich3"):
        curve_new, curve_old = [], []
        for n in (100, 1_000, 10_000, 100_000):
            ours, base, dt, _ = _solvers("1/(s+1)^6", n, scheme)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                curve_new.append(f"{dt:g}: {_err(ours(), dt, exact):.1e}")
                curve_old.append(f"{dt:g}: {_err(base(), dt, exact):.1e}")
        rows.append(make_row(f"sections 1/(s+1)^6 error vs dt, {scheme}", "dt 0.1..1e-4", "sectioned", "expanded",
                             None, None, None, None, "max abs error at t=0.5,1,2,5,10",
                             note=f"new {', '.join(curve_new)} | old {', '.join(curve_old)}"))
    return rows


if __name__ == "__main__":
    import json

    print(json.dumps(run(quick=True), indent=1))

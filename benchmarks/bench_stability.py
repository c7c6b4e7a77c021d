"""Stability region, 200 x 200 grid of exact sampled-data spectral radii: batched against a loop.

* ours: ``foanalysis.paper.regions.stability_region("sigma", "beta", points=200)`` (default ranges
  sigma 0-0.5, beta 0.02-0.98, paper values T = 4 ms, m_d = 1, b_d = 44, k_e = 8000): one batched
  ``eigvals`` over 40 000 3x3 ZOH state matrices, plus the three sigma bounds on the grid;
* baseline: a Python loop over grid points calling the scalar path
  ``foanalysis.paper.sampled_data.spectral_radius(sigma, beta, ...)`` once per point.  The loop is timed on
  a subset of the grid (every k-th point) and scaled to 40 000 points: the table says so.

Accuracy: both against an independent high-precision re-derivation at a few grid points: the ZOH
matrices from ``mpmath.expm`` of the augmented continuous system of eq. 10 (not the closed forms
the package uses), the adaptive law of eq. 11 (``rho_k = rho_{k-1} + (sigma/B) k_e e_{k-1}``,
``B = b_d / (beta (1 - beta))``), and ``mpmath.eig`` at 30 digits.
"""
from _timing import make_row, side_by_side

__all__ = ["run", "mp_spectral_radius"]

FIXED = {"T": 0.004, "m_d": 1.0, "b_d": 44.0, "k_e": 8000.0}


def mp_spectral_radius(sigma, beta, T, m_d, b_d, k_e, dps=30):
    """Spectral radius of the ZOH loop of eq. 10-11 (update "previous") in mpmath."""
    import mpmath as mp

    with mp.workdps(dps):
        sigma, beta, T, m_d, b_d, k_e = (mp.mpf(v) for v in (sigma, beta, T, m_d, b_d, k_e))
        M, B = m_d / beta, b_d / (beta * (1 - beta))
        # d/dt (e, e', u) = [[0, 1, 0], [0, -B/M, 1/M], [0, 0, 0]] (e, e', u): u held over T.
        aug = mp.matrix([[0, 1, 0], [0, -B / M, 1 / M], [0, 0, 0]]) * T
        E = mp.expm(aug)
        phi = [[E[0, 0], E[0, 1]], [E[1, 0], E[1, 1]]]
        gam = [E[0, 2], E[1, 2]]
        # State (e, e', r), u = e_f - B r = -k_e e - B r; r_{k+1} = r_k + (sigma/B) k_e e_k.
        A = mp.matrix(3, 3)
        for i in range(2):
            A[i, 0] = phi[i][0] - gam[i] * k_e
            A[i, 1] = phi[i][1]
            A[i, 2] = -gam[i] * B
        A[2, 0] = sigma * k_e / B
        A[2, 2] = 1
        ev = mp.eig(A, left=False, right=False)
        return float(max(abs(v) for v in ev))


def run(quick=False):
    import numpy as np
    from foanalysis.paper.regions import stability_region
    from foanalysis.paper.sampled_data import spectral_radius

    pts = 200
    n_total = pts * pts
    reg = stability_region("sigma", "beta", points=pts, **FIXED)  # grid axes, once
    S, Bt = np.meshgrid(reg.x, reg.y)
    stride = 50 if quick else 10  # 800 or 4000 loop points
    idx = np.arange(0, n_total, stride)
    sub = list(zip(S.ravel()[idx], Bt.ravel()[idx]))

    def loop():
        return np.array([spectral_radius(s, b, FIXED["T"], FIXED["m_d"], FIXED["b_d"], FIXED["k_e"])
                         for s, b in sub])

    med, res = side_by_side(
        {"radii": lambda: spectral_radius(S, Bt, FIXED["T"], FIXED["m_d"], FIXED["b_d"], FIXED["k_e"]),
         "region": lambda: stability_region("sigma", "beta", points=pts, **FIXED), "loop": loop},
        repeats=3 if quick else 5,
    )
    rad = np.asarray(res["radii"])
    if not np.array_equal(rad, np.asarray(res["region"].spectral_radius)):
        raise AssertionError("stability_region and batched spectral_radius disagree")
    loop_rad = res["loop"]
    t_loop = med["loop"] * n_total / len(sub)
    agree = float(np.max(np.abs(rad.ravel()[idx] - loop_rad)))
    # mpmath oracle at a few points spread over the grid (both paths are checked there).
    check = np.linspace(0, n_total - 1, 5 if quick else 9).astype(int)
    exact = np.array([mp_spectral_radius(S.ravel()[k], Bt.ravel()[k], **FIXED) for k in check])
    ours_err = float(np.max(np.abs(rad.ravel()[check] - exact)))
    loop_at = np.array([spectral_radius(S.ravel()[k], Bt.ravel()[k], **FIXED) for k in check])
    peer_err = float(np.max(np.abs(loop_at - exact)))
    note = (f"loop timed on {len(sub)} of {n_total} points ({med['loop']:.3f} s) and scaled x{n_total / len(sub):.0f}; "
            f"max |batched - loop| = {agree:.1e}; mpmath check at {len(check)} points")
    kind = "max abs error of spectral radius vs mpmath expm+eig (30 digits)"
    size = f"{pts}x{pts}"
    return [make_row("spectral radii on a grid (sigma x beta), exact ZOH", size, "spectral_radius on the grid (batched)",
                     "loop of scalar spectral_radius", med["radii"], t_loop, ours_err, peer_err, kind,
                     target=50.0, note=note),
            make_row("stability_region (radii + 3 sigma-bound grids)", size, "stability_region",
                     "loop of scalar spectral_radius", med["region"], t_loop, ours_err, peer_err, kind,
                     target=50.0, note="same loop baseline; ours also computes eq. 20, derived and exact-sampled bounds"),
            *fo_rows(quick)]


FO_POLY = [("1.234", 1.0), ("0.567", 2.0), ("0", 3.0)]  # issue 28: s^1.234 + 2 s^0.567 + 3


def _companion_verdict(terms, step):
    """FOMCON's ``isstable``: orders rounded to ``step``, roots of the dense Q (companion eigenvalues)."""
    import math

    import numpy as np

    degs = [int(round(float(a) / step)) for a, _ in terms]
    c = np.zeros(degs[0] + 1)
    for d, v in zip(degs, (v for _, v in terms)):
        c[degs[0] - d] = v
    w = np.roots(c)
    return bool(np.all(np.abs(np.angle(w)) > step * math.pi / 2)), degs[0]


def fo_rows(quick=False):
    """Matignon's test of ``s^1.234 + 2 s^0.567 + 3`` against the companion eigenproblem (FOMCON's way).

    * ours: ``fo_stability`` (the zeros on the principal sheet only, ``systems/sheet_roots.py``, plus the
      argument principle along the imaginary axis), exact orders (q = 0.001, degree 1234 in w);
    * baselines: ``numpy.roots`` of the dense Q with the orders rounded to 0.01 (degree 123, what
      FOMCON's ``isstable`` solves) and to 0.001 (degree 1234, the exact companion eigenproblem; timed
      once, and with ``--quick`` estimated from degree 400 by the cubic law, the note says so); the
      previous default (Aberth on every root of Q) in the note.
    """
    from foanalysis.systems.fopoly import FOPoly
    from foanalysis.systems.stability import fo_stability, matignon_test

    poly = FOPoly.from_terms(FO_POLY)
    med, res = side_by_side({"ours": lambda: fo_stability(poly),
                             "fomcon": lambda: _companion_verdict(FO_POLY, 0.01),
                             "aberth": lambda: matignon_test(poly, solver="aberth")},
                            repeats={"ours": 21 if quick else 51, "fomcon": 7 if quick else 21, "aberth": 3})
    ours = res["ours"]
    verdicts = {ours.stable, ours.argument_principle.stable, res["aberth"].stable, res["fomcon"][0]}
    if len(verdicts) != 1:
        raise AssertionError(f"verdicts differ: {verdicts}")
    if quick:
        import numpy as np

        from _timing import time_once

        t400, _ = time_once(lambda: np.roots(np.r_[1.0, np.zeros(399), 3.0]))
        t_exact, how = t400 * (1234 / 400) ** 3, "estimated from degree 400 x (1234/400)^3"
    else:
        from _timing import time_once

        t_exact, _ = time_once(lambda: _companion_verdict(FO_POLY, 0.001))
        how = "timed once"
    note = (f"same verdict ({ours.stable}) by all; previous default (Aberth, all 1234 roots) {med['aberth']:.3f} s "
            f"= {med['aberth'] / med['ours']:.0f}x ours")
    job = "FO stability of s^1.234 + 2 s^0.567 + 3 (Matignon, q = 0.001)"
    return [make_row(job, "degree 1234", "fo_stability (principal-sheet zeros)",
                     "companion eigenvalues, orders rounded to 0.01 (FOMCON isstable, degree 123)",
                     med["ours"], med["fomcon"], target=1.0, note=note),
            make_row(job, "degree 1234", "fo_stability (principal-sheet zeros)",
                     "companion eigenvalues, orders rounded to 0.001 (exact, degree 1234)",
                     med["ours"], t_exact, target=1.0, note=how)]


if __name__ == "__main__":
    import json

    print(json.dumps(run(quick=True), indent=1))

"""Exact and approximate Bode on 10^5 frequencies against python-control's ``frequency_response``.

Grid: ``omega = logspace(-3, 5, 10^5)`` rad/s (the Oustaloup band is 1e-2..1e3, the grid goes a
decade beyond it on each side).

* approximate: Oustaloup's filter of ``s^0.3`` (N = 5, 11 zero/pole pairs; and N = 20, 41 pairs).
  ours: ``foanalysis.approx.oustaloup.zpk_response(*oustaloup_zpk(0.3, (1e-2, 1e3), N), omega)``;
  peer: ``control.frequency_response(oustaloup(0.3, (1e-2, 1e3), N), omega)``, the same filter as a
  ``control.TransferFunction`` (polynomial coefficients).  Exact: the same rational function
  (same float zeros, poles, gain) evaluated as a product in mpmath at 30 digits on 200 grid points.
* exact FO admittance ``Y = 1 / (m_d (jw)^1.3 + b_d jw)`` (eq. 6, paper m_d = 1, b_d = 44, rho = 0):
  ours ``foanalysis.paper.impedance.fo_admittance(omega)``; peer: python-control has no FO model, so its
  route is ``frequency_response`` of the Oustaloup-approximated admittance
  (``approximate_admittance().tf``, N = 5).  Exact: mpmath at 30 digits on 200 grid points.
  The peer's error there is the approximation's, not round-off: that is the point of the row.

* python-control's ``bode_plot`` of an FO system (issue 28): ``control.bode_plot(G)`` of the exact
  ``G = 1 / (m_d s^1.3 + b_d s)`` (an FOTF is a ``control.TransferFunction``) against
  ``control.bode_plot`` of its Oustaloup approximation ``G.approximate("oustaloup", (1e-2, 1e3), 5)``
  (a ``StateSpace``), each drawn on a new figure that is then closed; once on python-control's
  default grid (its own choice from poles and zeros) and once on 10^3 given frequencies.  Error:
  the plotted magnitude against the mpmath FO admittance at 200 of the given frequencies.

Errors are max relative errors ``|H - H_exact| / |H_exact|`` at the check points.
"""
from _timing import make_row, side_by_side

__all__ = ["run"]

R = 0.3
BAND = (1e-2, 1e3)


def _mp_zpk(zeros, poles, gain, omega, dps=30):
    import mpmath as mp
    import numpy as np

    out = []
    with mp.workdps(dps):
        for w in omega:
            s = mp.mpc(0, w)
            v = mp.mpf(gain)
            for z in zeros:
                v *= s - mp.mpc(complex(z))
            for p in poles:
                v /= s - mp.mpc(complex(p))
            out.append(complex(v))
    return np.array(out)


def _mp_fo_admittance(omega, alpha, m_d, b_d, dps=30):
    import mpmath as mp
    import numpy as np

    out = []
    with mp.workdps(dps):
        for w in omega:
            w = mp.mpf(w)
            s_a = w**alpha * mp.expjpi(mp.mpf(alpha) / 2)  # principal branch (j w)^alpha
            out.append(complex(1 / (m_d * s_a + b_d * mp.mpc(0, w))))
    return np.array(out)


def _rel(a, b):
    import numpy as np

    return float(np.max(np.abs(a - b) / np.abs(b)))


def _pairs(zeros, poles, gain, omega):
    """Same product, one zero/pole pair at a time (loop over the factors, vectorised over omega).

    A candidate fast path for ``zpk_response``: it never builds the ``(n_omega, n_factors)``
    array whose last-axis ``prod`` is one short strided reduction per frequency.
    """
    import numpy as np

    s = 1j * np.asarray(omega, dtype=float)
    zeros, poles = np.asarray(zeros), np.asarray(poles)
    h = np.full(s.shape, complex(gain))
    m = min(len(zeros), len(poles))
    for z, p in zip(zeros[:m], poles[:m]):
        h *= (s - z) / (s - p)
    for z in zeros[m:]:
        h *= s - z
    for p in poles[m:]:
        h /= s - p
    return h


def _plotted_magnitude(sys, omega=None):
    """``control.bode_plot(sys[, omega])`` on a new figure, closed after; (omega, |H|) as drawn."""
    import control
    import matplotlib.pyplot as plt

    plt.figure()
    cp = control.bode_plot(sys, omega, dB=False)
    (line,) = cp.axes[0, 0].get_lines()
    out = line.get_xdata(), line.get_ydata()
    plt.close(cp.figure)
    return out


def bode_plot_rows(quick=False):
    """python-control's ``bode_plot`` of an FO system against that of its N = 5 Oustaloup approximation."""
    import control
    import matplotlib
    import numpy as np

    matplotlib.use("Agg")
    from foanalysis import fotf
    from foanalysis.paper.params import ImpedanceParams

    params = ImpedanceParams()
    G = fotf(f"1/({params.m_d:g}*s^{params.alpha:g} + {params.b_d:g}*s)")
    approx = G.approximate("oustaloup", band=BAND, order=5)
    omega = np.logspace(-3, 5, 1000)
    check = np.linspace(0, omega.size - 1, 200).astype(int)
    exact = np.abs(_mp_fo_admittance(omega[check], params.alpha, params.m_d, params.b_d))
    reps = 5 if quick else 15
    rows = []
    for label, w in (("default grid", None), ("10^3 given frequencies", omega)):
        med, res = side_by_side({"ours": lambda: _plotted_magnitude(G, w), "control": lambda: _plotted_magnitude(approx, w)},
                                repeats=reps)
        errs = (None, None) if w is None else tuple(_rel(res[k][1][check], exact) for k in ("ours", "control"))
        # what bode_plot computes before it draws: python-control's own frequency_response on its grid
        calc, _ = side_by_side({"ours": lambda: control.frequency_response(G, res["ours"][0]),
                                "control": lambda: control.frequency_response(approx, res["control"][0])}, repeats=reps)
        note = (f"grids: FOTF {res['ours'][0][0]:.3g}..{res['ours'][0][-1]:.3g} rad/s, Oustaloup N=5 "
                f"{type(approx).__name__} ({approx.nstates} states) {res['control'][0][0]:.3g}..{res['control'][0][-1]:.3g} "
                f"rad/s, {res['ours'][0].size} points each; figure creation and drawing included in both; the response "
                f"alone (control.frequency_response on the same grid): {calc['ours'] * 1e3:.2f} ms vs "
                f"{calc['control'] * 1e3:.2f} ms, ratio {calc['control'] / calc['ours']:.1f}x")
        rows.append(make_row(f"control.bode_plot of an FO system, {label}", res["ours"][0].size,
                             "control.bode_plot(FOTF)", "control.bode_plot(Oustaloup N=5 StateSpace)", med["ours"],
                             med["control"], errs[0], errs[1],
                             "max rel. error of the plotted |G| vs mpmath FO admittance (200 points)" if w is not None
                             else "", target=1.0, note=note))
    return rows


def run(quick=False):
    import control
    import numpy as np
    from foanalysis.approx.oustaloup import oustaloup, oustaloup_zpk, zpk_response
    from foanalysis.paper.impedance import approximate_admittance, fo_admittance
    from foanalysis.paper.params import ImpedanceParams

    n = 100_000
    omega = np.logspace(-3, 5, n)
    check = np.linspace(0, n - 1, 200).astype(int)
    reps = 5 if quick else 15
    rows = []
    for order in (5, 20):
        z, p, k = oustaloup_zpk(R, BAND, order)
        tf = oustaloup(R, BAND, order)
        med, res = side_by_side(
            {"ours": lambda: zpk_response(z, p, k, omega),
             "control": lambda: control.frequency_response(tf, omega),
             "pairs": lambda: _pairs(z, p, k, omega)},
            repeats=reps,
        )
        exact = _mp_zpk(z, p, k, omega[check])
        peer = np.squeeze(res["control"].complex)
        note = (f"{type(tf).__name__} of degree {len(p)}; the same product taken pair by pair (loop over the "
                f"{len(p)} zero/pole pairs, vectorised over omega) takes {med['pairs'] * 1e3:.1f} ms, "
                f"ratio {med['control'] / med['pairs']:.2f}x against control "
                f"(rel. err {_rel(res['pairs'][check], exact):.1e}); zpk_response now multiplies chunks of 8 factors")
        rows.append(make_row(f"Bode of Oustaloup s^{R} (N={order})", n, "zpk_response", "control.frequency_response (TF)",
                             med["ours"], med["control"], _rel(res["ours"][check], exact), _rel(peer[check], exact),
                             "max rel. error vs mpmath product of the same zpk (200 points)", target=1.0, note=note))

    params = ImpedanceParams()
    approx = approximate_admittance(params, "oustaloup", BAND, 5)
    tf = approx.tf
    med, res = side_by_side(
        {"ours": lambda: fo_admittance(omega, params), "control": lambda: control.frequency_response(tf, omega)},
        repeats=reps,
    )
    exact = _mp_fo_admittance(omega[check], params.alpha, params.m_d, params.b_d)
    peer = np.squeeze(res["control"].complex)
    inband = (omega[check] >= BAND[0]) & (omega[check] <= BAND[1])
    note = (f"peer = Oustaloup (N=5) admittance TF: its error is the approximation's "
            f"({_rel(peer[check][inband], exact[inband]):.1e} inside the band 1e-2..1e3, "
            f"{_rel(peer[check], exact):.1e} over the whole grid)")
    rows.append(make_row(f"exact FO admittance (alpha={params.alpha:g})", n, "fo_admittance (exact)",
                         "control.frequency_response (Oustaloup TF)", med["ours"], med["control"],
                         _rel(res["ours"][check], exact), _rel(peer[check], exact),
                         "max rel. error vs mpmath exact FO admittance (200 points)", target=1.0, note=note))
    return rows + bode_plot_rows(quick)


if __name__ == "__main__":
    import json

    import sys

    # ``--bode-plot``: only the bode_plot rows, with their ratio on stderr
    rows = bode_plot_rows(quick=True) if "--bode-plot" in sys.argv else run(quick=True)
    for r in rows:
        print(f"{r['job']}: ratio {r['ratio']:.2f} (ours {r['ours_s'] * 1e3:.1f} ms, control {r['baseline_s'] * 1e3:.1f} ms)",
              file=sys.stderr)
    print(json.dumps(rows, indent=1))

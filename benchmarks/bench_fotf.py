"""FO systems (issue 11 goals): exact frequency response, margins and norms of an FO loop.

* frequency response of the three-term system ``G = 1/(0.8 s^2.2 + 0.5 s^0.9 + 1)`` on
  ``omega = logspace(-3, 5, 10^5)``: ours ``G.freqresp(omega)`` (exact, principal branch);
  peer ``control.frequency_response`` of the same system's N = 5 Oustaloup approximation
  (``G.approximate("oustaloup", (1e-2, 1e3), 5)``, a python-control StateSpace, and the same as a
  TransferFunction), which is only approximate.  Goal: ratio >= 1 (moonshot 2).  Errors: max
  relative error against mpmath at 30 digits on 200 grid points.
* margins ``foanalysis.stability_margins(L)`` of the FO loop ``L = 2 exp(-0.3 s)/(1.5 s^0.8 + 1)``
  and of ``L = 1/(0.8 s^2.2 + 0.5 s^0.9 + 1)``; norms ``hinf_norm`` / ``h2_norm`` of the latter.
  Goal: under 50 ms each (absolute; the baseline column is the goal itself, ratio = 50 ms / ours).
* integer-order check: margins of ``1/(s (s+1)(s+2))`` against ``control.stability_margins``
  (polynomial method) for scale.
* parsing (issue 28): ``fotf("1/(" + 10^4 terms + ")")``, the terms ``k s^(k/1000)``; goal under
  0.1 s (absolute; the baseline column is the goal); the baseline row is the full grammar on the
  same text (the recursive-descent parser the fast path stands in for).
"""
from _timing import make_row, side_by_side

__all__ = ["run"]

SYSTEM = "1/(0.8s^2.2 + 0.5s^0.9 + 1)"
DELAYED = "2*exp(-0.3s)/(1.5s^0.8 + 1)"


def _mp_response(omega):
    import mpmath as mp
    import numpy as np

    out = []
    with mp.workdps(30):
        for w in omega:
            s = mp.mpc(0, w)
            out.append(complex(1 / (mp.mpf("0.8") * s ** mp.mpf("2.2") + mp.mpf("0.5") * s ** mp.mpf("0.9") + 1)))
    return np.array(out)


def run(quick=False):
    import control
    import numpy as np

    import foanalysis as fa

    rows = []
    G = fa.fotf(SYSTEM)
    omega = np.logspace(-3, 5, 10**5)
    ap_ss = G.approximate("oustaloup", (1e-2, 1e3), 5)
    ap_tf = control.ss2tf(ap_ss)
    reps = 3 if quick else 9
    med, res = side_by_side({
        "ours": lambda: G.freqresp(omega),
        "ss": lambda: control.frequency_response(ap_ss, omega),
        "tf": lambda: control.frequency_response(ap_tf, omega),
    }, reps)
    idx = np.linspace(0, omega.size - 1, 200).astype(int)
    ref = _mp_response(omega[idx])

    def err(v):
        return float(np.max(np.abs(v[idx] - ref) / np.abs(ref)))

    peer_ss = res["ss"].complex.ravel() if hasattr(res["ss"], "complex") else None
    peer_tf = res["tf"].complex.ravel() if hasattr(res["tf"], "complex") else None
    for name, key, peer in (("StateSpace", "ss", peer_ss), ("TransferFunction", "tf", peer_tf)):
        rows.append(make_row("exact FO frequency response, 3 terms", "1e5 w", "G.freqresp (exact)",
                             f"control.frequency_response(Oustaloup N=5 {name})", med["ours"], med[key],
                             our_err=err(res["ours"]), peer_err=None if peer is None else err(peer),
                             err_kind="max rel vs mpmath", target=1.0,
                             note="moonshot 2x; the peer is only approximate"))

    L1 = fa.fotf(DELAYED)
    reps = 3 if quick else 7
    for label, fn in (
        (f"margins of {DELAYED}", lambda: fa.stability_margins(L1)),
        (f"margins of {SYSTEM}", lambda: fa.stability_margins(G)),
        (f"hinf_norm of {SYSTEM}", lambda: fa.hinf_norm(G)),
        (f"h2_norm of {SYSTEM}", lambda: fa.h2_norm(G)),
    ):
        m, _ = side_by_side({"ours": fn}, reps)
        rows.append(make_row(label, "1 system", "foanalysis", "goal 50 ms", m["ours"], 0.050,
                             target=1.0, note="ratio = 50 ms / ours (absolute goal)"))

    Li = control.tf([1], [1, 3, 2, 0])
    Lf = fa.fotf.from_control(Li)
    m, r = side_by_side({"ours": lambda: fa.stability_margins(Lf), "ctl": lambda: control.stability_margins(Li)},
                        reps)
    gm_err = abs(r["ours"].gain_margin - r["ctl"][0]) / r["ctl"][0]
    rows.append(make_row("margins, integer order 1/(s(s+1)(s+2))", "1 system", "foanalysis (exact response)",
                         "control.stability_margins (polynomial)", m["ours"], m["ctl"], our_err=gm_err,
                         err_kind="rel diff of gm", note="same numbers; ours also gives Ms, Mt, delay margin, norms"))
    rows += parse_rows(quick)
    return rows


def parse_rows(quick=False):
    """The 10^4-term parse (issue 28) against its 0.1 s goal and against the full grammar."""
    from foanalysis.systems.parse import _Parser, parse_system

    terms = " + ".join(f"{k + 1}*s^{k / 1000:.3f}" for k in range(10**4))
    text = f"1/({terms})"

    def full():
        return _Parser(text).expr()

    med, res = side_by_side({"fast": lambda: parse_system(text), "full": full}, {"fast": 5 if quick else 9, "full": 1})
    same = (res["fast"]._num, res["fast"]._den) == (res["full"]._num, res["full"]._den)
    note = "same FOTF as the full grammar" if same else "DIFFERS from the full grammar"
    return [make_row("parse 1/(10^4 terms)", "10^4 terms", "parse_system (fast path)", "goal 0.1 s",
                     med["fast"], 0.1, target=1, note=note),
            make_row("parse 1/(10^4 terms)", "10^4 terms", "parse_system (fast path)", "full grammar",
                     med["fast"], med["full"], note=note)]

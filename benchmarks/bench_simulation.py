"""Contact simulation, 1 000 parameter sets of 10 s at T = 4 ms: one batch against one run at a time.

Scenario: the paper's Sec. 4.1 1-DOF contact (``environment="paper"``, ``k_e = 8000 + 800 sin(pi t/2)``,
step ``F_d = 30 N``, friction, inner servo, RK4 plant), controller FO-AIC with the GL realisation
(full memory), 2 501 samples per run.  Parameter sets: a 40 x 25 grid, sigma in [0, 0.05] (the
paper's range) x alpha in [1.1, 1.9].

* ours: ``foanalysis.paper.simulation.simulate_contact("fo-aic", sigma=S, alpha=A)`` with the 1 000
  values as arrays: one Python loop over time, numpy over the batch;
* baseline: the same function called with scalar ``sigma, alpha``, one run at a time, timed on a
  few dozen of the parameter sets (the table says how many); its median per run is the per-run
  cost, ratio = (median single run) / (batch time / 1000).

No closed form exists for this nonlinear loop (friction, unilateral contact); the accuracy column
is the agreement of the batch with the single runs at the same parameters (max |force| difference
in N over every sample), i.e. batching changes no number.
"""
import warnings

from _timing import make_row, side_by_side

__all__ = ["run"]

T_END = 10.0


def run(quick=False):
    import numpy as np
    from foanalysis.errors import StabilityWarning
    from foanalysis.paper.simulation import simulate_contact

    sig = np.linspace(0.0, 0.05, 40)
    alp = np.linspace(1.1, 1.9, 25)
    S, A = (v.ravel() for v in np.meshgrid(sig, alp))
    batch = S.size
    n_single = 4 if quick else 24
    picks = np.linspace(0, batch - 1, n_single).astype(int)
    state = {"i": 0, "forces": {}}

    def single():
        k = picks[state["i"] % n_single]
        state["i"] += 1
        r = simulate_contact("fo-aic", sigma=float(S[k]), alpha=float(A[k]), t_end=T_END)
        state["forces"][k] = r.force[0]
        return r

    with warnings.catch_warnings():
        # sigma above the corrected eq. 20 bound at some alphas is legal: it warns and runs.
        warnings.simplefilter("ignore", StabilityWarning)
        # Warm-up (imports, first-call costs) on a short run rather than a full 10 s one.
        simulate_contact("fo-aic", sigma=float(S[0]), alpha=float(A[0]), t_end=0.2)
        simulate_contact("fo-aic", sigma=S[:8], alpha=A[:8], t_end=0.2)
        med, res = side_by_side(
            {"batch": lambda: simulate_contact("fo-aic", sigma=S, alpha=A, t_end=T_END), "single": single},
            repeats={"batch": 1 if quick else 3, "single": n_single},
            warmup=False,
        )
    rb = res["batch"]
    per_run = med["batch"] / batch
    diff = max(float(np.max(np.abs(rb.force[k] - f))) for k, f in state["forces"].items())
    samples = rb.force.shape[1]
    diverged = int(np.sum(np.isfinite(rb.t_diverged)))
    note = (f"batch of {batch} runs x {samples} samples took {med['batch']:.2f} s "
            f"(median of {1 if quick else 3}); baseline = median of {n_single} single runs; "
            f"{diverged} of {batch} runs diverged (flagged and frozen by the simulator)")
    return [make_row("contact simulation FO-AIC (GL), 10 s at T=4 ms", f"{batch} sets", "simulate_contact batched (per run)",
                     "simulate_contact one run at a time", per_run, med["single"], diff, None,
                     "max |force batched - force single| in N over all samples of the single runs",
                     target=50.0, note=note)]


if __name__ == "__main__":
    import json

    print(json.dumps(run(quick=True), indent=1))

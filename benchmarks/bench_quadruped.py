"""Quadruped experiment speed: simulated seconds per wall second (real-time factor) on this machine.

For each controller, ``run_quadruped(controller, t_end)`` (physics 1 ms, control 4 ms, contact
recording every physics step, metrics) is timed side by side with the floor: a bare Python loop of
``mj_step`` on the same model for the same simulated time, no controller and no recording.  The
row's ratio is ``floor_s / ours_s`` (the fraction of the time spent in MuJoCo itself; 1 = no
overhead); the note gives the real-time factors.  Run: ``python benchmarks/bench_quadruped.py``.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

from _timing import make_row, side_by_side  # noqa: E402

__all__ = ["run"]


def _floor(t_end):
    import mujoco

    from foanalysis.quadruped.model import load_model

    m = load_model()
    d = mujoco.MjData(m)
    d.qpos[m.joint("rootz").qposadr[0]] = 0.1
    n = int(round(t_end / m.opt.timestep))

    def call():
        mujoco.mj_resetData(m, d)
        for _ in range(n):
            mujoco.mj_step(m, d)
        return n

    return call


def run(quick=False):
    from foanalysis.quadruped.run import run_quadruped

    t_end = 5.0
    rows = []
    for c in ("pd", "fo"):
        med, res = side_by_side({"ours": lambda c=c: run_quadruped(c, t_end), "floor": _floor(t_end)},
                                repeats=2 if quick else 5)
        assert not res["ours"].metrics["fell"]
        rtf, rtf_floor = t_end / med["ours"], t_end / med["floor"]
        rows.append(make_row(
            "quadruped", f"{t_end:g} s sim, 1 ms step", f"run_quadruped('{c}')", "bare mj_step loop",
            med["ours"], med["floor"],
            note=f"{rtf:.1f} simulated s per wall s (bare MuJoCo {rtf_floor:.1f}); "
                 f"control every 4 ms, contacts recorded every 1 ms"))
    return rows


if __name__ == "__main__":
    for r in run(quick="--quick" in sys.argv):
        print(f"{r['ours']:24s} {r['ours_s']:.3f} s wall   floor {r['baseline_s']:.3f} s   ratio {r['ratio']:.2f}   "
              f"{r['note']}")

"""Quadruped experiment speed: simulated seconds per wall second (real-time factor) on this machine.

For each controller, ``run_quadruped(controller, t_end=10)`` (the default Cartesian forms: physics
1 ms, controller 4 ms, contact forces recorded every physics step, metrics) is timed side by side
with the floor: a bare Python loop of ``mj_step`` on the same model for the same simulated time, no
controller and no recording.  The row's ratio is ``floor_s / ours_s`` (the fraction of the time
spent in MuJoCo itself; 1 = no overhead); the target is a real-time factor of at least 10 for a
10 s walk (issue 16 item 7), printed in the note.  Run: ``python benchmarks/bench_quadruped.py``.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

from _timing import make_row, side_by_side  # noqa: E402

__all__ = ["run"]

T_END = 10.0
TARGET_RTF = 10.0


def _floor(t_end):
    import mujoco

    from foanalysis.paper.quadruped.model import load_model

    m = load_model()
    d = mujoco.MjData(m)
    z = m.joint("rootz").qposadr[0]
    n = int(round(t_end / m.opt.timestep))

    def call():
        mujoco.mj_resetData(m, d)
        d.qpos[z] = 0.1
        for _ in range(n):
            mujoco.mj_step(m, d)
        return n

    return call


def run(quick=False):
    from foanalysis.paper.quadruped.run import run_quadruped

    rows = []
    for c in ("pd", "fo"):
        med, res = side_by_side({"ours": lambda c=c: run_quadruped(c, T_END), "floor": _floor(T_END)},
                                repeats=2 if quick else 5)
        assert not res["ours"].metrics["fell"]
        rtf, rtf_floor = T_END / med["ours"], T_END / med["floor"]
        rows.append(make_row(
            "quadruped", f"{T_END:g} s walk, 1 ms step", f"run_quadruped('{c}')", "bare mj_step loop",
            med["ours"], med["floor"],
            note=f"real-time factor {rtf:.1f} (target >= {TARGET_RTF:g}: {'met' if rtf >= TARGET_RTF else 'NOT met'}; "
                 f"bare MuJoCo {rtf_floor:.1f}); controller every 4 ms, contact forces recorded every 1 ms"))
    return rows


if __name__ == "__main__":
    for r in run(quick="--quick" in sys.argv):
        print(f"{r['ours']:24s} {r['ours_s']:.3f} s wall   floor {r['baseline_s']:.3f} s   ratio {r['ratio']:.2f}   "
              f"{r['note']}")

"""`foanalysis quadruped`: the Sec. 4.2 walking experiment on MuJoCo, joint PD against FO impedance.

    foanalysis quadruped [--controller pd|fo|both] [--t-end S] [--drop-height H] [--out FILE] [--json]

``--json`` prints a list with one object per run: ``controller``, ``t``, ``forces`` (vertical
ground force per foot FL/FR/RL/RR, N; each output sample is the max over its ``--output-dt``
window of the 1 ms physics samples), ``metrics`` (``peak_N``, ``peak_per_leg_N``, ``fell``,
landing, per-step walking peaks, joint torque peaks and smoothness, the contact-softness table and
the paper's claims beside) and ``settings``.  ``--out`` writes the same list as JSON, or the
Fig. 11 analogue when FILE ends in .png/.pdf/.svg.
"""

__all__ = ["register", "run"]

_SENS_TIMECONSTS = (0.004, 0.01, 0.02)


def register(sub):
    p = sub.add_parser(
        "quadruped",
        help="quadruped drop + trot on MuJoCo: foot contact forces, joint PD vs FO impedance (Sec. 4.2)",
        description="Drop the 6 kg quadruped of Sec. 4.2 from --drop-height, let it settle for 1 s, "
        "then trot (0.5 s cycle) until --t-end, under joint PD (kp=1e3, kd=1e2) and/or FO impedance "
        "(m_d=1, b_d=50, k_d=1000, alpha=1.7; the paper's 'beta = 1.7' read as the order alpha). "
        "Records the four feet's contact forces from MuJoCo's contact data.",
    )
    p.add_argument("--controller", choices=["pd", "fo", "both"], default="both",
                   help="controller(s) to run (default both)")
    p.add_argument("--t-end", type=float, default=5.0, help="simulated time in s, (0, 60] (default 5)")
    p.add_argument("--drop-height", type=float, default=0.1,
                   help="gap between feet and ground at release in m, [0, 0.5] (default 0.1)")
    p.add_argument("--fo-form", choices=["admittance", "direct"], default="admittance",
                   help="FO realisation: admittance (position-based, default) or direct tau = J^T F "
                   "(diverges with m_d = 1)")
    p.add_argument("--solref", default="0.005,1",
                   help="MuJoCo contact solref 'timeconst,dampratio' (default 0.005,1)")
    p.add_argument("--no-sensitivity", action="store_true",
                   help="skip the contact-softness table (3 extra runs per controller)")
    p.add_argument("--output-dt", type=float, default=0.004,
                   help="sample period of the output traces in s (default 0.004)")
    p.add_argument("--out", metavar="FILE", help="write the runs as JSON (.json), or the figure (.png/.pdf/.svg)")
    p.add_argument("--frames", metavar="DIR",
                   help="write a few off-screen MuJoCo renders per run to DIR (skipped if no EGL/OSMesa)")
    p.add_argument("--json", action="store_true", help="print the runs as one JSON document")
    p.set_defaults(func=run)


def run(args):
    import json
    import os
    import warnings

    if args.frames:
        os.environ.setdefault("MUJOCO_GL", "egl")  # read when MuJoCo is first imported

    from ..errors import ParameterError, StabilityWarning, check_range
    from ..quadruped.run import check_scenario, run_quadruped
    from .common import emit_json, info, parse_float_list, to_jsonable

    solref = parse_float_list("--solref", args.solref)
    if len(solref) != 2:
        raise ParameterError(f"--solref must have 2 values 'timeconst,dampratio', got {args.solref!r}")
    output_dt = check_range("--output-dt", args.output_dt, 0.0, 0.1, hi_open=False, why="s")
    check_scenario(args.t_end, args.drop_height)  # before any progress line: errors stay one line
    from .common import check_output_folder, check_output_path

    if args.out:
        check_output_path("out", args.out, None)  # .png/.pdf/.svg: the figure; any other name: JSON
    if args.frames:
        check_output_folder("frames", args.frames)
    controllers = ["pd", "fo"] if args.controller == "both" else [args.controller]
    sens = () if args.no_sensitivity else _SENS_TIMECONSTS
    results = []
    for c in controllers:
        info(f"running {c} (t_end = {args.t_end:g} s, drop {args.drop_height:g} m) ...")
        r = run_quadruped(c, args.t_end, args.drop_height, solref=solref, fo_form=args.fo_form,
                          sensitivity=sens)
        if r.metrics["fell"]:
            warnings.warn(f"{c}: the robot fell at t = {r.metrics['fall_time_s']:.3f} s "
                          f"({r.metrics['fall_reason']}); the run ended there", StabilityWarning)
        results.append(r)
    docs = [r.as_dict(output_dt) for r in results]
    if args.out:
        low = args.out.lower()
        if low.endswith((".png", ".pdf", ".svg")):
            from ..plotting.quadruped import plot_quadruped_forces

            plot_quadruped_forces(results).savefig(args.out)
        else:
            with open(args.out, "w", encoding="utf-8") as fh:
                json.dump(to_jsonable(docs), fh, allow_nan=False)
        info(f"wrote {args.out}")
    if args.frames:
        _write_frames(results, args.frames)
    if args.json:
        emit_json(docs)
        return 0
    _print_table(results)
    return 0


def _write_frames(results, folder):
    import os
    import warnings

    from ..quadruped.render import gl_available, render_result_frames
    from .common import info

    ok, why = gl_available()
    if not ok:  # no off-screen GL on this machine: a note, not an error; a renderer crash still raises
        warnings.warn(f"frames skipped: no off-screen OpenGL context ({why})")
        return
    os.makedirs(folder, exist_ok=True)
    for r in results:
        frames = render_result_frames(r)
        from matplotlib.image import imsave

        for t, img in frames:
            path = os.path.join(folder, f"{r.controller}_t{t:06.3f}.png")
            imsave(path, img)
        info(f"wrote {len(frames)} frames of {r.controller} to {folder}")


def _fmt(v, spec=".1f"):
    return "-" if v is None else format(v, spec)


def _print_table(results):
    print("quadruped drop + trot (MuJoCo), vertical foot contact forces [N]")
    for r in results:
        m = r.metrics
        print(f"\n  controller {r.controller}" + (f"  FELL at {m['fall_time_s']:.3f} s ({m['fall_reason']})"
                                                  if m["fell"] else ""))
        print(f"    peak over legs and time     {_fmt(m['peak_N'])}")
        print(f"    landing peak / settle time  {_fmt(m.get('landing_peak_N'))} / "
              f"{_fmt(m.get('landing_settle_time_s'), '.3f')} s, {m.get('landing_oscillation_peaks')} peaks")
        print(f"    walking peak / mean step    {_fmt(m.get('walking_peak_N'))} / "
              f"{_fmt(m.get('walking_step_peak_mean_N'))}  ({m.get('walking_steps')} steps)")
        tq = m.get("walking_torque_peak_Nm") or {}
        print(f"    walking torque peak hip/knee {_fmt(tq.get('hip'))} / {_fmt(tq.get('knee'))} N m")
        pc = m.get("paper_claims", {})
        print(f"    paper: walking peak {pc.get('walking_peak_N')} N -> holds here: {pc.get('walking_peak_holds')}")
        for row in m.get("contact_sensitivity", []):
            print(f"      solref {row['solref']}: peak {_fmt(row['peak_N'])}, walking {_fmt(row['walking_peak_N'])}, "
                  f"mean step {_fmt(row['walking_step_peak_mean_N'])}")

"""`foanalysis quadruped`: the Sec. 4.2 walking experiment on MuJoCo, joint PD against FO impedance.

    foanalysis quadruped [--controller pd|fo|both] [--t-end S] [--drop-height H] [--out FILE] [--json]

``--json`` prints one object: per controller run (``pd``, ``fo``) the summary ``weight_balance``
(cycle-averaged summed vertical foot force / weight), ``contacts_per_stance``, ``peak_force`` (N),
``mean_stance_peak`` (N), ``tracking_rms`` (m, free-air swing) and more; ``runs``, the list of the
full run objects (``controller``, ``t``, ``forces`` per foot FL/FR/RL/RR, N, each output sample the
max over its ``--output-dt`` window of the 1 ms physics samples, ``metrics``, ``settings``); and
with ``--study`` the sensitivity study ``study`` (``settings``, ``rows``, ``fo_below_pd_fraction``,
``verdict``).  Until this version ``--json`` printed the ``runs`` list itself; ``--json-list``
still prints that list (deprecated).  ``--out`` writes the runs list as JSON, or the Fig. 11
analogue when FILE ends in .png/.pdf/.svg; ``--study-out`` the study figure.
"""

__all__ = ["register", "run"]

_SENS_TIMECONSTS = (0.004, 0.01, 0.02)


def register(sub):
    """Add the ``quadruped`` subcommand and its options to ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand parsers of the ``foanalysis`` parser.
    """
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
    p.add_argument("--fo-form", choices=["cartesian", "admittance", "direct"], default="cartesian",
                   help="FO realisation: cartesian (foot impedance, default), admittance (position-based "
                   "around the joint servos, the former default) or direct tau = J^T F on sampled positions "
                   "(diverges with m_d = 1)")
    p.add_argument("--pd-mode", choices=["cartesian", "servo", "sampled"], default="cartesian",
                   help="PD realisation: cartesian (kp N/m, kd N s/m at the foot, default), servo (joint "
                   "servos kp N m/rad, kd N m s/rad, the former default) or sampled (joint PD held over 4 ms, "
                   "unstable with the paper's gains)")
    p.add_argument("--model", choices=["planar", "3d"], default="planar",
                   help="planar (trunk in the sagittal plane, default) or 3d (free floating base, roll allowed; "
                   "hip ab/ad joints, lateral balance by stance forces and foot placement)")
    p.add_argument("--fo-scheme", choices=["gl", "lubich1", "lubich2", "lubich3"], default="gl",
                   help="weights of the FO operator: Grunwald-Letnikov (default, the paper's) or Lubich's "
                   "convolution quadrature of order 1-3")
    p.add_argument("--solref", default="0.005,1",
                   help="MuJoCo contact solref 'timeconst,dampratio' (default 0.005,1)")
    p.add_argument("--no-sensitivity", action="store_true",
                   help="skip the contact-softness table (3 extra runs per controller)")
    p.add_argument("--output-dt", type=float, default=0.004,
                   help="sample period of the output traces in s (default 0.004)")
    p.add_argument("--out", metavar="FILE", help="write the runs as JSON (.json), or the figure (.png/.pdf/.svg)")
    p.add_argument("--frames", metavar="DIR",
                   help="write a few off-screen MuJoCo renders per run to DIR (skipped if no EGL/OSMesa)")
    p.add_argument("--study", action="store_true",
                   help="also run the sensitivity study (contact softness, gait period, PD gains, FO order, "
                   "m_d, b_d; 19 settings x 2 controllers in 2 worker processes, about 10-30 s)")
    p.add_argument("--study-out", metavar="FILE", help="with --study: write the study figure (.png/.pdf/.svg)")
    p.add_argument("--json", action="store_true", help="print the numbers as one JSON document")
    p.add_argument("--json-list", action="store_true",
                   help="deprecated: print the list of run objects (the former --json output)")
    p.set_defaults(func=run)


def run(args):
    """Run ``foanalysis quadruped`` with the parsed ``args``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    """
    import json
    import os
    import warnings

    if args.frames:
        os.environ.setdefault("MUJOCO_GL", "egl")  # read when MuJoCo is first imported

    from ..errors import ParameterError, StabilityWarning, check_range
    from ..paper.quadruped.run import check_scenario, run_quadruped
    from .common import deprecation_note, emit_json, info, parse_float_list, to_jsonable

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
    if args.study_out:
        if not args.study:
            raise ParameterError("--study-out needs --study")
        check_output_path("study-out", args.study_out, (".png", ".pdf", ".svg"))
    controllers = ["pd", "fo"] if args.controller == "both" else [args.controller]
    sens = () if args.no_sensitivity else _SENS_TIMECONSTS
    results = []
    for c in controllers:
        info(f"running {c} (t_end = {args.t_end:g} s, drop {args.drop_height:g} m) ...")
        r = run_quadruped(c, args.t_end, args.drop_height, solref=solref, fo_form=args.fo_form,
                          pd_mode=args.pd_mode, model=args.model,
                          fo_scheme=args.fo_scheme,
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
    study = None
    if args.study:
        from ..paper.quadruped.study import sensitivity_study

        info("running the sensitivity study (2 workers) ...")
        study = sensitivity_study()
        if args.study_out:
            study.plot().savefig(args.study_out)
            info(f"wrote {args.study_out}")
    if args.json_list:
        deprecation_note("--json-list", "--json (the list is its 'runs' key)")  # the CLI's one-line note
        emit_json(docs)
        return 0
    if args.json:
        doc = {r.controller: r.summary() for r in results}
        doc["runs"] = docs
        if study is not None:
            doc["study"] = study.as_dict()
        emit_json(doc)
        return 0
    _print_table(results)
    if study is not None:
        _print_study(study)
    return 0


def _write_frames(results, folder):
    import os
    import warnings

    from ..paper.quadruped.render import gl_available, render_result_frames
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


def _print_study(study):
    print(f"\nsensitivity study: FO mean stance peak below PD's in {study.fo_below_pd_fraction:.2f} of the settings "
          f"-> '{study.verdict}'")
    mt = study.matched
    if mt:
        print(f"  at equal free-air tracking (PD gains x {mt['pd_gain_scale']:.2f}: {1e3 * mt['pd']['tracking_rms']:.1f} mm "
              f"vs FO {1e3 * mt['fo']['tracking_rms']:.1f} mm): mean stance peak PD {_fmt(mt['pd']['mean_stance_peak'])} N, "
              f"FO {_fmt(mt['fo']['mean_stance_peak'])} N")
    for r in study.rows:
        print(f"  {r['group']:17s} {r['parameter']} = {r['value']:g}: PD {_fmt(r['pd']['mean_stance_peak'])} / "
              f"{_fmt(r['pd']['peak_force'])} N, FO {_fmt(r['fo']['mean_stance_peak'])} / {_fmt(r['fo']['peak_force'])} N")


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
        print(f"    weight balance / contacts per stance / free-air tracking rms  {_fmt(m.get('weight_balance'), '.3f')} / "
              f"{_fmt(m.get('contacts_per_stance'), '.2f')} / {_fmt(m.get('tracking_rms'), '.4f')} m")
        print(f"    walking peak / mean step    {_fmt(m.get('walking_peak_N'))} / "
              f"{_fmt(m.get('walking_step_peak_mean_N'))}  ({m.get('walking_steps')} steps)")
        tq = m.get("walking_torque_peak_Nm") or {}
        print(f"    walking torque peak hip/knee {_fmt(tq.get('hip'))} / {_fmt(tq.get('knee'))} N m")
        pc = m.get("paper_claims", {})
        print(f"    paper: walking peak {pc.get('walking_peak_N')} N -> holds here: {pc.get('walking_peak_holds')}")
        for row in m.get("contact_sensitivity", []):
            print(f"      solref {row['solref']}: peak {_fmt(row['peak_N'])}, walking {_fmt(row['walking_peak_N'])}, "
                  f"mean step {_fmt(row['walking_step_peak_mean_N'])}")

"""`foanalysis simulate`: the contact simulation of Sec. 4.1 and batched stability sweeps.

    foanalysis simulate --controller fo-aic --sigma 0.05 [--realisation gl|lubich2|lubich3|oustaloup|beta_mapped|eq10]
                        [--environment paper|step|ramp] [--force step|slope|sine] [--t-end 10]
                        [--out FILE] [--json]
    foanalysis simulate --controller all ...          (the six controllers, Fig. 7/8)
    foanalysis simulate sweep --param sigma --range A B --points N [--json]

``--json`` prints a list with one object per run (``controller``, ``t``, ``force`` (compression
positive), ``sigma``, ``metrics``, ``paper``); for ``sweep`` one object with the swept values,
the simulated stability per mode and the printed/derived/exact bounds.  ``--out`` writes the
figure (.png/.pdf/.svg) or the JSON document (.json).

Deprecated spellings that still work (a note on stderr): ``--T`` (now ``--dt``), ``--realisation beta``
(now ``beta_mapped``).
"""
from ..paper.params import PAPER_DEFAULT, PAPER_SCENARIO, SWEEP_RANGES
from .common import add_deprecated_alias, deprecation_note

__all__ = ["register", "run"]


def register(sub):
    """Add the ``simulate`` subcommand and its options to ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommand parsers of the ``foanalysis`` parser.
    """
    from ..paper.simulation.controllers import ADAPTIVE_NAMES, CONTROLLER_NAMES  # light: no numpy while the parser is built

    p = sub.add_parser(
        "simulate",
        help="time-domain contact simulation of Sec. 4.1 (six controllers) and stability sweeps",
        description="1-DOF contact simulation of Sec. 4.1 (m = 0.8 kg, m_hat = 1 kg, friction, "
        "unilateral spring k_e(t), dt = 4 ms). Sub-job 'sweep' runs batched stability sweeps.",
    )
    p.add_argument("--controller", default=None,
                   help=f"one of {', '.join(CONTROLLER_NAMES)} or 'all' (default fo-aic)")
    p.add_argument("--sigma", type=float, default=None,
                   help=f"update rate of eq. 11, >= 0; sigma_max for the fuzzy controllers "
                   f"(default {PAPER_SCENARIO.sigma_max:g})")
    p.add_argument("--realisation", default=None,
                   help="FO realisation: gl (the paper's GL scheme), lubich2, lubich3 (Lubich BDF-2/3 weights), "
                   "oustaloup, beta_mapped (eq. 9), eq10 (default gl)")
    p.add_argument("--environment", default=None,
                   help="stiffness profile: paper, step, ramp, constant (default paper)")
    p.add_argument("--force", default="step", help="desired force: step, slope, sine (default step)")
    p.add_argument("--t-end", type=float, default=None,
                   help="duration in s, a whole number of periods dt; at most ~1e6 samples (default 10)")
    p.add_argument("--dt", type=float, default=None,
                   help=f"controller sample period in s, (0, 0.02] (default {PAPER_SCENARIO.dt:g}; --T: deprecated)")
    add_deprecated_alias(p, "--T", "--dt", dest="dt", type=float)
    p.add_argument("--alpha", type=float, default=None,
                   help=f"FO order in (1, 2] (default {PAPER_DEFAULT.alpha:g}, beta = {PAPER_DEFAULT.beta:g})")
    p.add_argument("--k-d", type=float, default=None,
                   help=f"elastic term of IO-IC/FO-IC in N/m (default b_d^2/(4 m_d) = {PAPER_DEFAULT.k_d:g})")
    p.add_argument("--memory", type=int, default=None,
                   help="GL short-memory window in samples, >= 1 (default: full memory up to 50000 samples, "
                   "a 50000-sample window beyond)")
    p.add_argument("--ideal-tracking", action="store_true", help="robot position = command (no plant)")
    p.add_argument("--no-friction", action="store_true", help="switch friction off")
    p.add_argument("--defuzz", default="centroid", help="fuzzy defuzzification: centroid or weighted (eq. 21)")
    p.add_argument("--out", metavar="FILE", help="write a figure (.png/.pdf/.svg) or the JSON (.json)")
    p.add_argument("--json", action="store_true",
                   help="print the runs as one JSON document on stdout: a list with one object per run "
                   "(controller, t, force, sigma, metrics, paper) instead of the table")
    p.set_defaults(func=run)
    s = p.add_subparsers(dest="action", metavar="[sweep]", title="optional sub-job")
    w = s.add_parser("sweep", help="batched stability sweep against the printed/derived/exact bounds",
                     description="Batched stability sweep of sigma (or beta) against the printed, derived and "
                     "exact bounds. --controller, --realisation, --environment, --sigma, --t-end, --dt, --memory, "
                     "--out and --json may also be given before 'sweep'; other simulation options are refused.")
    w.add_argument("--param", default="sigma", help="sigma or beta (default sigma)")
    w.add_argument("--range", nargs=2, type=float, metavar=("A", "B"), default=None,
                   help="sweep range (default " + ", ".join(f"{lo:g} {hi:g} for {name}" for name, (lo, hi)
                                                             in SWEEP_RANGES.items()) + ")")
    w.add_argument("--points", type=int, default=41,
                   help="number of values, >= 2, within the memory/time budget (default 41)")
    w.add_argument("--controller", dest="sw_controller", metavar="CONTROLLER", default=None,
                   help=f"adaptive controller: {', '.join(ADAPTIVE_NAMES)} (default fo-aic)")
    w.add_argument("--realisation", dest="sw_realisation", metavar="REALISATION", default=None,
                   help="FO realisation: gl, lubich2, lubich3, oustaloup, beta_mapped, eq10 (default eq10)")
    w.add_argument("--environment", dest="sw_environment", metavar="ENVIRONMENT", default=None,
                   help=f"stiffness profile (default constant k_e = {PAPER_SCENARIO.k_e:g}, as the bounds assume)")
    w.add_argument("--sigma", dest="sw_sigma", metavar="SIGMA", type=float, default=None,
                   help=f"sigma for a beta sweep (default {PAPER_SCENARIO.sigma_max:g})")
    w.add_argument("--beta", type=float, default=PAPER_DEFAULT.beta,
                   help=f"beta for a sigma sweep, in (0, 1) (default {PAPER_DEFAULT.beta:g})")
    w.add_argument("--t-end", dest="sw_t_end", metavar="T_END", type=float, default=None,
                   help="duration of each run in s (default 10)")
    w.add_argument("--out", dest="sw_out", metavar="FILE", help="write the figure or the JSON (.json)")
    w.add_argument("--json", dest="sw_json", action="store_true", help="print one JSON document")
    w.set_defaults(func=run)


def _check_out(path):
    """Fail before any work on an output path that cannot be written (one line, exit 2)."""
    from .common import check_output_path

    check_output_path("out", path, (".png", ".pdf", ".svg", ".json"))


def _write_out(path, doc, figure):
    import json

    from .common import info, to_jsonable

    if path.lower().endswith(".json"):
        with open(path, "w", encoding="utf-8") as fh:
            json.dump(to_jsonable(doc), fh)
    else:
        fig = figure()
        fig.savefig(path)
    info(f"wrote {path}")


# top-level option -> (sweep option, sweep default); given on both sides with different values is an error
_SHARED = {"controller": ("sw_controller", "fo-aic"), "realisation": ("sw_realisation", "eq10"),
           "environment": ("sw_environment", "constant"), "sigma": ("sw_sigma", PAPER_SCENARIO.sigma_max),
           "t_end": ("sw_t_end", 10.0)}
# top-level options a sweep does not use, with their parser defaults
_NOT_FOR_SWEEP = {"force": "step", "alpha": None, "k_d": None, "ideal_tracking": False, "no_friction": False,
                  "defuzz": "centroid"}
_DEFAULTS = {"controller": "fo-aic", "sigma": PAPER_SCENARIO.sigma_max, "realisation": "gl", "environment": "paper",
             "t_end": 10.0, "dt": PAPER_SCENARIO.dt}


def _realisation(name):
    """The current realisation name; the deprecated ``beta`` works with a note on stderr."""
    from ..deprecation import REALISATION_ALIASES

    if name in REALISATION_ALIASES:
        deprecation_note(f"--realisation {name}", f"--realisation {REALISATION_ALIASES[name]}")
        return REALISATION_ALIASES[name]
    return name


def _merge_sweep_options(args):
    """Resolve the options given before 'sweep' against those after it (conflicts are errors)."""
    from ..errors import ParameterError

    for top, (own, default) in _SHARED.items():
        a, b = getattr(args, top), getattr(args, own)
        if a is not None and b is not None and a != b:
            raise ParameterError(f"{top.replace('_', '-')} is given before and after 'sweep' with different values "
                                 f"({a!r} and {b!r}); give it once")
        setattr(args, own, b if b is not None else (a if a is not None else default))
    ignored = [k for k, d in _NOT_FOR_SWEEP.items() if getattr(args, k) != d]
    if ignored:
        raise ParameterError(f"--{ignored[0].replace('_', '-')} is not used by 'simulate sweep' (it sweeps sigma or "
                             f"beta with the bounds' model); drop it, or run 'simulate' without 'sweep'")


def _run_sweep(args):
    import numpy as np

    from ..errors import check_int, check_pair
    from ..paper.params import ContactScenario
    from ..paper.simulation import sweep_stability
    from ..plotting.simulation import plot_sweep
    from .common import emit_json

    _merge_sweep_options(args)
    n = check_int("points", args.points, lo=2)
    # a bad --param is named by sweep_stability
    a, b = check_pair("range", SWEEP_RANGES.get(args.param, SWEEP_RANGES["sigma"]) if args.range is None
                      else args.range, ordered=True, message="{name} must be A B with B > A, got {lo:g} {hi:g}")
    out = args.sw_out or args.out  # --out/--json may also be given before "sweep"
    if out:
        _check_out(out)
    dt = args.dt if args.dt is not None else _DEFAULTS["dt"]
    opts = {} if args.memory is None else {"memory": args.memory}
    res = sweep_stability(args.param, np.linspace(a, b, n), controller=args.sw_controller,
                          realisation=_realisation(args.sw_realisation), sigma=args.sw_sigma, beta=args.beta,
                          environment=args.sw_environment, t_end=args.sw_t_end, scenario=ContactScenario(dt=dt),
                          **opts)
    doc = res.as_dict()
    if out:
        _write_out(out, doc, lambda: plot_sweep(res))
    if args.sw_json or args.json:
        emit_json(doc)
        return 0
    pr = res.predicted
    print(f"stability sweep of {args.param} for {args.sw_controller} ({args.sw_realisation}), "
          f"environment {args.sw_environment}, {n} points on [{a:g}, {b:g}]")
    if args.param == "sigma":
        print(f"  predicted bound: printed eq. 20 {float(pr['printed']):.4g}, derived {float(pr['derived']):.4g}, "
              f"exact sampled-data {float(pr['exact']):.4g}")
    for mode, d in res.modes.items():
        print(f"  simulated ({mode}): last stable {d['last_stable']}, first unstable {d['first_unstable']}")
    return 0


DEFUZZ = ("centroid", "weighted")


def run(args):
    """Run ``foanalysis simulate`` with the parsed ``args``; return the exit code.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed command line.
    """
    if getattr(args, "action", None) == "sweep":
        return _run_sweep(args)
    for key, value in _DEFAULTS.items():
        if getattr(args, key) is None:
            setattr(args, key, value)

    from ..errors import ParameterError, check_positive
    from ..paper.params import ContactScenario
    from ..plotting.simulation import plot_contact_force

    if args.defuzz not in DEFUZZ:
        raise ParameterError(f"defuzz must be one of {', '.join(DEFUZZ)}, got {args.defuzz!r}")
    from ..paper.simulation import CONTROLLER_NAMES, PAPER_NUMBERS, compare_controllers
    from ..paper.simulation.loop import InnerLoop  # noqa: F401  (documented defaults)
    from .common import emit_json

    name = args.controller.strip().lower()
    names = CONTROLLER_NAMES if name == "all" else (name,)
    if name != "all" and name not in CONTROLLER_NAMES:
        raise ParameterError(f"controller must be one of {', '.join(CONTROLLER_NAMES)} or all, got {args.controller!r}")
    if args.environment not in ("paper", "step", "ramp", "constant"):
        raise ParameterError(f"environment must be one of paper, step, ramp, constant, got {args.environment!r}")
    check_positive("sigma", args.sigma, allow_zero=True)
    check_positive("dt", args.dt)
    check_positive("t_end", args.t_end)
    if args.out:
        _check_out(args.out)
    scenario = ContactScenario(dt=args.dt)
    args.realisation = _realisation(args.realisation)
    res = compare_controllers(sigma=args.sigma, realisation=args.realisation, environment=args.environment,
                              force=args.force, t_end=args.t_end, controllers=names, alpha=args.alpha,
                              k_d=args.k_d, scenario=scenario, memory=args.memory,
                              ideal_tracking=args.ideal_tracking, friction=not args.no_friction,
                              fuzzy_options={"defuzz": args.defuzz})
    doc = [res.run_dict(i, PAPER_NUMBERS.get(res.controller[i], {})) for i in range(len(res))]
    if args.out:
        _write_out(args.out, doc, lambda: plot_contact_force(res, title=f"environment {args.environment}, "
                                                                        f"force {args.force}"))
    if args.json:
        emit_json(doc)
        return 0
    print(f"contact simulation, environment {args.environment}, force {args.force}, sigma {args.sigma:g}, "
          f"realisation {args.realisation}, t_end {args.t_end:g} s, dt {args.dt:g} s")
    print(f"  {'controller':14s} {'peak N':>8s} {'overshoot N':>12s} {'settle s':>9s} {'ss err N':>9s} "
          f"{'stable':>7s}  paper (Fig. 7 overshoot, Fig. 8 error)")
    for d in doc:
        m, pp = d["metrics"], d["paper"]
        print(f"  {d['controller']:14s} {_cell(m['peak_N'], '8.2f')} {_cell(m['overshoot_N'], '12.2f')} "
              f"{_cell(m['settling_time_s'], '9.3f')} {_cell(m['steady_state_error_N'], '9.4f')} "
              f"{str(bool(m['stable'])):>7s}  "
              f"{pp.get('figure_7_overshoot_N', '-')}, {pp.get('figure_8_steady_state_error_N', '-')}")
    if any(not _finite(v) for d in doc for v in (d["metrics"]["peak_N"], d["metrics"]["overshoot_N"],
                                                   d["metrics"]["settling_time_s"],
                                                   d["metrics"]["steady_state_error_N"])):
        print("  -: not defined (the run diverged or did not settle within t_end)")
    return 0


def _finite(v):
    import math

    return v is not None and math.isfinite(float(v))


def _cell(v, spec):
    """A table cell: the number, or '-' where it is not defined (NaN/inf: a diverged run)."""
    width = int(spec.split(".")[0])
    return format(float(v), spec) if _finite(v) else "-".rjust(width)

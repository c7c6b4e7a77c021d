"""Hardening (issue 14): bad or extreme inputs through the CLI and the API.

Every CLI case asserts the contract: exit code 2, exactly one stderr line of ours, no traceback,
no numpy warning; the runs that must stay bounded are subprocesses under a memory limit
(``resource.setrlimit`` in the child), so an input that exhausts memory fails the test instead of
the machine.  ``report --out`` cases check that every user file is still there, byte-identical,
after a refusal and after a killed run.
"""
import json
import math
import os
import resource
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from foanalysis.cli import main
from foanalysis.errors import ParameterError, ParseError

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MEMORY_LIMIT = 800 * 2**20  # the toolkit imports in ~300 MiB; every refusal must fit beside them


def _child_setup(memory=MEMORY_LIMIT):
    def setup():
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        signal.signal(signal.SIGINT, signal.SIG_DFL)  # a background parent may ignore it
    return setup


def _env():
    # (the children also run with cwd = ROOT or a temporary folder: `python -m` looks in the cwd first)
    return dict(os.environ, PYTHONPATH=ROOT, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1",
                MPLBACKEND="Agg")


def run_cli(*args, timeout=120, **kw):
    return subprocess.run([sys.executable, "-m", "foanalysis", *args], capture_output=True, text=True,
                          timeout=timeout, preexec_fn=_child_setup(), env=_env(), cwd=kw.get("cwd", ROOT))


def assert_one_line_error(err, code, job, match):
    lines = err.strip().splitlines()
    assert code == 2, err
    assert len(lines) == 1, err
    assert lines[0].startswith(f"foanalysis {job}: error: "), err
    assert "Traceback" not in err and "warning" not in err.lower()
    assert match in lines[0], lines[0]


# --------------------------------------------------------------------------- bounded resources

REFUSED = [
    (("stability", "fo", "s^1e-400 + 1"), "stability", "s^1e-400"),
    (("stability", "fo", "1e-400 s + 1"), "stability", "underflows"),
    (("stability", "fo", "s^1.0000000000001 + s + 1"), "stability", "must differ by at least"),
    (("simulate", "--dt", "1e-9"), "simulate", "1e+10 samples"),
    (("simulate", "--t-end", "1e6"), "simulate", "2.5e+08 samples"),
    (("simulate", "sweep", "--points", "10000000"), "simulate", "points = 10000000 sigma values x 2 modes"),
    (("bode", "--points", "10000000", "--out", "bode_test_unused.png"), "bode", "at most 100000 with the figure"),
    (("bode", "--points", "10000000", "--no-plot"), "bode", "[2, 1000000]"),
    (("bode", "--rho", "1e300", "--no-plot"), "bode", "rho = 1e+300"),
    (("bode", "--band", "1e-300", "1e300", "--no-plot"), "bode", "band (wb, wh) must lie within"),
    (("step", "--den", "s^1.3 + 1", "--t-end", "2000", "--dt", "1e-4", "--json"), "step", "2e+07 samples"),
    (("step", "--den", "s + 1", "--t-end", "10000", "--method", "recursive"), "step", "method 'recursive'"),
    (("stability", "region", "--points", "2000", "--out", "r.png"), "stability", "at most 1000 with the figure"),
]


@pytest.mark.parametrize("args,job,match", REFUSED, ids=[" ".join(c[0])[:40] for c in REFUSED])
def test_work_beyond_the_budget_is_one_line_before_the_work(args, job, match, tmp_path):
    res = run_cli(*args, cwd=str(tmp_path))
    assert_one_line_error(res.stderr, res.returncode, job, match)
    assert res.stdout == ""
    assert os.listdir(tmp_path) == []  # no figure, no partial output


@pytest.mark.parametrize("poly,stable", [
    # ~ 2s + 1 (the orders differ by 1e-6): zero near -0.5; degree 1e6 in w, so only the
    # argument principle runs, on a bounded grid
    ("s^1.000001 + s + 1", True),
    # w = s^1e-10: w + 1 has its zero at |arg w| = pi > q pi/2 (stable), w - 1 at arg 0 (unstable)
    ("s^0.0000000001 + 1", True),
    ("s^0.0000000001 - 1", False),
])
def test_extreme_orders_stay_bounded_and_decide(poly, stable):
    res = run_cli("stability", "fo", "--json", "--", poly)
    assert res.returncode == 0, res.stderr
    doc = json.loads(res.stdout)
    assert doc["stable"] is stable


def test_two_thousand_terms_stay_bounded():
    # Positive coefficients and orders in [0, 2): for arg s = theta in (0, pi/2] every term has its
    # argument in [0, pi), so Im P > 0 and P has no zero in the closed right half-plane: stable.
    orders = [i / 1000 for i in range(1999)] + [1.9995]
    poly = " + ".join(f"{k + 1} s^{o:g}" for k, o in enumerate(orders))
    res = run_cli("stability", "fo", "--json", poly)
    assert res.returncode == 0, res.stderr
    doc = json.loads(res.stdout)
    assert doc["stable"] is True and doc["method"] == "argument-principle"
    assert "not attempted" in doc["matignon"]["note"]


def test_limits_can_be_raised_by_the_environment(monkeypatch):
    from foanalysis.limits import check_simulation

    with pytest.raises(ParameterError, match="limits 1 GiB"):
        check_simulation(2_500_000, 1, 0.004, 10_000.0)
    monkeypatch.setenv("FOANALYSIS_MAX_SECONDS", "1e9")
    monkeypatch.setenv("FOANALYSIS_MAX_MEMORY_MB", "1e9")
    check_simulation(2_500_000, 1, 0.004, 10_000.0)
    monkeypatch.setenv("FOANALYSIS_MAX_SECONDS", "soon")
    with pytest.raises(ParameterError, match="FOANALYSIS_MAX_SECONDS"):
        check_simulation(10, 1, 0.004, 0.04)


def test_long_gl_runs_use_a_short_memory_window():
    from foanalysis.limits import GL_AUTO_WINDOW, gl_window

    assert gl_window(GL_AUTO_WINDOW, None) is None  # full memory up to the window
    assert gl_window(GL_AUTO_WINDOW + 1, None) == GL_AUTO_WINDOW
    assert gl_window(10 * GL_AUTO_WINDOW, 123) == 123  # the user's choice is kept


# --------------------------------------------------------------------------- interrupts and pipes

def test_ctrl_c_is_one_line_and_exit_130():
    p = subprocess.Popen([sys.executable, "-m", "foanalysis", "simulate", "--t-end", "400"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env(),
                         preexec_fn=_child_setup(), cwd=ROOT)
    time.sleep(2.5)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=60)
    assert p.returncode == 130
    assert err.strip().splitlines()[-1] == "interrupted" and "Traceback" not in err


def _replace_job(monkeypatch, job, func):
    """Make ``main([job, ...])`` run ``func`` in place of the job's runner (after parsing)."""
    import foanalysis.cli as cli

    real = cli.build_parser

    def patched():
        parser = real()
        parser._subparsers._group_actions[0].choices[job].set_defaults(func=func)
        return parser

    monkeypatch.setattr(cli, "build_parser", patched)


@pytest.mark.parametrize("job", ["derive", "stability", "bode", "step"])
def test_interrupt_in_any_job_is_one_line(job, capsys, monkeypatch):
    def interrupted(args):
        raise KeyboardInterrupt

    _replace_job(monkeypatch, job, interrupted)
    args = {"derive": [], "stability": [], "bode": ["--no-plot"], "step": ["--den", "s+1"]}[job]
    assert main([job, *args]) == 130
    assert capsys.readouterr().err == "interrupted\n"


def test_programming_error_shows_traceback_and_asks_to_report(capsys, monkeypatch):
    def bug(args):
        return {}["missing"]  # a KeyError, not the user's fault

    _replace_job(monkeypatch, "derive", bug)
    assert main(["derive"]) == 1
    err = capsys.readouterr().err
    assert "Traceback" in err and "KeyError" in err and "please report" in err.splitlines()[-1]


def test_plain_value_error_is_not_disguised_as_a_user_error(capsys, monkeypatch):
    def bug(args):
        raise ValueError("operands could not be broadcast together")

    _replace_job(monkeypatch, "derive", bug)
    assert main(["derive"]) == 1
    assert "internal error" in capsys.readouterr().err


def test_closed_pipe_and_closed_stdout_are_quiet():
    p = subprocess.Popen([sys.executable, "-m", "foanalysis", "step", "--den", "s + 1", "--t-end", "100",
                          "--json"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=_env(), cwd=ROOT)
    assert p.stdout.read(10).startswith(b'{"t": [')
    p.stdout.close()  # like `| head -c 10`
    err = p.stderr.read().decode()
    assert p.wait(timeout=60) == 0 and "Traceback" not in err and "Error" not in err

    def close_stdout():
        os.close(1)

    res = subprocess.run([sys.executable, "-m", "foanalysis", "stability", "fo", "s + 1"], capture_output=False,
                         stderr=subprocess.PIPE, text=True, env=_env(), preexec_fn=close_stdout, timeout=60,
                         cwd=ROOT)
    assert res.returncode == 0 and "Traceback" not in res.stderr


# --------------------------------------------------------------------------- order of validation

@pytest.mark.parametrize("args,match", [
    (["stability", "region", "--points", "5", "--out", "/no-such-dir/x.png"], "existing writable folder"),
    (["stability", "--out", "/no-such-dir/x.png"], "existing writable folder"),
    (["stability", "region", "--x", "sigma", "--sigma", "0.1", "--points", "5", "--no-plot"],
     "sigma must not be given when it is an axis"),
    (["stability", "region", "--y", "beta", "--beta", "0.5", "--points", "5", "--no-plot"],
     "beta must not be given when it is an axis"),
    (["quadruped", "--t-end", "0.1", "--out", "/no-such-dir/x.json"], "existing writable folder"),
    (["quadruped", "--t-end", "0.1", "--frames", "/proc/no-such/frames"], "frames must be a folder"),
    (["simulate", "--controller", "X", "sweep", "--points", "3"], "controller must be one of"),
    (["simulate", "--alpha", "1.5", "sweep", "--points", "3"], "--alpha is not used by 'simulate sweep'"),
    (["simulate", "--t-end", "1", "sweep", "--t-end", "2"], "given before and after 'sweep'"),
    (["simulate", "--t-end", "0.1", "--out", "/no-such-dir/x.png"], "existing writable folder"),
    (["step", "--den", "s + 1", "--out", "/no-such-dir/y.csv"], "existing writable folder"),
])
def test_options_are_checked_before_any_work_or_progress(args, match, capsys):
    code = main(args)
    cap = capsys.readouterr()
    assert_one_line_error(cap.err, code, args[0], match)
    assert cap.out == ""


def test_option_before_sweep_is_used_not_ignored(capsys):
    assert main(["simulate", "--controller", "io-aic", "--t-end", "0.4", "sweep", "--points", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["fixed"]["controller"] == "io-aic" and doc["fixed"]["t_end"] == 0.4


def test_help_shows_optional_sub_jobs_and_defaults(capsys):
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    text = capsys.readouterr().out
    assert "[sweep]" in text and "optional sub-job" in text and "(default 0.05)" in text
    with pytest.raises(SystemExit):
        main(["stability", "--help"])
    assert "[{region,fo}]" in capsys.readouterr().out


# --------------------------------------------------------------------------- report --out keeps user data

def _fake_previous_report(folder):
    """A folder as a previous report leaves it (its manifest made by the report's own writer)."""
    from foanalysis.report.manifest import write_manifest

    (folder / "figures").mkdir(parents=True)
    (folder / "index.md").write_text("# foanalysis report: previous\n")
    (folder / "numbers.json").write_text('{"generator": "foanalysis report"}\n')
    (folder / "figures" / "a.png").write_bytes(b"\x89PNG previous")
    write_manifest(str(folder))


def _snapshot(folder):
    out = {}
    for root, _, files in os.walk(folder):
        for f in files:
            p = os.path.join(root, f)
            with open(p, "rb") as fh:
                out[os.path.relpath(p, folder)] = fh.read()
    return out


@pytest.mark.parametrize("change,named", [
    ("user_figure", "figures/my_plot.png"),
    ("edited_index", "index.md"),
    ("user_subfolder", "figures/mine"),
    ("legacy_hand_index", "index.md"),
    ("legacy_user_figure", "figures/my_plot.png"),
])
def test_report_refuses_a_destination_holding_user_files(tmp_path, change, named, capsys):
    out = tmp_path / "dest"
    if change == "legacy_hand_index":  # no manifest: a hand-written index.md
        out.mkdir()
        (out / "index.md").write_text("my notes\n")
    elif change == "legacy_user_figure":  # a report from before manifests, plus a user figure
        (out / "figures").mkdir(parents=True)
        (out / "index.md").write_text("# foanalysis report: old\n")
        (out / "figures" / "fig3_orders.png").write_bytes(b"old figure")
        (out / "figures" / "my_plot.png").write_bytes(b"mine")
    else:
        _fake_previous_report(out)
    if change == "user_figure":
        (out / "figures" / "my_plot.png").write_bytes(b"mine")
    elif change == "edited_index":
        with open(out / "index.md", "a") as fh:
            fh.write("my addition\n")
    elif change == "user_subfolder":
        (out / "figures" / "mine").mkdir()
    before = _snapshot(out)
    code = main(["report", "--quick", "--out", str(out)])
    cap = capsys.readouterr()
    assert_one_line_error(cap.err, code, "report", os.path.join(str(out), named))
    assert _snapshot(out) == before
    assert sorted(os.listdir(tmp_path)) == ["dest"]


def test_the_repository_report_folder_stays_replaceable():
    # `foanalysis report` in a checkout replaces reports/ (with or without its manifest)
    from foanalysis.report.manifest import check_destination

    assert check_destination(os.path.join(ROOT, "reports")) in ("manifest", "legacy")


def _children(pid):
    kids = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as fh:
                    fields = fh.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid and fields[0] != "Z":
                kids.append(int(entry))
    return kids


def _alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGKILL])
def test_killed_report_leaves_destination_intact_and_no_orphans(tmp_path, sig):
    from foanalysis.report.manifest import remove_stale_temporaries

    out = tmp_path / "dest"
    _fake_previous_report(out)
    before = _snapshot(out)
    p = subprocess.Popen([sys.executable, "-m", "foanalysis", "report", "--quick", "--only",
                          "frequency,derivation", "--out", str(out)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=_env(), preexec_fn=_child_setup(2**31),
                         cwd=ROOT)
    workers = []
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and len(workers) < 2:
        time.sleep(0.2)
        workers = _children(p.pid)
    assert len(workers) == 2  # two section workers running
    time.sleep(1.0)
    p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    assert p.returncode == {signal.SIGINT: 130, signal.SIGTERM: 143, signal.SIGKILL: -signal.SIGKILL}[sig]
    time.sleep(0.5)
    assert not any(_alive(w) for w in workers)  # the workers died with their parent
    assert _snapshot(out) == before
    assert "Traceback" not in err and "leaked" not in err
    left = [n for n in os.listdir(tmp_path) if n != "dest"]
    if sig != signal.SIGKILL:
        assert err.strip().splitlines()[-1] == "interrupted" and left == []
    else:  # nothing can clean up after SIGKILL: the next run does
        assert len(left) == 1 and left[0].startswith(".report-")
        removed = remove_stale_temporaries(str(tmp_path), str(out))
        assert [os.path.basename(r) for r in removed] == left
        assert sorted(os.listdir(tmp_path)) == ["dest"] and _snapshot(out) == before


def test_stale_temporaries_of_live_runs_and_foreign_folders_are_kept(tmp_path):
    from foanalysis.report.manifest import mark_temporary, remove_stale_temporaries

    live = tmp_path / ".report-live"
    live.mkdir()
    mark_temporary(str(live))  # this (running) process
    foreign = tmp_path / ".report-notes"  # the user's, no marker
    foreign.mkdir()
    (foreign / "x.txt").write_text("mine")
    assert remove_stale_temporaries(str(tmp_path)) == []
    assert live.is_dir() and (foreign / "x.txt").read_text() == "mine"


def test_previous_report_renamed_by_a_killed_swap_is_put_back(tmp_path):
    from foanalysis.report.manifest import remove_stale_temporaries

    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True).stdout.strip()
    old = tmp_path / f".report-old-{dead}-dest"
    _fake_previous_report(old)
    remove_stale_temporaries(str(tmp_path), str(tmp_path / "dest"))
    assert sorted(os.listdir(tmp_path)) == ["dest"] and (tmp_path / "dest" / "figures" / "a.png").exists()


# --------------------------------------------------------------------------- the Python API

def test_gl_derivative_validates_its_inputs():
    from foanalysis import gl_derivative

    t = np.linspace(0.0, 1.0, 11)
    with pytest.raises(ParameterError, match=r"dt = 1e-300 with alpha = 1.5"):
        gl_derivative(t, 1.5, 1e-300)  # h^-alpha = 1e450
    with pytest.raises(ParameterError, match="overflow"):
        gl_derivative(t * 1e300, 1.5, 1e-10)
    with pytest.raises(ParameterError, match="y must be real numbers, got complex"):
        gl_derivative(t + 0.1j, 0.5, 0.1)
    with pytest.raises(ParameterError, match="y must be an array of real numbers"):
        gl_derivative(["a", "b"], 0.5, 0.1)
    with pytest.raises(ParameterError, match="alpha must be a real number, got '0.5'"):
        gl_derivative(t, "0.5", 0.1)


@pytest.mark.parametrize("num,den,exc,match", [
    (1, "s + 1", ParseError, "num must be an FO polynomial"),
    ("1", {"s": 1}, ParseError, "den must be an FO polynomial"),
    ("1", [(1.0, 2.0, 3.0)], ParameterError, r"den: terms must be \(order, coefficient\) pairs"),
    ("s^", "s + 1", ParseError, "num: cannot parse"),
])
def test_step_response_names_the_bad_argument(num, den, exc, match):
    from foanalysis.time.gl import step_response

    with pytest.raises(exc, match=match):
        step_response(num, den, 1.0, 0.1)


def test_oustaloup_transfer_function_order_is_capped_and_zpk_stays_accurate():
    from foanalysis.approx.oustaloup import oustaloup, oustaloup_zpk, zpk_response

    with pytest.raises(ParameterError, match=r"order must be an integer in \[1, 20\] for a TransferFunction"):
        oustaloup(0.5, (1e-2, 1e3), 30)
    with pytest.raises(ParameterError, match=r"order must be an integer in \[1, 1000\]"):
        oustaloup_zpk(0.5, (1e-2, 1e3), 5000)
    # the zero/pole form keeps its accuracy at large N: against the exact (jw)^0.5 four decades
    # inside the band, N = 200 is as good as N = 10 (what is left, ~5e-4, is the band edges' effect)
    w = np.logspace(-1, 1, 30)
    exact = w**0.5 * np.exp(1j * math.pi / 4)
    err = {n: np.max(np.abs(zpk_response(*oustaloup_zpk(0.5, (1e-4, 1e4), n), w) / exact - 1)) for n in (10, 200)}
    assert err[200] < 1e-3 and err[200] < 1.1 * err[10]


def test_frequency_responses_refuse_nan_zero_negative_and_conjugate_documented():
    from foanalysis import ImpedanceParams, fo_admittance, fo_admittance_response

    for bad, match in (([np.nan, 1.0], "omega must be finite"), ([0.0, 1.0], r"\(0, inf\)"),
                       ([-1.0, 1.0], r"\(0, inf\)"), ([1 + 1j], "complex"), (["x"], "real numbers")):
        with pytest.raises(ParameterError, match=match):
            fo_admittance_response(bad)
    p = ImpedanceParams(m_d=1.0, b_d=44.0, alpha=1.3, rho=0.5)
    w = np.array([0.3, 2.0, 50.0])
    # independent: principal-branch power written out, Y = 1/(m (jw)^a + b (jw + rho))
    ref = 1.0 / (w**1.3 * np.exp(1j * 1.3 * math.pi / 2) + 44.0 * (1j * w + 0.5))
    assert np.allclose(fo_admittance(w, p), ref, rtol=1e-12)
    assert np.allclose(fo_admittance(-w, p), np.conj(ref), rtol=1e-12)
    with pytest.raises(ParameterError, match="poles of the admittance"):
        fo_admittance([0.0], ImpedanceParams(rho=0.0))


# --------------------------------------------------------------------------- honest small things

def test_gl_step_response_starts_at_zero_for_strictly_proper():
    from foanalysis.time.gl import step_response

    _, y = step_response("1", "s^1.3 + 1", 1.0, 1e-2)
    assert y[0] == 0.0
    _, y = step_response("s + 2", "s + 1", 1.0, 1e-3)  # biproper: y(0+) = 1 (ratio of the top terms)
    assert abs(y[0] - 1.0) < 2e-3


def test_overflowing_response_is_said_not_printed_as_nan(capsys):
    from foanalysis.errors import StabilityWarning
    from foanalysis.time.gl import step_response

    with pytest.warns(StabilityWarning, match="overflows double precision"):
        res = step_response("1", "s^1.3 - 1", 1000.0, 0.01)
    # the zero s = 1 of s^1.3 - 1 makes y ~ e^t: it passes 1e300 near t = ln(1e300) = 690.8
    assert 600 < res.overflow_at < 720
    assert np.all(np.isfinite(res.y[res.t < res.overflow_at])) and np.all(np.isnan(res.y[res.t >= res.overflow_at]))
    assert main(["step", "--den", "s^1.3 - 1", "--t-end", "1000", "--dt", "0.01", "--method", "fast"]) == 0
    out = capsys.readouterr().out
    assert "nan" not in out.lower() and "inf" not in out.lower() and "overflow" in out
    # the default method refuses it in one line (every method overflows), never a silent NaN
    assert main(["step", "--den", "s^1.3 - 1", "--t-end", "1000", "--dt", "0.01"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    errors = [ln for ln in lines if "error:" in ln]
    assert len(errors) == 1 and "overflows" in errors[0] and all(ln.startswith("warning:") for ln in lines[:-1])


def test_diverged_simulation_table_has_no_nan(capsys):
    assert main(["simulate", "--sigma", "5", "--t-end", "2", "--realisation", "eq10"]) == 0
    out = capsys.readouterr().out
    assert "nan" not in out.lower() and "False" in out and "not defined" in out

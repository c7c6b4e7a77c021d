"""`foanalysis discretise`: JSON keys against the module's own realisation and scipy, export, bad input."""
import json

import numpy as np
import pytest


def test_json_keys_and_the_sections_against_the_exact_response(run_cli):
    from scipy.signal import sosfreqz

    import foanalysis

    code, out, err = run_cli(["discretise", "s^0.5", "--dt", "0.001", "--band", "0.1,1000", "--json"])
    assert code == 0, err
    doc = json.loads(out)
    assert {"method", "dt", "order", "sos", "num", "den", "max_error_db", "band", "stable"} <= set(doc)
    assert doc["stable"] and doc["dt"] == 0.001 and doc["band"] == [0.1, 1000.0]
    # the sections' response (scipy) against the exact sqrt(j w), a decade inside the band
    w = np.logspace(0, 2, 50)
    _, h = sosfreqz(np.array(doc["sos"]), worN=w * 0.001)
    exact = np.sqrt(1j * w)
    assert np.max(np.abs(20 * np.log10(np.abs(h / exact)))) < 0.05
    assert doc["max_error_db"] >= np.max(np.abs(20 * np.log10(np.abs(h / exact))))
    assert len(doc["sos"]) == len(foanalysis.discretisation("s^0.5", 0.001, band=(0.1, 1000)).sos)


def test_export_writes_the_file(run_cli, tmp_path):
    code, out, err = run_cli(["discretise", "1.2 + 0.8s^-0.9 + 0.3s^0.7", "--dt", "0.001", "--band", "0.01,100",
                              "--rolloff", "1000", "--export", "c", "--out", str(tmp_path), "--name", "fopid"])
    assert code == 0, err
    text = (tmp_path / "fopid.c").read_text()
    assert "fopid_step" in text and "12 second-order sections" in out


@pytest.mark.parametrize("extra, match", [
    (["--dt", "0.1", "--band", "0.1,1000"], "too coarse"),
    (["--dt", "0.001", "--band", "1000,0.1"], "wb < wh"),
    (["--dt", "0.001", "--band", "1"], "two numbers"),
    (["--dt", "0.001", "--out", "x"], "--export"),
])
def test_bad_input_exits_2_with_one_line(run_cli, extra, match):
    code, out, err = run_cli(["discretise", "s^0.5", *extra])
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and match in lines[0] and "Traceback" not in err, err


def test_the_cli_spells_every_method_of_the_module():
    from foanalysis.approx.discretise import DISCRETE_METHODS
    from foanalysis.cli.discretise import METHODS

    assert tuple(METHODS) == tuple(DISCRETE_METHODS)


def test_gl_fir_memory_and_precision_in_the_json(run_cli):
    from scipy.signal import sosfilt
    from scipy.special import binom

    code, out, err = run_cli(["discretise", "s^0.5", "--dt", "0.01", "--band", "1,100", "--method", "gl-fir",
                              "--memory", "30", "--precision", "float32,q7.24,q20.40", "--precision-steps", "200", "--json"])
    assert code == 0, err
    doc = json.loads(out)
    assert doc["memory"] == 30 and doc["method"] == "gl-fir"
    # the FIR's impulse response is the GL weights (-1)^k C(0.5, k) / dt^0.5
    x = np.zeros(30)
    x[0] = 1.0
    k = np.arange(30)
    assert np.allclose(sosfilt(np.array(doc["sos"]), x), (-1.0) ** k * binom(0.5, k) / 0.1, rtol=1e-6, atol=1e-9)
    pr = doc["precision"]
    assert pr["n_steps"] == 200 and set(pr) >= {"float32", "q7.24", "peak"}
    assert 0 < pr["float32"]["max_error"] < 1e-3 * pr["peak"]  # 29 zeros near |z| = 1 in cascade: 1.3e-4
    # the cascade's inner signals pass 2^7 (zeros near |z| = 1): q7.24 saturates and says so; q20.40 holds
    assert pr["q7.24"]["saturations"] > 0 and pr["q20.40"]["saturations"] == 0
    assert pr["q20.40"]["max_error"] < 1e-9 * pr["peak"]


def test_plant_check_in_the_json_and_the_text(run_cli):
    argv = ["discretise", "1 + 0.5s^-0.5", "--dt", "0.05", "--band", "0.01,20", "--order", "3", "--plant",
            "exp(-0.3s)/(s + 1)", "--t-end", "4", "--substeps", "2"]
    code, out, err = run_cli(argv + ["--json"])
    assert code == 0, err
    chk = json.loads(out)["sampled_loop"]
    from foanalysis.design.sampled_loop import verify_sampled

    want = verify_sampled("1 + 0.5s^-0.5", "exp(-0.3s)/(s + 1)", 0.05, band=(0.01, 20), order=3, t=4, substeps=2)
    assert chk["sampled"]["margins"]["phase_margin_deg"] == pytest.approx(want.margins["phase_margin_deg"])
    assert chk["continuous"]["step_info"]["Overshoot"] == pytest.approx(want.step_info_continuous["Overshoot"])
    assert chk["max_deviation"] == pytest.approx(want.max_deviation)
    code, out, err = run_cli(argv)
    assert code == 0 and "phase margin deg" in out and "continuous" in out, err


@pytest.mark.parametrize("extra, match", [
    (["--plant", "s + 1"], "improper"),
    (["--method", "gl-fir", "--memory", "0"], "memory must be"),
    (["--memory", "10"], "memory is the FIR length"),
    (["--precision", "float16"], "format must be"),
])
def test_bad_check_input_exits_2_with_one_line(run_cli, extra, match):
    code, out, err = run_cli(["discretise", "s^0.5", "--dt", "0.01", "--band", "1,100", *extra])
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and match in lines[0] and "Traceback" not in err, err


def test_plot_draws_the_sampled_and_continuous_steps(run_cli, tmp_path, monkeypatch):
    import foanalysis.cli.common as common

    seen = {}
    monkeypatch.setattr(common, "save_figure", lambda fig, path: seen.update(fig=fig, path=path))
    path = str(tmp_path / "chk.png")
    code, out, err = run_cli(["discretise", "1 + 0.5s^-0.5", "--dt", "0.1", "--band", "0.01,10", "--order", "3",
                              "--plant", "1/(s + 1)", "--t-end", "3", "--substeps", "4", "--plot", path, "--json"])
    assert code == 0, err
    chk = json.loads(out)["sampled_loop"]
    cont, fine, samples = seen["fig"].axes[0].get_lines()[:3]
    assert np.allclose(samples.get_xdata(), np.arange(31) * 0.1)
    assert np.max(np.abs(fine.get_ydata() - cont.get_ydata())) == pytest.approx(chk["max_deviation"])
    assert seen["path"] == path
    code, out, err = run_cli(["discretise", "s^0.5", "--dt", "0.01", "--band", "1,100", "--plot", path])
    assert code == 2 and "--plant" in err and len(err.strip().splitlines()) == 1

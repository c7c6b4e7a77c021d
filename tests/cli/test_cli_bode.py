"""`foanalysis bode` as a user runs it: JSON on stdout only, errors as one line with exit 2."""
import json
import subprocess
import sys

import numpy as np
import pytest

from foanalysis.cli import main
from foanalysis.paper.impedance import fo_admittance
from foanalysis.paper.params import ImpedanceParams


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_bode_json_shape_and_values(capsys, tmp_path):
    code, out, err = _run(capsys, "bode", "--alpha", "1.3", "--omega", "100,1,10", "--json",
                          "--out", str(tmp_path / "b.svg"))
    assert code == 0
    doc = json.loads(out)
    assert doc["omega"] == [100.0, 1.0, 10.0]
    assert set(doc["models"]) == {"exact", "oustaloup", "refined_oustaloup", "beta_mapped", "eq10", "eq10_implied"}
    exact = fo_admittance(np.array(doc["omega"]), ImpedanceParams())
    np.testing.assert_allclose(doc["models"]["exact"]["mag_db"], 20 * np.log10(np.abs(exact)), rtol=1e-12)
    np.testing.assert_allclose(doc["models"]["exact"]["phase_deg"], np.degrees(np.angle(exact)), rtol=1e-12)
    assert set(doc["max_error"]["oustaloup"]) == {"mag_db", "phase_deg"}
    assert set(doc["rms_error"]) == set(doc["max_error"])
    assert (tmp_path / "b.svg").stat().st_size > 0
    assert "oustaloup" in err  # the table goes to stderr with --json


def test_bode_several_alphas_is_a_list(capsys, tmp_path):
    code, out, _ = _run(capsys, "bode", "--alpha", "1.1,1.5,1.9", "--points", "30", "--json",
                        "--out", str(tmp_path / "b.png"))
    docs = json.loads(out)
    assert code == 0 and [d["alpha"] for d in docs] == [1.1, 1.5, 1.9]


def test_bode_below_one_notes_on_stderr(capsys):
    code, out, err = _run(capsys, "bode", "--alpha", "0.5", "--points", "10", "--json", "--no-plot")
    assert code == 0 and "beta_mapped" not in json.loads(out)["models"] and "exist only" in err


def test_bode_figure_data(tmp_path):
    from foanalysis.paper.comparison import compare_bode
    from foanalysis.plotting.bode import plot_bode_comparison

    comp = compare_bode(omega=np.logspace(-1, 2, 20))
    fig = plot_bode_comparison(comp)
    ax_mag = fig.axes[0]
    exact_line = ax_mag.lines[0]
    np.testing.assert_allclose(exact_line.get_ydata(), comp.models["exact"].mag_db)
    assert ax_mag.get_ylabel().startswith("|Y|") and fig.axes[3].get_xlabel() == "frequency (rad/s)"


@pytest.mark.parametrize("argv,match", [
    (["--alpha", "2.4"], "alpha must be in (0, 2)"),
    (["--alpha", "0"], "alpha must be in (0, 2)"),
    (["--alpha", "abc"], "alpha"),
    (["--band", "10", "1"], "wb < wh"),
    (["--order", "0"], "order"),
    (["--m-d", "0"], "m_d"),
    (["--b-d", "-44"], "b_d"),
    (["--rho", "nan"], "rho must be finite"),
    (["--omega", "1,inf"], "omega"),
])
def test_bode_bad_input_one_line_exit_2(capsys, argv, match):
    code, out, err = _run(capsys, "bode", "--no-plot", *argv)
    assert code == 2 and out == ""
    assert match in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_cli_subprocess_exit_code_and_no_traceback():
    proc = subprocess.run([sys.executable, "-m", "foanalysis", "bode", "--alpha", "2.4"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.strip() == "foanalysis bode: error: alpha must be in (0, 2) for bode, got 2.4"


def test_argparse_errors_are_one_line():
    proc = subprocess.run([sys.executable, "-m", "foanalysis", "bode", "--order", "x"], capture_output=True, text=True)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1


def test_import_is_light():
    code = ("import sys, foanalysis, foanalysis.cli; foanalysis.cli.build_parser(); "
            "heavy = [m for m in ('numpy', 'scipy', 'sympy', 'control', 'matplotlib', 'mujoco') if m in sys.modules]; "
            "print(','.join(heavy))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.strip() == ""


def test_every_public_name_resolves():
    import foanalysis

    for name in foanalysis.__all__:
        assert getattr(foanalysis, name) is not None, name


@pytest.mark.parametrize("band,match", [
    (["10", "1"], "lo < hi"), (["1e8", "1e9"], "at least one grid frequency"),
    (["nan", "1"], "error_band must be finite"), (["-1", "10"], "error_band must be in"),
])
def test_bode_error_band_validated(capsys, band, match):
    code, out, err = _run(capsys, "bode", "--no-plot", "--json", "--error-band", *band)
    assert code == 2 and out == "" and match in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("out,match", [("x.txt", "must end in .png, .svg or .pdf"),
                                       ("/no-such-dir/x.png", "existing writable folder")])
def test_bode_bad_out_fails_before_any_work(capsys, out, match):
    code, stdout, err = _run(capsys, "bode", "--out", out)
    assert code == 2 and stdout == "" and match in err and len(err.strip().splitlines()) == 1


def test_bode_extreme_frequencies(capsys):
    code, out, err = _run(capsys, "bode", "--no-plot", "--json", "--omega", "1e-30,1e30")
    doc = json.loads(out)
    assert code == 0 and all(v is not None for m in doc["models"].values() for v in m["mag_db"])
    code, out, err = _run(capsys, "bode", "--no-plot", "--json", "--omega", "1e-300,1")
    assert code == 2 and "omega must be in [1e-30, 1e+30]" in err

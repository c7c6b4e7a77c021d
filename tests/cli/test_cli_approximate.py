"""`foanalysis approximate`: JSON keys against closed forms and the exact response, the figure's data, bad input."""
import json

import numpy as np
import pytest


def _roots(pairs):
    return np.array([complex(a, b) for a, b in pairs])


def test_json_of_oustaloup_is_the_published_formula(run_cli):
    # Oustaloup's zeros -wb mu^((k+N+(1-r)/2)/(2N+1)), poles with (1+r)/2, gain wh^r: evaluated here by hand
    code, out, err = run_cli(["approximate", "s^0.5", "--band", "0.01,100", "--order", "2", "--json"])
    assert code == 0, err
    doc = json.loads(out)
    assert {"method", "band", "order", "zeros", "poles", "gain", "sos", "max_error_db", "roll_off"} <= set(doc)
    N, r, wb, wh = 2, 0.5, 0.01, 100.0
    k = np.arange(-N, N + 1)
    mu = wh / wb
    zeros = -wb * mu ** ((k + N + (1 - r) / 2) / (2 * N + 1))
    poles = -wb * mu ** ((k + N + (1 + r) / 2) / (2 * N + 1))
    assert np.allclose(np.sort(_roots(doc["zeros"]).real), np.sort(zeros), rtol=1e-9)
    assert np.allclose(np.sort(_roots(doc["poles"]).real), np.sort(poles), rtol=1e-9)
    assert doc["gain"] == pytest.approx(wh ** r, rel=1e-9)
    assert doc["roll_off"]["relative_degree"] == 0 and doc["band"] == [0.01, 100.0]


@pytest.mark.parametrize("method", ["oustaloup", "refined_oustaloup", "cfe", "matsuda", "charef"])
def test_sections_follow_the_exact_response(run_cli, method):
    from scipy.signal import freqs

    code, out, err = run_cli(["approximate", "1/(s^1.5 + 1)", "--method", method, "--band", "0.01,100",
                              "--order", "5", "--json"])
    assert code == 0, err
    doc = json.loads(out)
    w = np.logspace(-1, 1, 40)  # a decade inside each edge
    h = np.ones(w.size, complex)
    for row in doc["sos"]:
        h *= freqs(row[:3], row[3:], w)[1]
    exact = 1.0 / ((1j * w) ** 1.5 + 1.0)
    mag = np.abs(20 * np.log10(np.abs(h / exact)))
    assert np.max(mag) <= doc["max_error_db"] + 1e-9
    assert np.max(mag) < 0.6, np.max(mag)  # refined: its published bias 20 r log10(9/10) = -0.46 dB


def test_an_improper_fopid_needs_and_states_its_roll_off(run_cli):
    code, out, err = run_cli(["approximate", "1.2 + 0.8s^-0.9 + 0.3s^0.7", "--json"])
    assert code == 2 and "rolloff" in err and len(err.strip().splitlines()) == 1
    code, out, err = run_cli(["approximate", "1.2 + 0.8s^-0.9 + 0.3s^0.7", "--rolloff", "1000", "--json"])
    assert code == 0, err
    ro = json.loads(out)["roll_off"]
    assert ro["corner"] == 1000.0 and ro["poles_added"] == 1 and ro["relative_degree"] == 0


def test_carlson_two_iterations_is_the_published_filter(run_cli):
    code, out, err = run_cli(["approximate", "s^-0.5", "--method", "carlson", "--order", "2", "--band", "0.1,10",
                              "--json"])
    assert code == 0, err
    doc = json.loads(out)
    # (s^4 + 36 s^3 + 126 s^2 + 84 s + 9) / (9 s^4 + 84 s^3 + 126 s^2 + 36 s + 1)
    assert np.allclose(np.sort_complex(_roots(doc["zeros"])), np.sort_complex(np.roots([1, 36, 126, 84, 9])))
    assert np.allclose(np.sort_complex(_roots(doc["poles"])), np.sort_complex(np.roots([9, 84, 126, 36, 1])))
    assert doc["gain"] == pytest.approx(1 / 9)


def test_the_figure_draws_exact_and_realisation(run_cli, tmp_path, monkeypatch):
    import foanalysis.cli.common as common

    seen = {}
    monkeypatch.setattr(common, "save_figure", lambda fig, path: seen.update(fig=fig, path=path))
    path = str(tmp_path / "b.png")
    code, out, err = run_cli(["approximate", "s^0.5", "--band", "0.1,10", "--order", "3", "--plot", path])
    assert code == 0, err
    ax_m = seen["fig"].axes[0]
    exact, real = ax_m.get_lines()[:2]
    w = exact.get_xdata()
    assert np.allclose(exact.get_ydata(), 10 * np.log10(w))  # |sqrt(j w)| in dB
    assert real.get_label() == "oustaloup, N = 3"
    assert seen["path"] == path


@pytest.mark.parametrize("extra, match", [
    (["--band", "0,1"], "wb must be"),
    (["--band", "10,1"], "wb < wh"),
    (["--band", "1,inf"], "band must be finite"),
    (["--band", "1"], "two numbers"),
    (["--order", "0"], "order must be"),
    (["--method", "nope"], "invalid choice"),
    (["--plot", "x.txt"], "plot"),
])
def test_bad_input_exits_2_with_one_line(run_cli, extra, match):
    code, out, err = run_cli(["approximate", "s^0.5", *extra])
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and match in lines[0] and "Traceback" not in err, err


def test_the_cli_spells_every_method_of_the_module():
    from foanalysis.approx.realise import METHODS as module
    from foanalysis.cli.approximate import METHODS

    assert tuple(METHODS) == tuple(module)

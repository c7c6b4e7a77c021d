"""Sigma bounds summary, stability regions, their figure and `foanalysis stability` (CLI)."""
import json
import subprocess
import sys
import warnings
from fractions import Fraction

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
import sympy as sp

from foanalysis.cli import main
from foanalysis.errors import ParameterError, StabilityWarning
from foanalysis.plotting.stability import plot_region
from foanalysis.paper.regions import DEFAULT_RANGES, UNITS, VARIABLES, s_domain_bounds, sigma_bounds, stability_region
from foanalysis.paper.sampled_data import critical_sigma, spectral_radius

PAPER = dict(beta=0.3, dt=0.004, m_d=1.0, b_d=44.0, k_e=8000.0)


def _frac(p):
    return {k: Fraction(repr(v)) for k, v in p.items()}


# --------------------------------------------------------------------------------------------
# sigma_bounds / s_domain_bounds
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("p", [PAPER, dict(beta=0.7, dt=0.001, m_d=2.0, b_d=10.0, k_e=20000.0)])
def test_sigma_bounds_closed_forms_and_exact(p):
    f = _frac(p)
    printed = f["b_d"] * f["dt"] * f["beta"] * (1 - f["beta"]) / ((1 - f["beta"]) * f["m_d"] + f["b_d"] * f["dt"])
    derived = f["b_d"] * f["dt"] / ((1 - f["beta"]) * f["m_d"] + f["b_d"] * f["dt"])
    b = sigma_bounds(**p)
    assert b.printed_eq20 == pytest.approx(float(printed), rel=1e-14)
    assert b.derived == pytest.approx(float(derived), rel=1e-14)
    assert b.sampled_exact == b.by_discretisation["zoh"] == critical_sigma(**p)
    # the exact value is where the sampled loop's spectral radius crosses 1
    assert spectral_radius(b.sampled_exact * (1 - 1e-7), **p) < 1 < spectral_radius(b.sampled_exact * (1 + 1e-7), **p)
    d = b.as_dict()
    assert set(d) >= {"params", "printed_eq20", "derived", "sampled_exact", "by_discretisation"}
    assert set(d["by_discretisation"]) == {f"{m}{s}" for m in ("zoh", "tustin", "backward_euler", "forward_euler")
                                          for s in ("", "_current")}
    assert all(type(v) is float for v in d["by_discretisation"].values())


def test_paper_numbers():
    # Sec. 4.1: printed eq. 20 = 0.0422 < paper's sigma_max 0.05 < exact ZOH 0.1901 < derived 0.2009
    b = sigma_bounds()
    assert b.printed_eq20 == pytest.approx(0.036960 / 0.876, rel=1e-12)
    assert b.printed_eq20 < 0.05 < b.sampled_exact < b.derived
    assert b.exceeded_by(0.05) == ["printed_eq20"]
    assert b.exceeded_by(0.195) == ["printed_eq20", "sampled_exact"]


@pytest.mark.parametrize("key,S", [
    ("backward_euler_paper", lambda s, T: (1 - T * s) / (T * s)),  # the paper's approximation
    ("tustin", lambda s, T: 1 / (T * s) - sp.Rational(1, 2)),
    ("forward_euler_continuous", lambda s, T: 1 / (T * s)),
])
@pytest.mark.parametrize("p", [PAPER, dict(beta=0.6, dt=0.01, m_d=3.0, b_d=20.0, k_e=1e4)])
def test_s_domain_bounds_against_roots(key, S, p):
    # independent: numerator of M s^2 + B s + k_e (1 + sigma S(s)), roots by numpy
    s, sig = sp.symbols("s sigma")
    f = {k: sp.nsimplify(v) for k, v in p.items()}
    M, B = f["m_d"] / f["beta"], f["b_d"] / (f["beta"] * (1 - f["beta"]))
    num = sp.fraction(sp.together(M * s**2 + B * s + f["k_e"] * (1 + sig * S(s, f["dt"]))))[0]
    bound = getattr(s_domain_bounds(p["beta"], p["dt"], p["m_d"], p["b_d"]), key)
    for factor, stable in ((1 - 1e-6, True), (1 + 1e-6, False)):
        coeffs = [float(c) for c in sp.Poly(num.subs(sig, bound * factor), s).all_coeffs()]
        assert (np.max(np.roots(coeffs).real) < 0) == stable


def test_sigma_bounds_bad_input():
    with pytest.raises(ParameterError, match=r"dt must be in \(0, inf\), got -1"):
        sigma_bounds(dt=-1)
    with pytest.raises(ParameterError, match=r"beta must be in \(0, 1\).*got 1"):
        sigma_bounds(beta=1.0)
    with pytest.raises(ParameterError, match=r"k_e must be a real number"):
        sigma_bounds(k_e="stiff")


# --------------------------------------------------------------------------------------------
# stability_region
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def paper_region():
    return stability_region()  # sigma x beta, 200 x 200, paper values fixed


def test_region_defaults(paper_region):
    r = paper_region
    assert r.spectral_radius.shape == (200, 200)
    assert (r.x[0], r.x[-1]) == DEFAULT_RANGES["sigma"] and (r.y[0], r.y[-1]) == DEFAULT_RANGES["beta"]
    assert r.fixed == {"dt": 0.004, "m_d": 1.0, "b_d": 44.0, "k_e": 8000.0}


def test_region_grid_matches_exact_bound(paper_region):
    r = paper_region
    S = np.broadcast_to(r.x, r.spectral_radius.shape)
    crit = r.bounds["sampled_exact"]
    near = np.abs(S / crit - 1) < 1e-9
    assert np.array_equal(r.stable[~near], ((S > 0) & (S < crit))[~near])
    # per row: the first grid sigma with radius >= 1 lies within one step above the exact bound
    step = r.x[1] - r.x[0]
    for i in range(0, 200, 17):
        unstable = np.nonzero(r.spectral_radius[i, 1:] >= 1)[0]
        if unstable.size:
            first = r.x[1:][unstable[0]]
            assert 0 <= first - crit[i, 0] < step + 1e-12


def test_region_bounds_equal_pointwise_bounds(paper_region):
    r = paper_region
    for i, j in ((0, 0), (57, 120), (199, 199)):
        b = sigma_bounds(beta=r.y[i], **r.fixed)
        assert r.bounds["printed_eq20"][i, j] == pytest.approx(b.printed_eq20, rel=1e-13)
        assert r.bounds["derived"][i, j] == pytest.approx(b.derived, rel=1e-13)
        assert r.bounds["sampled_exact"][i, j] == pytest.approx(b.sampled_exact, rel=1e-13)
        assert r.margins["derived"][i, j] == pytest.approx(b.derived - r.x[j], abs=1e-15)


@pytest.mark.parametrize("x,y", [("dt", "beta"), ("k_e", "dt"), ("b_d", "m_d"), ("beta", "sigma")])
def test_region_other_axes(x, y):
    r = stability_region(x, y, points=(40, 30), k_e=12000.0) if "k_e" not in (x, y) else \
        stability_region(x, y, points=(40, 30))
    assert r.spectral_radius.shape == (30, 40)
    X, Y = np.meshgrid(r.x, r.y)
    grid = {x: X, y: Y, **r.fixed}
    ref = spectral_radius(grid["sigma"], grid["beta"], grid["dt"], grid["m_d"], grid["b_d"], grid["k_e"])
    np.testing.assert_array_equal(r.spectral_radius, ref)
    m = r.margins["sampled_exact"]
    sig = np.broadcast_to(grid["sigma"], m.shape)
    ok = np.abs(m) > 1e-9 * np.abs(sig)
    assert np.array_equal(r.stable[ok], ((m > 0) & (sig > 0))[ok])
    if "k_e" not in (x, y):
        assert r.fixed["k_e"] == 12000.0


def test_region_json_ready(paper_region):
    from foanalysis.cli.common import to_jsonable

    d = paper_region.as_dict()
    text = json.dumps(to_jsonable(d), allow_nan=False)
    back = json.loads(text)
    assert back["x"]["name"] == "sigma" and len(back["spectral_radius"]) == 200
    assert set(back["bounds"]) == {"printed_eq20", "derived", "sampled_exact"}


@pytest.mark.parametrize("kwargs,match", [
    (dict(x="alpha"), r"x must be one of sigma, beta, dt, m_d, b_d, k_e, got 'alpha'"),
    (dict(x="beta", y="beta"), r"x and y must be different parameters, got 'beta' twice"),
    (dict(points=1), r"points must be an integer in \[2, 2000\], got 1"),
    (dict(points=2.5), r"points must be an integer, got 2.5"),
    (dict(x_range=(0.3, 0.1)), r"sigma range must have lo < hi, got \(0.3, 0.1\)"),
    (dict(x_range=(0.0, float("inf"))), r"sigma range must be finite, got inf"),
    (dict(y_range=(0.0, 0.5)), r"beta must be in \(0, 1\).*got 0"),
    (dict(gamma=1.0), r"unknown fixed parameter 'gamma'"),
    (dict(dt=0.0), r"dt must be in \(0, inf\), got 0"),
])
def test_region_bad_input(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        stability_region(**kwargs)


# --------------------------------------------------------------------------------------------
# plot_region
# --------------------------------------------------------------------------------------------
def test_plot_region_contents(paper_region):
    fig = plot_region(paper_region, onsets=[(0.19, 0.3), (0.25, 0.5)])
    ax = fig.axes[0]
    assert ax.get_xlabel() == UNITS["sigma"] and ax.get_ylabel() == UNITS["beta"]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["exact sampled-data", "derived (corrected eq. 17-20)", "printed eq. 20",
                      "simulated instability onset"]
    onset_line = [ln for ln in ax.get_lines() if ln.get_label() == "simulated instability onset"][0]
    np.testing.assert_array_equal(onset_line.get_xdata(), [0.19, 0.25])
    np.testing.assert_array_equal(onset_line.get_ydata(), [0.3, 0.5])
    # the exact boundary's contour passes through (critical sigma, beta) of each row
    from matplotlib.contour import ContourSet

    sets = [c for c in ax.collections if isinstance(c, ContourSet)]
    assert len(sets) == 3
    verts = np.concatenate([p.vertices for p in sets[0].get_paths()])
    i = 100
    row = np.abs(verts[:, 1] - paper_region.y[i]) < 1e-12
    assert np.any(row)
    assert verts[row, 0] == pytest.approx(paper_region.bounds["sampled_exact"][i, 0], rel=1e-9)


def test_plot_region_marks_the_operating_point_and_cases_the_printed_line(paper_region):
    fig = plot_region(paper_region, operating_point=(0.05, 0.3), operating_label="operating point")
    ax = fig.axes[0]
    star = [ln for ln in ax.get_lines() if ln.get_label() == "operating point"][0]
    assert list(star.get_xdata()) == [0.05] and list(star.get_ydata()) == [0.3] and star.get_marker() == "*"
    from matplotlib.contour import ContourSet

    sets = [c for c in ax.collections if isinstance(c, ContourSet)]
    # drawn in BOUNDARY_STYLE order: the printed eq. 20 line last, with a dark casing
    assert sets[-1].get_path_effects() and not sets[0].get_path_effects()


def test_plot_region_into_given_axes_and_boundary_outside():
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.add_subplot()
    res = stability_region("sigma", "beta", x_range=(0.0, 0.01), y_range=(0.3, 0.4), points=10)
    assert plot_region(res, ax=ax) is fig
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[0] == "exact sampled-data (outside the plot)"


def test_region_plot_method_delegates_to_plot_region(paper_region):
    fig = paper_region.plot(operating_point=(0.05, 0.3), operating_label="operating point")
    ax = fig.axes[0]
    assert ax.get_xlabel() == UNITS["sigma"] and ax.get_ylabel() == UNITS["beta"]
    star = [ln for ln in ax.get_lines() if ln.get_label() == "operating point"][0]
    assert list(star.get_xdata()) == [0.05]


# --------------------------------------------------------------------------------------------
# CLI
# --------------------------------------------------------------------------------------------
def _run(capsys, argv):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_cli_bounds_json(capsys):
    code, out, err = _run(capsys, ["stability", "--beta", "0.3", "--dt", "0.004", "--m-d", "1", "--b-d", "44",
                                   "--k-e", "8000", "--json"])
    assert code == 0
    doc = json.loads(out)
    b = sigma_bounds(**PAPER)
    assert doc["params"] == {**PAPER, "T": PAPER["dt"]}  # "T": the deprecated key, kept beside "dt"
    sb = doc["sigma_bound"]
    assert (sb["printed_eq20"], sb["derived"], sb["sampled_exact"]) == (b.printed_eq20, b.derived, b.sampled_exact)
    assert sb["by_discretisation"] == b.by_discretisation
    assert "exact sampled-data" in err  # the table goes to stderr with --json


def test_cli_sigma_above_bound_warns_and_runs(capsys):
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        code, out, err = _run(capsys, ["stability", "--sigma", "0.25", "--json"])
    assert code == 0
    doc = json.loads(out)
    assert doc["at_sigma"]["stable_zoh"] is False and doc["at_sigma"]["spectral_radius"]["zoh"] > 1
    assert "warning: sigma = 0.25 is at or above the bound(s)" in err and "unstable" in err


def test_cli_sigma_above_printed_only(capsys):
    # main() routes warnings to one stderr line (it replaces warnings.showwarning)
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        code, out, err = _run(capsys, ["stability", "--sigma", "0.05"])
    assert code == 0
    assert "sigma = 0.05: spectral radius (zoh) 0.9264" in out
    assert err.startswith("warning: sigma = 0.05 is at or above the bound(s) printed_eq20 = 0.0421918;")
    assert "still stable" in err


def test_at_sigma_emits_stability_warning():
    from foanalysis.cli.stability import _at_sigma

    with pytest.warns(StabilityWarning, match=r"sampled_exact = 0.190092.*unstable"):
        res = _at_sigma(0.2, sigma_bounds())
    # 0.2 is below the derived bound 0.2009 but above the exact one: derived is not conservative
    assert res["exceeds"] == ["printed_eq20", "sampled_exact"]


@pytest.mark.parametrize("argv", [
    ["stability", "--beta", "0.5", "--k-e", "20000", "region", "--x", "dt", "--y", "sigma", "--points", "8",
     "--no-plot", "--json"],
    ["stability", "region", "--x", "dt", "--y", "sigma", "--points", "8", "--beta", "0.5", "--k-e", "20000",
     "--no-plot", "--json"],
    ["stability", "--json", "region", "--beta", "0.5", "--x", "dt", "--y", "sigma", "--points", "8", "--no-plot",
     "--k-e", "20000"],
])
def test_cli_region_options_before_or_after(capsys, argv):
    code, out, _ = _run(capsys, argv)
    assert code == 0
    doc = json.loads(out)
    assert doc["params"] == {"beta": 0.5, "m_d": 1.0, "b_d": 44.0, "k_e": 20000.0}
    ref = stability_region("dt", "sigma", points=8, beta=0.5, k_e=20000.0)
    np.testing.assert_array_equal(np.array(doc["region"]["spectral_radius"]), ref.spectral_radius)
    assert doc["out"] is None


def test_cli_region_writes_figure(capsys, tmp_path):
    out_file = tmp_path / "region.png"
    code, out, err = _run(capsys, ["stability", "region", "--points", "12", "--out", str(out_file)])
    assert code == 0 and out_file.stat().st_size > 0 and f"wrote {out_file}" in err


def test_cli_fo_wiring(capsys):
    code, out, _ = _run(capsys, ["stability", "fo", "0.8s^2.2 + 0.5s^0.9 + 1", "--json"])
    assert code == 0
    doc = json.loads(out)
    assert doc["stable"] is True and doc["commensurate_order"] == pytest.approx(0.1) and doc["method"]
    # s^2 + 1 has roots +-j (marginal, not stable); s^2 + 2 s + 1 is stable
    assert json.loads(_run(capsys, ["stability", "--json", "fo", "s^2 + 1"])[1])["stable"] is False
    assert json.loads(_run(capsys, ["stability", "fo", "s^2 + 2s + 1", "--json"])[1])["stable"] is True


@pytest.mark.parametrize("argv,match", [
    (["stability", "--dt", "0"], r"dt must be in \(0, inf\), got 0"),
    (["stability", "--beta", "1.5", "--json"], r"beta must be in \(0, 1\)"),
    (["stability", "region", "--dt", "-1", "--no-plot"], r"dt must be in \(0, inf\), got -1"),
    (["stability", "--sigma", "nan"], r"sigma must be finite"),
    (["stability", "--sigma", "-0.1"], r"sigma must be in \[0, inf\), got -0.1"),
    (["stability", "region", "--x", "sigma", "--y", "sigma"], r"x and y must be different"),
    (["stability", "region", "--points", "0"], r"points must be an integer in \[2, 2000\], got 0"),
    (["stability", "fo", "s^2 + + 1"], r"position"),
    (["stability", "--k-e", "abc"], r"invalid float value: 'abc'"),
])
def test_cli_bad_input_one_line_exit_2(capsys, argv, match):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse errors exit through the parser
        code = exc.code
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err
    import re

    assert re.search(match, lines[0])


def test_cli_constants_match_regions():
    from foanalysis.cli import stability as cli_stab

    assert cli_stab._VARIABLES == VARIABLES
    assert cli_stab._RANGES_HELP == ", ".join(f"{k} {lo:g}..{hi:g}" for k, (lo, hi) in DEFAULT_RANGES.items())


def test_cli_parser_is_light():
    code = ("import sys; from foanalysis.cli import build_parser; build_parser(); "
            "print([m for m in ('numpy', 'scipy', 'sympy', 'matplotlib', 'control') if m in sys.modules])")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip() == "[]"


def test_s_domain_bounds_is_a_result_whose_dict_access_warns():
    b = s_domain_bounds(PAPER["beta"], PAPER["dt"], PAPER["m_d"], PAPER["b_d"])
    assert list(b.as_dict()) == ["backward_euler_paper", "tustin", "forward_euler_continuous"]
    with pytest.warns(DeprecationWarning, match=r"SDomainBounds is a result object.*use result.tustin"):
        assert b["tustin"] == b.tustin
    with pytest.warns(DeprecationWarning):
        assert dict(b.items()) == b.as_dict() and list(b.keys()) == list(b.as_dict())

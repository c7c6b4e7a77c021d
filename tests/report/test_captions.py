"""Every quantitative statement of a figure caption is true of the figure's data, and the regeneration
commands the report prints reproduce its tables.

The sections come from the session's quick report (tests/report/conftest.py), built in this process
with the Figure objects kept, so the captions of the markdown can be checked against the lines
actually drawn.
"""
import io
import json
import re
import shlex
from contextlib import redirect_stdout

import numpy as np
import pytest

from foanalysis.cli import main


def _caption(md, name):
    m = re.search(r"!\[([^\]]*)\]\(figures/" + re.escape(name) + r"\.png\)", md)
    assert m, name
    return m.group(1)


def _num(pattern, text):
    m = re.search(pattern, text)
    assert m, (pattern, text)
    return float(m.group(1))


@pytest.fixture
def frequency(quick_build):
    """The frequency section and its figures, from the session's quick report (conftest.py)."""
    return quick_build.sections["frequency_section"], quick_build.figures


@pytest.fixture
def simulation(quick_build):
    """The simulation section and its figures, from the session's quick report (conftest.py)."""
    return quick_build.sections["simulation_section"], quick_build.figures


def _lines_by_label(ax):
    return {ln.get_label(): ln for ln in ax.get_lines()}


def test_effective_mass_and_damping_caption(frequency):
    sec, figs = frequency
    cap = _caption(sec.markdown, "effective_mass_damping")
    ax_m, ax_b, _ = figs["effective_mass_damping"].axes[:3]
    masses = [ln for ln in ax_m.get_lines() if ln.get_label().startswith("alpha=")]
    alphas = [float(ln.get_label().split("=")[1]) for ln in masses]
    assert alphas == sorted(alphas)
    w = masses[0].get_xdata()
    m = np.array([ln.get_ydata() for ln in masses])  # |m_eff|, positive for 1 < alpha < 2
    w_m = _num(r"effective mass falls as alpha decreases above ([\d.e+-]+) rad/s", cap)
    inc = np.all(np.diff(m, axis=0) > 0, axis=0)
    assert inc[w >= w_m * 1.05].all() and not inc[w <= w_m / 1.05].all()
    b = np.array([ln.get_ydata() for ln in ax_b.get_lines()[: len(masses)]])
    w_b = _num(r"damping rises as alpha decreases only below ([\d.e+-]+) rad/s", cap)
    dec = np.all(np.diff(b, axis=0) < 0, axis=0)
    assert dec[w <= w_b / 1.05].all() and not dec[w >= w_b * 1.05].all()
    w_f = _num(r"and falls as alpha decreases above ([\d.e+-]+) rad/s", cap)
    inc_b = np.all(np.diff(b, axis=0) > 0, axis=0)
    assert inc_b[w >= w_f * 1.05].all() and not inc_b[w <= w_f / 1.05].all()


def test_fig2_caption_phase_statement(frequency):
    sec, figs = frequency
    cap = _caption(sec.markdown, "bode_orders_fig2")
    ax_mag, ax_ph = figs["bode_orders_fig2"].axes[:2]
    labels = [ln.get_label() for ln in ax_mag.get_lines()]
    phases = ax_ph.get_lines()
    flat = re.search(r"for alpha = ([\d., ]+); for alpha", cap).group(1)
    flat = {float(a) for a in flat.split(",")}
    seen = set()
    for lab, ph in zip(labels, phases):
        m = re.match(r"exact FO, alpha=([\d.]+)", lab)
        if not m:
            continue
        a = float(m.group(1))
        seen.add(a)
        within = abs(ph.get_ydata()[-1] + 90 * a) <= 5.0
        assert within == (a in flat), a
    assert seen and flat < seen
    # the integer-order curve the paper compares against is drawn
    assert any("alpha = 2" in lab for lab in labels)


def test_bode_caption_error_numbers(frequency):
    sec, figs = frequency
    cap = _caption(sec.markdown, "bode_alpha_1.3")
    fig = figs["bode_alpha_1.3"]
    ax_mag, _, ax_emag, _ = fig.axes[:4]
    labels = [ln.get_label() for ln in ax_mag.get_lines()][1:]  # without "exact FO"
    err = dict(zip(labels, ax_emag.get_lines()))
    band = sec.numbers["error_band"]
    ln = err["eq. 10 filter"]
    w, y = ln.get_xdata(), ln.get_ydata()
    worst = np.max(np.abs(y[(w >= band[0]) & (w <= band[1])]))
    assert _num(r"eq\. 10 filter departs by up to ([\d.]+) dB", cap) == pytest.approx(worst, rel=0.05)
    ous = max(np.max(np.abs(err[k].get_ydata()[(w >= band[0]) & (w <= band[1])]))
              for k in ("Oustaloup", "refined Oustaloup"))
    assert ous < _num(r"Oustaloup filters stay below ([\d.]+) dB", cap)
    # the error band is marked (shaded) on both error panels
    for ax in fig.axes[2:4]:
        assert [p.get_label() for p in ax.patches] == [f"error band {band[0]:g}-{band[1]:g} rad/s"]


def test_fig7_caption_overshoots_are_the_drawn_maxima(simulation):
    sec, figs = simulation
    cap = _caption(sec.markdown, "fig7_transient")
    lines = _lines_by_label(figs["fig7_transient"].axes[0])
    fd = lines["f_d"].get_ydata()[-1]
    io_aic = np.max(lines["IO-AIC"].get_ydata()) - fd
    assert _num(r"largest for IO-AIC \(([\d.]+) N\)", cap) == pytest.approx(io_aic, rel=0.01)
    fo_ic = max(np.max(lines["FO-IC"].get_ydata()) - fd, 0.0)
    assert _num(r"smallest for FO-IC \(([\d.]+) N\)", cap) == pytest.approx(fo_ic, abs=0.01)
    others = [np.max(ln.get_ydata()) - fd for k, ln in lines.items() if k not in ("f_d", "IO-AIC")]
    assert io_aic > max(others)


def _sweep_marks(ax, mode):
    """sigma -> set of marks drawn for one tracking mode of a sweep figure."""
    marks = {}
    for ln in ax.get_lines():
        lab = ln.get_label()
        if not lab.endswith(f"({mode})") and f"({mode}:" not in lab and lab != f"simulated ({mode} tracking)":
            continue
        for x in np.asarray(ln.get_xdata(), float):
            marks.setdefault(round(float(x), 6), set()).add(lab.split(" (")[0])
    return marks


_UNSTABLE = ("diverged, stopped", "unstable: contact lost or growing", "unstable, rate not measurable")


@pytest.mark.parametrize("name", ["sigma_sweep", "sigma_sweep_gl"])
def test_sweep_caption_is_what_the_sweep_draws(simulation, name):
    sec, figs = simulation
    cap = _caption(sec.markdown, name)
    ax = figs[name].axes[0]
    lines = _lines_by_label(ax)
    # the fit against log(rho)/T, recomputed from the two drawn curves (only where it models the loop: eq. 10)
    if name == "sigma_sweep_gl":
        assert "follows log(rho)/T" not in cap and "not a model of this loop" in cap
    sim, exact = lines["simulated (ideal tracking)"], lines["exact ZOH model of the eq. 10 filter, log(rho)/T"]
    ex = dict(zip(np.round(exact.get_xdata(), 6), exact.get_ydata()))
    pairs = [(y, ex[round(x, 6)]) for x, y in zip(sim.get_xdata(), sim.get_ydata())
             if round(x, 6) in ex and abs(ex[round(x, 6)]) > 0.5]
    rel = [100 * abs(a / b - 1) for a, b in pairs]
    assert name == "sigma_sweep_gl" or _num(r"log\(rho\)/T within ([\d.e-]+) % at the median", cap) == pytest.approx(np.median(rel), rel=0.02)
    if name == "sigma_sweep":
        assert _num(r"% at the median and ([\d.e-]+) % at worst", cap) == pytest.approx(max(rel), rel=0.02)
        assert int(_num(r"over the (\d+) ideal-tracking runs", cap)) == len(rel)
    # stable up to lo, unstable from hi: every drawn run up to lo carries no unstable mark, the run at hi does
    marks = _sweep_marks(ax, "ideal")
    lo = _num(r"stable up to sigma = ([\d.]+) and lose stability from", cap)
    hi = _num(r"lose stability from ([\d.]+)", cap)
    for x, m in marks.items():
        if x <= lo + 1e-9:
            assert not m & set(_UNSTABLE), (x, m)
    assert marks[round(hi, 6)] & set(_UNSTABLE)
    # a run counted stable whose force fell to zero is ringed and named in the caption, never called plainly stable
    ringed = sorted(x for x, m in marks.items() if "counted stable, force fell to zero" in m)
    if ringed:
        m = re.search(r"at sigma = ([\d.]+)(?:-([\d.]+))? their force falls to zero", cap)
        assert m and float(m.group(1)) == pytest.approx(ringed[0]) and float(m.group(2) or m.group(1)) == \
            pytest.approx(ringed[-1])
    else:
        assert "falls to zero" not in cap.split("full plant")[0]
    # the full plant: contact lost from the first run that carries an unstable mark
    full = _sweep_marks(ax, "full")
    # runs counted stable with a sustained oscillation are squares, and the caption names their span
    for mode, mk in (("ideal", marks), ("full", full)):
        sq = sorted(x for x, m in mk.items() if "counted stable, sustained oscillation" in m)
        m = re.search(r"at sigma = ([\d.]+)(?:-([\d.]+))? (?:their|its) runs count as stable but hold a sustained "
                      r"oscillation", cap.split("full plant")[0 if mode == "ideal" else 1])
        assert bool(sq) == bool(m), mode
        if sq:
            assert float(m.group(1)) == pytest.approx(sq[0]) and float(m.group(2) or m.group(1)) == pytest.approx(sq[-1])
    first_bad = min(x for x, m in full.items() if m & set(_UNSTABLE))
    assert _num(r"loses contact from sigma = ([\d.]+)", cap) == pytest.approx(first_bad)
    if name == "sigma_sweep":
        assert sec.numbers["sigma_sweep"]["ideal"]["last_stable"] == pytest.approx(lo)
        step = 0.4 / 20  # quick sweep: 21 points on [0, 0.4]
        exact_bound = _num(r"the exact bound is ([\d.]+)", cap)
        assert lo - step <= exact_bound <= hi + step
    else:  # how far above the eq. 10 bound the GL runs first fail
        first = min(first_bad, hi)
        assert _num(r"first loss of stability or contact, at sigma = ([\d.]+)", cap) == pytest.approx(first)
    assert ax.get_title() and min(t.get_fontsize() for t in ax.get_legend().get_texts()) >= 9


def test_fig8_and_fig9_draw_each_controller_in_its_own_panel(simulation):
    _, figs = simulation
    for name, n in (("fig8_steady", 6), ("fig9_stiffness", 8)):
        panels = [ax for ax in figs[name].axes if ax.get_visible() and ax.get_title()]
        assert len(panels) == n, name
        assert len({ax.get_title() for ax in panels}) == n


def _regen(md_all, what):
    for line in md_all.splitlines():
        if line.startswith(f"- {what}:"):
            return shlex.split(line.split("`")[1])
    raise AssertionError(what)


def _run_json(argv):
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert main(argv) == 0
    return json.loads(buf.getvalue())


def _regenerate_lines(sec):
    return "\n".join(f"- {what}: `{cmd}`" for cmd, what in sec.regenerate)


def test_printed_bode_command_reproduces_the_table(frequency):
    sec, _ = frequency
    argv = _regen(_regenerate_lines(sec), "Bode and error table at alpha = 1.3 (add --json for the numbers)")
    assert argv[0] == "foanalysis"
    argv = [a for a in argv[1:] if a != "--out" and not a.endswith(".png")] + ["--no-plot", "--json"]
    doc = _run_json(argv)
    table = sec.numbers["default_alpha_1.3"]["max_error"]
    for model, err in table.items():
        assert doc["max_error"][model]["mag_db"] == pytest.approx(err["mag_db"], rel=1e-9)
        assert doc["max_error"][model]["phase_deg"] == pytest.approx(err["phase_deg"], rel=1e-9)


def test_printed_simulate_command_reproduces_the_controller_table(simulation, tmp_path):
    sec, _ = simulation
    argv = _regen(_regenerate_lines(sec), "Fig. 7/8 analogues and the first table (six controllers, GL operator)")
    argv = [a if not a.endswith(".png") else str(tmp_path / "fig7.png") for a in argv[1:]]
    doc = _run_json(argv)
    runs = {r["controller"]: r for r in (doc if isinstance(doc, list) else doc["runs"])}
    for c, m in sec.numbers["controllers"].items():
        assert runs[c]["metrics"]["overshoot_N"] == pytest.approx(m["overshoot_N"], rel=1e-9, abs=1e-12)
        assert runs[c]["metrics"]["steady_state_error_N"] == pytest.approx(m["steady_state_error_N"], rel=1e-9)


def test_printed_kd_and_law_commands_reproduce_their_rows(simulation):
    sec, _ = simulation
    lines = _regenerate_lines(sec)
    doc = _run_json(_regen(lines, "one row of the k_d table")[1:])
    run = doc[0] if isinstance(doc, list) else doc["runs"][0]
    row = [r for r in sec.numbers["k_d_sweep"] if r["controller"] == "io-ic" and r["k_d"] == 100.0][0]
    assert run["metrics"]["overshoot_N"] == pytest.approx(row["overshoot_N"], rel=1e-9)
    assert run["metrics"]["steady_state_error_N"] == pytest.approx(row["steady_state_error_N"], rel=1e-9)
    doc = _run_json(_regen(lines, "an adaptive row with the eq. 11 factor (sigma beta(1-beta) in the force-unit law)")[1:])
    run = doc[0] if isinstance(doc, list) else doc["runs"][0]
    assert run["metrics"]["overshoot_N"] == pytest.approx(sec.numbers["with_eq11_factor"]["overshoot_N"]["io-aic"],
                                                          rel=1e-9)


def test_printed_stability_command_reproduces_the_bounds_table():
    from foanalysis.paper.regions import sigma_bounds

    doc = _run_json(["stability", "--json"])
    bd = sigma_bounds().as_dict()  # what stability_section tabulates (sigma_bounds() at the defaults)
    for key in ("printed_eq20", "derived", "sampled_exact"):
        assert doc["sigma_bound"][key] == pytest.approx(bd[key], rel=1e-12)
    assert doc["sigma_bound"]["by_discretisation"] == pytest.approx(bd["by_discretisation"], rel=1e-12)


def test_fig3_caption_overshoots_are_the_drawn_maxima(simulation):
    sec, figs = simulation
    cap = _caption(sec.markdown, "fig3_orders")
    ax = figs["fig3_orders"].axes[0]  # the step row, full time
    lines = _lines_by_label(ax)
    fd = lines["f_d"].get_ydata()

    def over(label):
        ln = lines[label]
        t = ln.get_xdata()
        return np.max((ln.get_ydata() - fd)[t <= 2.0])

    assert _num(r"step: ([\d.]+) N at alpha = 1\.1", cap) == pytest.approx(over("FO-AIC alpha=1.1"), rel=0.03)
    assert _num(r"N at alpha = 1\.1, ([\d.]+) N at alpha = 1\.9", cap) == pytest.approx(over("FO-AIC alpha=1.9"),
                                                                                         rel=0.01)
    assert _num(r"([\d.]+) N for IO-AIC", cap) == pytest.approx(over("IO-AIC alpha=2"), rel=0.01)
    # each row has its zoom panel on the first 0.1 s
    zoom = figs["fig3_orders"].axes[1]
    assert zoom.get_lines()[0].get_xdata().max() <= 0.1 + 1e-9


def test_fig8_caption_offsets_and_bounds(simulation):
    sec, figs = simulation
    cap = _caption(sec.markdown, "fig8_steady")
    panels = {ax.get_title(): ax for ax in figs["fig8_steady"].axes if ax.get_visible() and ax.get_title()}
    y_ic = panels["IO-IC"].get_lines()[0].get_ydata()
    assert _num(r"for k_d = 484 N/m \(([\d.]+) N\)", cap) == pytest.approx(np.sqrt(np.mean(y_ic**2)), rel=0.01)
    worst = max(np.max(np.abs(panels[k].get_lines()[0].get_ydata()))
                for k in ("IO-AIC", "Fuzzy-IO-AIC", "FO-AIC", "Fuzzy-FO-AIC"))
    bound = _num(r"the adaptive ones stay within ([\d.]+) N of zero", cap)
    assert worst <= bound * 1.01 and worst >= bound * 0.95


def test_fig9_caption_peak_to_peak_about_the_trend(simulation):
    sec, figs = simulation
    cap = _caption(sec.markdown, "fig9_stiffness")
    panels = {ax.get_title(): ax for ax in figs["fig9_stiffness"].axes if ax.get_title()}
    for label, key in (("IO-IC", "io-ic"), ("Fuzzy-IO-AIC", "fuzzy-io-aic"), ("FO-IC", "fo-ic"),
                       ("Fuzzy-FO-AIC", "fuzzy-fo-aic")):
        ln = panels[f"{label}, stiffness profile 'ramp'"].get_lines()[0]
        t, f = ln.get_xdata(), ln.get_ydata()
        m = (t >= 6.0 - 1e-9) & (t <= 8.0 + 1e-9)
        coef = np.polyfit(t[m], f[m], 1)  # independent detrend: numpy's least-squares line
        p2p = np.ptp(f[m] - np.polyval(coef, t[m]))
        assert _num(re.escape(key) + r" ([\d.]+) N", cap.split("over 6-8 s:")[1]) == pytest.approx(p2p, rel=0.05)


@pytest.fixture
def study(quick_build):
    """The study section and its figures, from the session's quick report (conftest.py)."""
    return quick_build.sections["study_section"], quick_build.figures


def test_fig8_caption_names_every_limit_cycle_with_its_drawn_size(simulation):
    sec, figs = simulation
    cap = _caption(sec.markdown, "fig8_steady")
    panels = {ax.get_title(): ax for ax in figs["fig8_steady"].axes if ax.get_visible() and ax.get_title()}
    from foanalysis.paper.simulation.controllers import get_controller

    cycling = [c for c, m in sec.numbers["controllers"].items() if m["oscillating"]]
    assert ("sustained friction limit cycle" in cap) == bool(cycling)
    for c in sec.numbers["controllers"]:
        if c not in cycling:  # a settled row is never called a limit cycle
            assert f"{get_controller(c).label} (" not in cap.split("N of zero")[-1]
    for c in cycling:
        label = get_controller(c).label
        p2p = _num(re.escape(label) + r" \(([\d.]+) N peak-to-peak\)", cap)
        y = panels[label].get_lines()[0].get_ydata()
        assert p2p == pytest.approx(np.ptp(y), rel=0.02)


def test_bode_caption_bound_holds_inside_the_band_only(frequency):
    sec, figs = frequency
    cap = _caption(sec.markdown, "bode_alpha_1.3")
    band = sec.numbers["error_band"]
    assert f"inside the error band {band[0]:g}-{band[1]:g} rad/s" in cap
    fig = figs["bode_alpha_1.3"]
    labels = [ln.get_label() for ln in fig.axes[0].get_lines()][1:]
    err = dict(zip(labels, fig.axes[2].get_lines()))
    bound = _num(r"Oustaloup filters stay below ([\d.]+) dB", cap)
    w = err["Oustaloup"].get_xdata()
    outside = (w < band[0]) | (w > band[1])
    assert np.max(np.abs(err["Oustaloup"].get_ydata()[outside])) > bound  # "outside it they depart"


def test_study_histogram_keeps_diverged_runs_out_of_the_bins(study):
    sec, figs = study
    cap = _caption(sec.markdown, "study_overshoot_histogram")
    ax = figs["study_overshoot_histogram"].axes[0]
    n_stable = int(_num(r"Overshoot of the (\d+) stable runs", cap))
    n_apart = int(_num(r"the (\d+) runs that diverged or lost contact", cap))
    bars = [p for p in ax.patches if p.get_facecolor()[0] > 0.5]  # the red bar of the runs apart
    assert sum(p.get_height() for p in bars) == n_apart
    assert n_stable + n_apart == sec.numbers["points"] and "(N)" in ax.get_xlabel()
    assert sec.numbers["stable_fraction"] == pytest.approx(n_stable / sec.numbers["points"])


def test_fig2_overlay_legend_is_one_entry_per_order_and_model(frequency):
    sec, figs = frequency
    fig = figs["bode_orders_fig2"]
    (leg,) = fig.legends
    texts = [t.get_text() for t in leg.get_texts()]
    orders = [t for t in texts if t.startswith("alpha = ") and t != "alpha = 2"]
    curves = [ln.get_label() for ln in fig.axes[0].get_lines() if ln.get_label().startswith("exact FO, alpha=")]
    assert len(orders) == len(curves) >= 5  # one colour per drawn order ...
    assert "exact FO" in texts and any("beta" in t for t in texts)  # ... one style per model
    assert len(texts) <= len(orders) + 3 and min(t.get_fontsize() for t in leg.get_texts()) >= 9


def test_fig3_curves_are_told_apart_by_style_and_width(simulation):
    sec, figs = simulation
    fig = figs["fig3_orders"]
    for ax in fig.axes[:2]:
        lines = [ln for ln in ax.get_lines() if ln.get_color() != "k"][:6]
        styles = {(str(ln.get_linestyle()), round(ln.get_linewidth(), 2)) for ln in lines}
        assert len(styles) == len(lines) >= 5  # no two orders drawn alike
        assert sorted((ln.get_linewidth() for ln in lines), reverse=True) == [ln.get_linewidth() for ln in lines]
    assert min(t.get_fontsize() for t in fig.legends[0].get_texts()) >= 9


def test_study_map_caption_is_the_drawn_map(study):
    sec, figs = study
    cap = _caption(sec.markdown, "study_stability_map_sigma_alpha")
    ax = figs["study_stability_map_sigma_alpha"].axes[0]
    (mesh,) = ax.collections
    texts = {(round(t.get_position()[0], 9), round(t.get_position()[1], 9)): t.get_text() for t in ax.texts}
    xs, ys = sorted({k[0] for k in texts}), sorted({k[1] for k in texts})
    vals = np.asarray(mesh.get_array(), float).reshape(len(ys), len(xs))  # (alpha, sigma) cells
    assert len(texts) == vals.size  # every cell carries its share
    full = {}
    for j, a in enumerate(ys):
        for i, s in enumerate(xs):
            assert texts[(s, a)] == f"{vals[j, i]:.0%}"
            if vals[j, i] == 1.0:
                full.setdefault(a, []).append(s)
    stated = re.search(r"every run is stable at (.*?); the least", cap).group(1)
    if full:
        got = {float(m.group(1)): [float(x) for x in m.group(2).split(", ")]
               for m in re.finditer(r"alpha = ([\d.]+) at sigma = ([\d., ]+?)(?:;|$)", stated)}
        assert got == {float(f"{a:.3g}"): [float(f"{x:.3g}") for x in s] for a, s in full.items()}
    else:
        assert stated == "nowhere"
    j, i = np.unravel_index(np.nanargmin(vals), vals.shape)
    assert _num(r"least stable cell is alpha = ([\d.]+)", cap) == pytest.approx(ys[j])
    assert _num(r"sigma = ([\d.]+) \(\d+%\)$", cap) == pytest.approx(xs[i])
    assert "[-]" in ax.get_xlabel() and "[-]" in ax.get_ylabel()


@pytest.fixture
def stability(quick_build):
    """The stability section and its figures, from the session's quick report (conftest.py)."""
    return quick_build.sections["stability_section"], quick_build.figures


def _boundaries(ax):
    """Boundary name -> (x, y) of its drawn contour (the longest segment), by the colours of BOUNDARY_STYLE."""
    from matplotlib.colors import to_rgba
    from matplotlib.contour import ContourSet

    from foanalysis.plotting.stability import BOUNDARY_STYLE

    out = {}
    for c in ax.collections:
        if not isinstance(c, ContourSet):
            continue
        for name, st in BOUNDARY_STYLE.items():
            if np.allclose(c.get_edgecolor()[0], to_rgba(st["color"])):
                seg = max(c.allsegs[0], key=len)
                out[name] = (seg[:, 0], seg[:, 1])
    return out


def _x_at(xy, y0):
    x, y = xy
    order = np.argsort(y)
    return float(np.interp(y0, y[order], x[order]))


def test_sigma_beta_region_caption_is_the_drawn_boundaries(stability):
    sec, figs = stability
    cap = _caption(sec.markdown, "stability_region_sigma_beta")
    ax = figs["stability_region_sigma_beta"].axes[0]
    b = _boundaries(ax)
    for name, pat in (("printed_eq20", r"printed eq\. 20 boundary \(gold, black-cased\) is at sigma = ([\d.]+)"),
                      ("derived", r"the derived \(dashed\) at ([\d.]+)"), ("sampled_exact", r"the exact \(solid\) at ([\d.]+)")):
        assert _num(pat, cap) == pytest.approx(_x_at(b[name], 0.3), rel=0.02), name
    (star,) = [ln for ln in ax.get_lines() if ln.get_marker() == "*"]
    s_op = star.get_xdata()[0]
    printed, exact = _x_at(b["printed_eq20"], 0.3), _x_at(b["sampled_exact"], 0.3)
    assert (f"{'outside' if printed < s_op else 'inside'} the printed bound and "
            f"{'inside' if exact > s_op else 'outside'} the exact one") in cap
    assert min(t.get_fontsize() for t in ax.get_legend().get_texts()) >= 9


def test_t_sigma_region_caption_is_the_drawn_boundaries(stability):
    sec, figs = stability
    cap = _caption(sec.markdown, "stability_region_T_sigma")
    ax = figs["stability_region_T_sigma"].axes[0]
    b = _boundaries(ax)
    T = np.linspace(*ax.get_xlim(), 40)[1:-1]

    def y_at(name):
        x, y = b[name]
        order = np.argsort(x)
        return np.interp(T, x[order], y[order])

    ratio = y_at("sampled_exact") / y_at("printed_eq20")
    assert _num(r"the exact bound is ([\d.]+)-", cap) == pytest.approx(ratio.min(), rel=0.03)
    assert _num(r"the exact bound is [\d.]+-([\d.]+) times", cap) == pytest.approx(ratio.max(), rel=0.03)
    dev = np.abs(y_at("derived") / y_at("sampled_exact") - 1)
    assert _num(r"and ([\d.]+) % off at the largest", cap) == pytest.approx(100 * dev[-1], abs=1.5)


def test_error_atlas_caption_beta_mapped_is_flat_in_n(frequency):
    cap = _caption(frequency[0].markdown, "error_atlas")
    lo, hi = frequency[0].numbers["error_band"]
    panels = {ax.get_title(): ax for ax in frequency[1]["error_atlas"].axes if ax.get_title()}
    beta = [ax for t, ax in panels.items() if t.startswith("beta_mapped")]
    assert f"over {lo:g}-{hi:g} rad/s" in cap and beta and "does not depend on N" in cap
    for ax in beta:  # every row (one N) of the drawn map is the same
        (mesh,) = [c for c in ax.collections]
        v = np.asarray(mesh.get_array(), float)
        n_alpha = len(np.unique(np.round(mesh.get_coordinates()[0, :, 0], 9))) - 1
        v = v.reshape(-1, n_alpha)
        assert np.allclose(v, v[0])
    others = [ax for t, ax in panels.items() if not t.startswith("beta_mapped")]
    assert any(not np.allclose(np.asarray(a.collections[0].get_array(), float).reshape(-1, n_alpha),
                               np.asarray(a.collections[0].get_array(), float).reshape(-1, n_alpha)[0]) for a in others)


def test_every_report_figure_has_legends_readable_at_page_width(quick_build):
    small = []
    for name, fig in quick_build.figures.items():
        legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
        for leg in legends:
            sizes = [t.get_fontsize() for t in leg.get_texts()]
            if sizes and min(sizes) < 9:
                small.append((name, min(sizes)))
    assert not small and len(quick_build.figures) >= 15

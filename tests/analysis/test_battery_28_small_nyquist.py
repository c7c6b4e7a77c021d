"""Issue 28, "Smaller": the Nyquist count of loops with an (FO) integrator (it was "n/a") and a figure
that is not swamped by the low-frequency branch.

Oracles: the closed loop's own stability (Matignon / the argument principle on num + den, not the
Nyquist code), python-control's ``nyquist_response(...).count`` on integer-order loops, and closed
forms of the closed-loop poles.
"""
import json

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from foanalysis import fotf  # noqa: E402
from foanalysis.analysis.nyquist import nyquist_response  # noqa: E402

LOOPS = ["1/(s^0.5*(s+1))", "2/(s^1.5*(s+1))", "0.5/(s^1.5*(s+1))", "1/(s^2.5)", "0.3/(s^1.2*(s^0.6+1)^2)",
         "5*(s^0.4+1)/(s^1.8*(0.2s+1))", "1/(s*(s+1))", "10/(s*(s+1)*(s+2))", "12*(s+1)^2/(s^3*(0.1s+1)^2)",
         "2/(s-1)", "2/(s^0.5*(s^0.5-0.5))", "4/(s^0.7+1)^3", "1/(s^0.5+1)*exp(-s)"]


@pytest.mark.parametrize("loop", LOOPS)
def test_count_agrees_with_the_closed_loop_poles(loop):
    g = fotf(loop)
    r = nyquist_response(g)
    assert r.encirclements is not None, loop
    closed = g.feedback(1).stability()
    assert r.closed_loop_unstable == closed.n_unstable, (loop, r.encirclements, r.open_loop_unstable)
    assert (r.closed_loop_unstable == 0) is g.feedback(1).is_stable()


def test_both_verdicts_are_represented():
    z = [nyquist_response(x).closed_loop_unstable for x in LOOPS]
    assert 0 in z and any(v > 0 for v in z)
    assert any(nyquist_response(x).integrator_order % 1 for x in LOOPS)  # FO integrators among them


@pytest.mark.parametrize("num,den", [([10], [1, 3, 2, 0]), ([1], [1, 3, 2, 0]), ([2], [1, -1]),
                                     ([12, 24, 12], [0.01, 0.2, 1, 0, 0, 0]), ([3, 3], [0.1, 1, 0, 0]),
                                     ([40], [1, 2, 0, 0])])
def test_integer_loops_against_python_control(num, den):
    import warnings

    import control

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tf = control.tf(num, den)
        expected = control.nyquist_response(tf).count
    r = nyquist_response(tf)
    assert r.encirclements == expected


def test_type_one_and_a_half_closed_form():
    # L = k / s^1.5: closed loop s^1.5 + k, zeros s = k^(2/3) e^{+-i 2 pi/3} (|arg| > pi/2): stable,
    # but the arc of 1.5 pi at infinity must be counted for the sum to say so
    r = nyquist_response("3/s^1.5")
    assert r.integrator_order == 1.5 and r.encirclements == 0 and r.closed_loop_unstable == 0
    # L = 1/s^2.5: s^2.5 + 1 has zeros at arg = +-2 pi/5 < pi/2: two unstable
    r = nyquist_response("1/s^2.5")
    assert r.encirclements == 2 and r.closed_loop_unstable == 2


def test_figure_is_clipped_around_minus_one_and_says_so():
    r = nyquist_response("2/(s^1.5*(s+1))")
    assert np.max(np.abs(r.response)) > 1e4  # the branch that swamped the figure
    ax = r.plot().axes[0]
    lo, hi = ax.get_xlim()
    assert lo < -1 < hi and hi - lo < 10 and ax.get_ylim()[1] - ax.get_ylim()[0] < 10
    # the real-axis crossing left of -1 (where the count is decided) is inside the view
    crossing = np.flatnonzero(np.diff(np.sign(r.response.imag)))
    assert np.all(np.abs(r.response.real[crossing]) < hi)
    notes = " ".join(t.get_text() for t in ax.texts)
    assert "clipped" in notes and "1.5 pi at infinity" in notes
    assert "encirclements of -1: 2" in ax.get_title()
    # a curve that fits keeps its autoscaled view and no note
    ax = nyquist_response("1/(s+1)").plot().axes[0]
    assert "clipped" not in " ".join(t.get_text() for t in ax.texts)


def test_cli_reports_the_count(run_cli):
    code, out, err = run_cli(["nyquist", "1/(s^0.5*(s+1))", "--no-plot", "--points", "400"])
    assert code == 0 and "encirclements of -1: 0" in out and "n/a" not in out and "closed loop stable" in out
    code, out, err = run_cli(["nyquist", "2/(s^1.5*(s+1))", "--no-plot", "--points", "400", "--json"])
    doc = json.loads(out)
    assert code == 0 and doc["encirclements_clockwise"] == 2 and doc["integrator_order"] == 1.5
    assert doc["closed_loop_unstable_poles"] == 2 and doc["open_loop_unstable_poles"] == 0

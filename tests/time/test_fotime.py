"""FO time responses by Grunwald-Letnikov: Mittag-Leffler oracle (mpmath), integer-order closed
forms, the observed order of accuracy, fast solver against the O(N^2) recursion, bad input, CLI."""
import io
import json
import math
from contextlib import redirect_stderr, redirect_stdout

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from foanalysis.errors import ParameterError, ParseError, StabilityWarning
from foanalysis.time.convolution import recursive_solve as _recursive_solve, series_inverse, toeplitz_solve
from foanalysis.time.gl import forced_response, gl_system_sequence, step_response


def mittag_leffler(alpha, z, dps=40):
    """E_alpha(z) = sum z^k / Gamma(alpha k + 1) at ``dps`` digits (moderate |z| only)."""
    with mp.workdps(dps):
        z = mp.mpf(z)
        total, k = mp.mpf(0), 0
        while True:
            term = z**k / mp.gamma(alpha * k + 1)
            total += term
            k += 1
            if k > 10 and abs(term) < mp.mpf(10) ** (-dps + 5):
                return float(total)


def _ml_step(alpha, times):
    return np.array([1.0 - mittag_leffler(alpha, -(t**alpha)) for t in times])


PROBE = (1.0, 2.0, 3.0)


@pytest.mark.parametrize("alpha", [0.5, 0.8, 1.3, 1.8])
def test_step_against_mittag_leffler(alpha):
    dt = 2e-3
    t, y = step_response("1", f"s^{alpha} + 1", 3.0, dt)
    idx = [round(p / dt) for p in PROBE]
    err = np.max(np.abs(y[idx] - _ml_step(alpha, PROBE)))
    # first order: the error constant measured is ~alpha/2 .. 1 per unit dt
    assert err < 2.0 * dt


def mittag_leffler2(alpha, beta, z, dps=40):
    """Two-parameter E_{alpha,beta}(z) = sum z^k / Gamma(alpha k + beta)."""
    with mp.workdps(dps):
        z = mp.mpf(z)
        total, k = mp.mpf(0), 0
        while True:
            term = z**k / mp.gamma(alpha * k + beta)
            total += term
            k += 1
            if k > 10 and abs(term) < mp.mpf(10) ** (-dps + 5):
                return float(total)


@pytest.mark.parametrize("alpha, beta", [(1.5, 0.5), (1.3, 0.9), (0.8, 0.3)])
def test_fractional_numerator_against_two_parameter_mittag_leffler(alpha, beta):
    # step of s^beta / (s^alpha + 1) = L^-1[s^(beta-1) / (s^alpha + 1)]
    #                                = t^(alpha-beta) E_{alpha, alpha-beta+1}(-t^alpha)
    dt = 1e-3
    t, y = step_response(f"s^{beta}", f"s^{alpha} + 1", 3.0, dt)
    ref = np.array([p ** (alpha - beta) * mittag_leffler2(alpha, alpha - beta + 1, -(p**alpha))
                    for p in PROBE])
    idx = [round(p / dt) for p in PROBE]
    assert np.max(np.abs(y[idx] - ref)) < dt  # measured ~0.5 dt: first order


@pytest.mark.parametrize("alpha", [0.5, 1.3, 1.8])
def test_observed_order_is_one(alpha):
    errs = []
    for dt in (1e-2, 5e-3, 2.5e-3):
        t, y = step_response("1", f"s^{alpha} + 1", 3.0, dt)
        idx = [round(p / dt) for p in PROBE]
        errs.append(np.max(np.abs(y[idx] - _ml_step(alpha, PROBE))))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 0.9) & (orders < 1.1)), orders


@pytest.mark.parametrize("den, exact", [
    ("s + 1", lambda t: 1 - np.exp(-t)),
    ("s^2 + 1", lambda t: 1 - np.cos(t)),
    ("s^2 + 2 s + 5", lambda t: 0.2 * (1 - np.exp(-t) * (np.cos(2 * t) + 0.5 * np.sin(2 * t)))),
])
@pytest.mark.filterwarnings("ignore::foanalysis.errors.StabilityWarning")  # s^2 + 1: on the axis
def test_integer_orders_against_closed_forms(den, exact):
    errs = []
    for dt in (4e-3, 2e-3):
        t, y = step_response("1", den, 4.0, dt)
        errs.append(np.max(np.abs(y - exact(t))))
    assert errs[1] < 3 * 2e-3
    assert 1.8 < errs[0] / errs[1] < 2.2  # first order


def test_forced_ramp_against_closed_form():
    dt = 1e-3
    t = np.arange(3001) * dt
    res = forced_response("1", "s + 1", t, t)
    assert np.max(np.abs(res.y - (t - 1 + np.exp(-t)))) < 2 * dt


def test_num_equal_den_is_identity():
    t = np.arange(1001) * 1e-3
    u = np.sin(3 * t) + 0.2
    _, y = forced_response("s^0.7 + 2", "s^0.7 + 2", t, u)
    assert np.max(np.abs(y - u)) < 1e-12


def test_fractional_integrator_matches_gl_weights():
    # 1/s^0.5 applied to a step is GL of order -0.5: h^0.5 * cumsum of C^{-0.5}, and tends to
    # 2 sqrt(t/pi) (closed form of the half-integral of 1).
    from foanalysis.time.weights import gl_weights

    dt = 1e-3
    with pytest.warns(StabilityWarning, match="s = 0"):
        t, y = step_response("1", "s^0.5", 2.0, dt)
    ref = dt**0.5 * np.cumsum(gl_weights(-0.5, t.size))
    # t = 0: the exact value of 2 sqrt(t/pi) (strictly proper), not the scheme's h^0.5
    assert y[0] == 0.0
    assert np.max(np.abs(y[1:] - ref[1:])) < 1e-12
    assert abs(y[-1] - 2 * math.sqrt(2 / math.pi)) < 5e-3


@pytest.mark.parametrize("num, den", [
    ("1", "s^1.3 + 1"),
    ("0.5 s^0.4 + 1", "s^1.5 + 2 s^0.7 + 1"),
    ("s^0.9", "0.8 s^1.9 + 1.5 s^0.9 + 1"),
    ("3", "s + 3 s^0.5 + 2"),
])
def test_fast_agrees_with_recursive(num, den):
    t, y_fast = step_response(num, den, 3.0, 1e-3)
    _, y_rec = step_response(num, den, 3.0, 1e-3, method="recursive")
    assert np.max(np.abs(y_fast - y_rec)) < 1e-10


@settings(max_examples=25, deadline=None)
@given(st.integers(1, 700), st.integers(0, 2**32 - 1))
def test_toeplitz_solve_against_dense_triangular(n, seed):
    from scipy.linalg import solve_triangular, toeplitz

    rng = np.random.default_rng(seed)
    a = rng.normal(size=n) / (1.0 + np.arange(n)) ** 2
    a[0] = 2.0 + abs(a[0])
    r = rng.normal(size=n)
    ref = solve_triangular(toeplitz(a, np.zeros(n)), r, lower=True)
    assert np.allclose(toeplitz_solve(a, r), ref, rtol=1e-10, atol=1e-12)
    assert np.allclose(_recursive_solve(a, r), ref, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("alpha", [0.3, 1.0, 1.7, 2.4])
def test_series_inverse_of_gl_weights(alpha):
    # (1 - x)^alpha has the inverse series (1 - x)^-alpha: GL weights of order -alpha
    from foanalysis.time.weights import gl_weights

    g = series_inverse(gl_weights(alpha, 3000), 3000)
    ref = gl_weights(-alpha, 3000)
    # the inverse grows like n^(alpha-1): forward substitution loses ~log10(n^alpha) digits
    assert np.allclose(g, ref, rtol=1e-8, atol=1e-12)


def test_gl_system_sequence_combines_terms():
    from foanalysis.time.weights import gl_weights

    seq = gl_system_sequence("2 s^1.5 + 3", 50, 0.01)
    # GL of order 0 is the identity (weights 1, 0, 0, ...): the constant only moves seq[0]
    ref = 2 * 0.01**-1.5 * gl_weights(1.5, 50)
    ref[0] += 3.0
    assert np.allclose(seq, ref, rtol=1e-14)


def test_grid_and_unpacking():
    res = step_response("1", "s^1.3 + 1", 5, 1e-3)
    t, y = res
    assert t.size == y.size == 5001
    assert t[0] == 0.0 and abs(t[-1] - 5.0) < 1e-12
    d = res.as_dict()
    assert d["den"] == "s^1.3 + 1" and d["method"] == "fast"
    ax = res.plot().axes[0]  # FOTimeResponse.plot -> plotting.systems.plot_time_response
    np.testing.assert_array_equal(ax.lines[0].get_xdata(), t)
    np.testing.assert_array_equal(ax.lines[0].get_ydata(), y)
    assert ax.get_title() == "response of (1) / (s^1.3 + 1) (fast)"


@pytest.mark.parametrize("kwargs, match", [
    (dict(t_end=0, dt=1e-3), r"t_end must be in \(0, inf\)"),
    (dict(t_end=-1, dt=1e-3), "t_end"),
    (dict(t_end=1, dt=0), r"dt must be in \(0, inf\)"),
    (dict(t_end=1, dt=2), r"dt must be in \(0, t_end\]"),
    (dict(t_end=1, dt=0.3), "integer number of steps"),
    (dict(t_end=float("nan"), dt=0.1), "finite"),
    (dict(t_end=1e6, dt=1e-6), "at most"),
    (dict(t_end=1, dt=0.1, method="euler"), "method must be one of fast, recursive"),
])
def test_bad_time_arguments(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        step_response("1", "s + 1", **kwargs)


@pytest.mark.parametrize("u, match", [
    ("x", r"u must be a real number, got 'x'"),
    (["a"] * 11, r"u must be an array of real numbers, got 'a'"),
    ([1.0, [2.0, 3.0]] + [0.0] * 9, r"u must be an array of real numbers, got \[1.0, \[2.0, 3.0\]"),
    ([1j] * 11, r"u must be real numbers, got complex values"),
])
def test_non_numeric_inputs_are_parameter_errors(u, match):
    # these reached numpy as a bare ValueError/TypeError before the one validator family
    from foanalysis.time.gl import forced_response

    with pytest.raises(ParameterError, match=match):
        forced_response("1", "s^1.3 + 1", np.linspace(0, 1, 11), u)


def test_bad_systems():
    with pytest.raises(ParameterError, match="proper"):
        step_response("s^2", "s + 1", 1, 0.1)
    with pytest.raises(ParseError, match="position 5"):
        step_response("1", "s + x", 1, 0.1)
    # 1/dt - 10 = 0; the error comes before the stability warning (one line on the CLI)
    import warnings

    with pytest.raises(ParameterError, match="leading GL coefficient"), warnings.catch_warnings():
        warnings.simplefilter("error", StabilityWarning)
        step_response("1", "s - 10", 1, 0.1)


def test_bad_forced_inputs():
    t = np.arange(11) * 0.1
    with pytest.raises(ParameterError, match="shape of t"):
        forced_response("1", "s + 1", t, np.ones(5))
    with pytest.raises(ParameterError, match="uniformly spaced"):
        forced_response("1", "s + 1", t**2, np.ones(11))
    with pytest.raises(ParameterError, match="finite"):
        forced_response("1", "s + 1", t, np.r_[np.ones(10), np.nan])


def test_unstable_den_warns_and_runs():
    with pytest.warns(StabilityWarning, match="Re s >= 0"):
        t, y = step_response("1", "s^2.5 + 1", 2.0, 1e-3)
    assert np.all(np.isfinite(y))


def _cli(argv):
    from foanalysis.cli import main

    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def test_cli_json_is_one_document():
    code, out, err = _cli(["step", "--num", "1", "--den", "s^1.3 + 1", "--t-end", "2", "--dt", "1e-3", "--json"])
    assert code == 0
    doc = json.loads(out)
    assert len(doc["t"]) == len(doc["y"]) == 2001
    ref = _ml_step(1.3, [2.0])[0]
    assert abs(doc["y"][-1] - ref) < 2e-3


def test_cli_out_csv(tmp_path):
    path = tmp_path / "step.csv"
    code, out, err = _cli(["step", "--den", "s + 1", "--t-end", "1", "--dt", "0.1", "--out", str(path)])
    assert code == 0 and "wrote" in err
    rows = path.read_text().splitlines()
    assert rows[0] == "t,y" and len(rows) == 12
    assert abs(float(rows[-1].split(",")[1]) - (1 - math.exp(-1))) < 0.05


@pytest.mark.parametrize("argv, match", [
    (["step", "--den", "s^1.3 + x"], "position 9"),
    (["step", "--den", "s + 1", "--dt", "0.003"], "integer number of steps"),
    (["step", "--den", "s + 1", "--t-end", "-1"], "t_end"),
])
def test_cli_bad_input_one_line_exit_2(argv, match):
    code, out, err = _cli(argv)
    assert code == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and match in lines[0]


def test_docstrings_state_the_solver_as_it_is():
    # the block size and the complexity class the docs give are the code's (they drifted once)
    from foanalysis.time import convolution, gl as fotime

    assert f"{convolution._LEAF}-sample blocks solved densely): O(N log^2 N)" in fotime.__doc__
    assert f"blocks of {convolution._LEAF} samples" in convolution.toeplitz_solve.__doc__
    assert "O(N log^2 N) Toeplitz solve (default)" in fotime.forced_response.__doc__


@pytest.mark.parametrize("num, den, method", [
    ("1", "s^1.3 + 1", "fast"), ("s^0.5 + 2", "0.8s^2.2 + 0.5s^0.9 + 1", "recursive"), ("s", "s^2 + s", "fast"),
])
def test_old_num_den_path_is_the_system_objects_path(num, den, method):
    # One time-stepping path: the (num, den) functions and G.step_response give the same samples.
    # The oracle for the values is elsewhere (closed forms in this file); here the identity of the
    # two entry points, within round-off of the common power of s that the object cancels.
    import numpy as np

    from foanalysis.systems import fotf
    from foanalysis.systems.fopoly import parse_fo_poly
    from foanalysis.time.gl import step_response

    old = step_response(num, den, 2.0, 1e-2, method=method)
    new = fotf(f"({num})/({den})").step_response(old.t, method=method)
    assert np.allclose(old.y, new.y, rtol=1e-12, atol=1e-14)
    assert str(old.num) == str(parse_fo_poly(num)) and str(old.den) == str(parse_fo_poly(den))

"""Issue 28, item 1: python-control's own calls on FO systems (an FOTF is a control.TransferFunction).

Oracles: on an integer-order system written as an FOTF every call equals python-control's result on
the equivalent TransferFunction; on an FO system the numbers equal closed forms computed here with
numpy's principal power (``(1j*w)**a``), scipy's ``erfcx`` (the step of ``1/(s^0.5 + 1)``) and
roots derived by hand.
"""
import math
import subprocess
import sys
import warnings

import control
import matplotlib
import numpy as np
import pytest
from scipy.special import erfcx

import foanalysis
from foanalysis.errors import ParameterError
from foanalysis import fotf
from foanalysis.systems.citizen import NotRationalError
from foanalysis.systems.fotf import FOTF, as_fotf

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

W = np.logspace(-2, 2, 41)
TF = control.tf([1.0], [1.0, 1.0])
G = fotf("1/(s^0.5 + 1)")


def g_half(s):
    """``1/(s^0.5 + 1)`` with numpy's principal power: the independent evaluation."""
    return 1.0 / (np.asarray(s, dtype=complex) ** 0.5 + 1.0)


# integer-order systems of type 0, 1 and 2, as coefficient lists python-control builds itself
INTEGER = [([2.0], [1.0, 0.6, 1.0]), ([1.0, 2.0], [1.0, 1.0, 0.0]), ([10.0, 10.0], [0.1, 1.0, 0.0, 0.0])]


@pytest.fixture(params=range(len(INTEGER)), ids=["type0", "type1", "type2"])
def pair(request):
    tf = control.tf(*INTEGER[request.param])
    return fotf.from_control(tf), tf


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _bode_lines(sys, **kw):
    """(omega, magnitude), (omega, phase) as python-control draws them, on a fresh figure."""
    plt.close("all")  # bode_plot draws into the current figure: one system per figure
    cp = control.bode_plot(sys, **kw)
    return [(ln.get_xdata(), ln.get_ydata()) for ax in cp.axes[:, 0] for (ln,) in [ax.get_lines()]]


# --- an FOTF is a TransferFunction, and foanalysis still treats it as an FOTF ----------------
def test_fotf_is_a_transfer_function_and_stays_an_fotf():
    assert isinstance(G, control.TransferFunction) and isinstance(G, control.LTI)
    assert as_fotf(G) is G and isinstance(fotf(G), FOTF) and FOTF.from_control(G, name="H").name == "H"
    assert G[0, 0] is G and G[:, 0] is G
    with pytest.raises(ParameterError, match=r"SISO: only \[0, 0\]"):
        G[1, 0]


def test_subclassing_waits_for_python_control_to_be_imported():
    # the base swap happens on `import control`: no python-control cost before, a TF after
    code = ("import sys; from foanalysis import fotf; G = fotf('1/(s^0.5+1)'); G(1j); "
            "assert 'control' not in sys.modules; import control; "
            "assert isinstance(G, control.TransferFunction); print(control.dcgain(G))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert float(out.stdout.strip()) == 1.0


# --- integer-order systems: every call equals python-control's on the TransferFunction ---------
def test_bode_plot_default_range_equals_python_control(pair):
    g, tf = pair
    ours, theirs = _bode_lines(g), _bode_lines(tf)
    assert len(ours) == len(theirs) == 2
    for (xo, yo), (xt, yt) in zip(ours, theirs):
        assert np.array_equal(xo, xt) and np.allclose(yo, yt, rtol=1e-9, atol=1e-9)


def test_nyquist_and_nichols_equal_python_control(pair):
    g, tf = pair
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # python-control's own warnings on the type-2 loop, alike for both
        ro, rt = control.nyquist_response(g), control.nyquist_response(tf)
    assert ro.count == rt.count and np.allclose(ro.contour, rt.contour)
    assert np.allclose(ro.response, rt.response, rtol=1e-8)
    lo = control.nichols_plot(g, omega=W).lines[0][0]
    lt = control.nichols_plot(tf, omega=W).lines[0][0]
    assert np.allclose(lo.get_xdata(), lt.get_xdata(), atol=1e-9)
    assert np.allclose(lo.get_ydata(), lt.get_ydata(), atol=1e-9)


def test_frequency_response_evaluation_and_gains_equal_python_control(pair):
    g, tf = pair
    for a, b in zip(control.frequency_response(g, W), control.frequency_response(tf, W)):  # mag, phase, omega
        assert np.allclose(a, b, rtol=1e-12, atol=0)
    s = 0.3 + 1j * W
    for kw in ({}, {"squeeze": False}, {"squeeze": True}):
        a, b = g(s, **kw), tf(s, **kw)
        assert a.shape == b.shape and np.allclose(a, b, rtol=1e-12)
    assert np.allclose(g.horner(s), tf.horner(s), rtol=1e-12)
    assert control.evalfr(g, 2j) == pytest.approx(control.evalfr(tf, 2j), rel=1e-13)
    assert control.dcgain(g) == control.dcgain(tf) and type(control.dcgain(g)) is float  # real, as python-control's
    bw_ours, bw_theirs = control.bandwidth(g), control.bandwidth(tf)
    assert (math.isnan(bw_ours) and math.isnan(bw_theirs)) or bw_ours == pytest.approx(bw_theirs, rel=1e-9)
    assert np.allclose(g.to_tf()(s), tf(s), rtol=1e-12) and np.allclose(g.to_ss()(s), tf(s), rtol=1e-9)


def test_block_diagram_algebra_equals_python_control(pair):
    g, tf = pair
    h = control.tf([1.0, 3.0], [1.0, 5.0])
    s = 0.2 + 1j * W
    cases = [(control.feedback(g, h), control.feedback(tf, h)), (control.feedback(g, h, sign=1), control.feedback(tf, h, sign=1)),
             (control.series(h, g), control.series(h, tf)), (control.parallel(h, g), control.parallel(h, tf)),
             (h / g, h / tf), (g / h, tf / h), (control.series(control.ss(h), g), control.series(control.ss(h), tf)),
             (control.ss(h) / g, control.ss(h) / tf), (foanalysis.feedback(h, g), control.feedback(h, tf))]
    for ours, theirs in cases:
        assert isinstance(ours, FOTF)
        assert np.allclose(ours(s), theirs(s), rtol=1e-9)
    assert control.feedback(g, h, name="loop").name == "loop"


# --- FO systems: the numbers python-control draws and returns are the exact ones ---------------
def test_bode_plot_of_an_fo_system_draws_its_exact_response():
    (wm, mag), (wp, ph) = _bode_lines(G, omega=W, dB=False, deg=True)
    assert np.array_equal(wm, W) and np.array_equal(wp, W)
    assert np.allclose(mag, np.abs(g_half(1j * W)), rtol=1e-13)
    assert np.allclose(ph, np.degrees(np.angle(g_half(1j * W))), atol=1e-10)
    (wd, magd), _ = _bode_lines(G)  # its own default range
    assert np.allclose(magd, np.abs(g_half(1j * wd)), rtol=1e-13)
    (_, delayed), _ = _bode_lines(fotf("1/(s^0.5 + exp(-s))"), omega=W, dB=False)
    assert np.allclose(delayed, np.abs(1 / ((1j * W) ** 0.5 + np.exp(-1j * W))), rtol=1e-12)
    # a loop closed around a delay has no finite pole list: python-control's default range skips it
    (wl, loop), _ = _bode_lines(fotf("1/(s^0.5 + exp(-s))"), dB=False)
    assert wl.size > 100 and np.allclose(loop, np.abs(1 / ((1j * wl) ** 0.5 + np.exp(-1j * wl))), rtol=1e-12)


def test_nichols_and_frequency_response_of_an_fo_system():
    line = control.nichols_plot(G, omega=W).lines[0][0]
    assert np.allclose(line.get_ydata(), 20 * np.log10(np.abs(g_half(1j * W))), atol=1e-11)
    assert np.allclose(line.get_xdata(), np.degrees(np.unwrap(np.angle(g_half(1j * W)))), atol=1e-9)
    mag, phase, omega = control.frequency_response(G, W)
    assert np.allclose(mag, np.abs(g_half(1j * W)), rtol=1e-13) and np.array_equal(omega, W)


def test_nyquist_counts_the_encirclements_of_an_fo_loop():
    # L = k/(s^0.5 + 1)^5, k = 5^5: with w = s^0.5, 1 + L = 0 at w = -1 + 5 exp(+-j pi/5), |arg w| = 44 deg
    # < 45 deg, i.e. a right-half-plane pair s = w^2; the open loop has no pole on the principal sheet
    L = fotf("3125/(s^0.5 + 1)^5")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # python-control's Nyquist-criterion check must agree too
        r = control.nyquist_response(L)
        assert control.nyquist_response(G).count == 0
    assert r.count == 2
    assert np.allclose(r.response, 3125 * g_half(r.contour) ** 5, rtol=1e-12)
    w = -1 + 5 * np.exp(1j * np.pi / 5)
    assert np.allclose(np.sort_complex(L.feedback().poles()), np.sort_complex([w ** 2, np.conj(w) ** 2]), rtol=1e-9)
    cp = control.nyquist_plot(L)
    assert cp.lines.size >= 1


def test_fo_algebra_through_python_control():
    s = 0.2 + 1j * W
    t = 1 / (s + 1)
    cases = [(control.feedback(G, TF), g_half(s) / (1 + g_half(s) * t)), (TF / G, t / g_half(s)),
             (G / TF, g_half(s) / t), (control.series(TF, G, TF), t * t * g_half(s)),
             (control.parallel(G, control.ss(TF)), g_half(s) + t), (foanalysis.feedback(TF, G), t / (1 + t * g_half(s)))]
    for got, want in cases:
        assert np.allclose(got(s), want, rtol=1e-12)


def test_bandwidth_of_an_fo_system_against_its_closed_form():
    # |1 + 0.01 sqrt(w) e^{j pi/4}|^2 = 10^0.3 (3 dB): x^2 + sqrt(2) x + 1 - 10^0.3 = 0, x = 0.01 sqrt(w);
    # python-control's generic LTI.bandwidth would search 0.1..10 rad/s only (no poles) and say inf
    x = (-math.sqrt(2) + math.sqrt(2 - 4 * (1 - 10 ** 0.3))) / 2
    assert control.bandwidth(fotf("1/(0.01 s^0.5 + 1)")) == pytest.approx((x / 0.01) ** 2, rel=1e-10)
    assert math.isnan(control.bandwidth(fotf("1/s^0.5")))
    with pytest.raises(ParameterError, match="dbdrop must be a negative"):
        G.bandwidth(3)


def test_step_info_on_fo_step_response_data():
    # step of 1/(s^0.5 + 1) is 1 - E_{1/2}(-t^{1/2}) = 1 - erfcx(sqrt(t))
    t = np.linspace(0.0, 40.0, 801)
    y = G.step_response(t, method="exact").y
    ours, exact = control.step_info(y, t), control.step_info(1 - erfcx(np.sqrt(t)), t)
    assert ours.keys() == exact.keys()
    for key in ours:
        assert ours[key] == pytest.approx(exact[key], rel=1e-9, abs=1e-12), key
    g, tf = fotf("2/(s^2 + 0.6s + 1)"), control.tf([2.0], [1.0, 0.6, 1.0])
    ti = np.linspace(0.0, 30.0, 601)
    ours = control.step_info(g.step_response(ti, method="exact").y, ti)
    theirs = control.step_info(np.ravel(control.step_response(tf, ti).y), ti)  # python-control's simulation, same grid
    for key in ours:
        assert ours[key] == pytest.approx(theirs[key], rel=1e-6, abs=1e-9), key


# --- what python-control cannot do with an FO system is refused, saying what to use ------------
SS = control.ss(TF)


@pytest.mark.parametrize("call, match", [
    (lambda: control.feedback(TF, G), "foanalysis.feedback"),
    (lambda: control.feedback(1, G), "foanalysis.feedback"),
    (lambda: SS * G, r"G \* ss"),
    (lambda: SS + G, r"G \+ ss"),
    (lambda: control.series(G, SS), r"G \* ss"),
    (lambda: control.feedback(SS, G), "foanalysis.feedback"),
    (lambda: control.ss(G), "G.approximate"),
    (lambda: control.step_response(G), "G.step_response"),
    (lambda: control.step_info(G), "G.step_response"),
    (lambda: control.stability_margins(G), "foanalysis.stability_margins"),
    (lambda: control.root_locus_map(G), "G.approximate"),
    (lambda: G.num_array, "foanalysis.feedback"),
    (lambda: G.den_list, "G.approximate"),
    (lambda: G.minreal(), "cancels common powers"),
    (lambda: G.sample(0.1), "G.discretise"),
    (lambda: G.append(TF), "G.approximate"),
    (lambda: G.returnScipySignalLTI(), "G.approximate"),
    (lambda: G.to_tf(), "G.approximate"),
    (lambda: G.initial_response(), "G.forced_response"),
])
def test_what_needs_polynomials_is_refused_clearly(call, match):
    with pytest.raises(NotRationalError, match=match):
        call()


def test_signal_names_and_notebook_display():
    with pytest.raises(ParameterError, match="one input"):
        G.set_inputs(2)
    assert G.input_labels == ["u[0]"] and G.output_labels == ["y[0]"] and G.shape == (1, 1)
    assert G._isstatic() is False and fotf("3")._isstatic() is True
    assert G._repr_html_() is None and G._repr_latex_().startswith("$$")  # notebooks show the LaTeX
    assert G._repr_eval_() == repr(G)


def test_time_responses_print_sizes_and_ranges_not_every_sample():
    t = np.linspace(0.0, 10.0, 501)
    r = G.step_response(t, method="exact")
    text = repr(r)
    assert len(text) < 700 and text.count("501 values") == 4  # t, y, u, error estimate
    assert f"y=<501 values in [0, {float(np.max(1 - erfcx(np.sqrt(t)))):.6g}]>" in text
    assert r.y.size == 501  # every sample still in the field

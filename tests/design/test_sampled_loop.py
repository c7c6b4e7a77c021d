"""The discrete controller in the sampled loop (ZOH) against python-control's exact ZOH loop and the continuous design."""
import math
import warnings

import control
import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.signal import sosfreqz

from foanalysis.design.sampled_loop import verify_sampled
from foanalysis.errors import ParameterError


@pytest.mark.parametrize("plant, rational, shift, dt", [
    ("1/(s^2 + 1.4s + 1)", ([1.0], [1.0, 1.4, 1.0]), 0, 0.05),
    ("exp(-0.3s)/(s + 1)", ([1.0], [1.0, 1.0]), 3, 0.1),      # the delay: three whole samples
    ("(0.5s + 1)/(s + 2)", ([0.5, 1.0], [1.0, 2.0]), 0, 0.05),  # biproper: the loop's equation at each sample
])
def test_integer_plant_equals_the_exact_zoh_discretisation_in_feedback(plant, rational, shift, dt):
    chk = verify_sampled("1 + 0.5s^-0.5", plant, dt, band=(0.01, 10), order=4, t=6, substeps=4)
    Pd = control.sample_system(control.tf(*rational), dt, "zoh")
    if shift:
        Pd = Pd * control.tf([1.0], [1.0] + [0.0] * shift, dt)
    closed = control.feedback(chk.discrete.sys * Pd, 1)
    _, y = control.step_response(closed, chk.t)
    assert np.max(np.abs(np.ravel(y) - chk.y)) < 1e-8
    # the held control signal: C_d of the error, run by scipy on the sections
    from scipy.signal import sosfilt

    assert np.allclose(sosfilt(chk.discrete.sos, 1.0 - chk.y), chk.u, atol=1e-9)


def test_between_the_samples_the_output_is_the_held_input_through_the_plant():
    # for P = 1/(s + 1) each hold interval is exact: y(t_k + tau) = u_k + (y_k - u_k) e^{-tau}
    chk = verify_sampled("2 + s^-0.5", "1/(s + 1)", 0.1, band=(0.01, 10), order=3, t=3, substeps=5)
    tau = np.arange(5) * 0.02
    want = chk.u[:-1, None] + (chk.y[:-1, None] - chk.u[:-1, None]) * np.exp(-tau[None, :])
    assert np.allclose(chk.y_fine[:-1].reshape(-1, 5), want, atol=1e-10)


def test_the_sampled_loop_converges_to_the_continuous_one_as_dt_shrinks():
    # an FO plant and an integer PI (its bilinear realisation exact up to the map): the hold's O(dt) lag only
    dev = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the PI's integrator: a pole on the unit circle
        for dt in (0.04, 0.02):
            chk = verify_sampled("1 + 0.5/s", "1/(s^1.5 + 1)", dt, band=(0.01, 10), t=8, substeps=4)
            dev.append(chk.max_deviation)
            assert chk.margins["phase_margin_deg"] < chk.margins_continuous["phase_margin_deg"]  # the hold's lag
    assert 1.6 < dev[0] / dev[1] < 2.4 and dev[1] < 0.01


def _independent_margins(chk):
    # L(jw) = C_d(e^{jw dt}) (1 - e^{-jw dt})/(jw dt) P(jw), C_d by scipy on the sections, P = 2/(s^2 + 1.4 s + 1)
    dt = chk.dt

    def L(w):
        _, c = sosfreqz(chk.discrete.sos, worN=np.atleast_1d(w) * dt)
        s = 1j * np.atleast_1d(w)
        return c * (1 - np.exp(-s * dt)) / (s * dt) * 2 / (s**2 + 1.4 * s + 1)

    w = np.logspace(-2, math.log10(0.999 * math.pi / dt), 3000)
    mag = np.log(np.abs(L(w)))
    i = np.flatnonzero(np.sign(mag[:-1]) != np.sign(mag[1:]))[0]
    wgc = brentq(lambda x: float(np.log(np.abs(L(x)))[0]), w[i], w[i + 1], xtol=1e-13)
    im = L(w).imag
    j = [k for k in np.flatnonzero(np.sign(im[:-1]) != np.sign(im[1:])) if L(w[k]).real[0] < 0][0]
    wpc = brentq(lambda x: float(L(x).imag[0]), w[j], w[j + 1], xtol=1e-13)
    return wgc, np.degrees(np.angle(L(wgc)[0])) + 180.0, wpc, 1.0 / abs(L(wpc)[0]), L


def test_margins_of_the_plain_zoh_model_by_an_independent_search():
    chk = verify_sampled("1 + 0.5s^-0.5", "2/(s^2 + 1.4s + 1)", 0.02, band=(0.01, 20), order=4, t=5, aliases=0)
    wgc, pm, wpc, gm, L = _independent_margins(chk)
    m = chk.margins
    assert m["gain_crossover"] == pytest.approx(wgc, rel=1e-9)
    assert m["phase_margin_deg"] == pytest.approx(pm, abs=1e-7)
    assert m["phase_crossover"] == pytest.approx(wpc, rel=1e-9) and m["gain_margin"] == pytest.approx(gm, rel=1e-8)
    # and the continuous margins are stability_margins of C P, approached as dt shrinks
    assert abs(m["phase_margin_deg"] - chk.margins_continuous["phase_margin_deg"]) < 1.5


def test_margins_with_aliases_are_those_of_python_controls_exact_zoh_loop():
    # a coarse sample time, where the aliases matter: C_d(z) sample_system(P, dt, 'zoh')(z) at the crossovers
    dt = 0.25
    chk = verify_sampled("1 + 0.5s^-0.5", "2/(s^2 + 1.4s + 1)", dt, band=(0.01, 2), order=4, t=10, substeps=2)
    Pd = control.sample_system(control.tf([2.0], [1.0, 1.4, 1.0]), dt, "zoh")

    def L(w):
        return complex(Pd(np.exp(1j * w * dt))) * sosfreqz(chk.discrete.sos, worN=[w * dt])[1][0]

    m = chk.margins
    assert abs(L(m["gain_crossover"])) == pytest.approx(1.0, abs=1e-6)
    assert np.degrees(np.angle(L(m["gain_crossover"]))) + 180 == pytest.approx(m["phase_margin_deg"], abs=1e-4)
    assert L(m["phase_crossover"]).imag == pytest.approx(0.0, abs=1e-6)
    assert 1 / abs(L(m["phase_crossover"])) == pytest.approx(m["gain_margin"], rel=1e-6)
    plain = verify_sampled(chk.discrete, "2/(s^2 + 1.4s + 1)", t=10, substeps=2, aliases=0).margins
    assert abs(plain["gain_margin"] - m["gain_margin"]) > 1e-3  # the aliases are not negligible here


def test_json_document_and_the_result_unpacks():
    chk = verify_sampled("1 + 0.5s^-0.5", "1/(s + 1)", 0.05, band=(0.01, 20), order=3, t=4)
    t, y = chk
    assert t is chk.t and y is chk.y and t[1] == pytest.approx(0.05)
    doc = chk.as_dict()
    assert set(doc["sampled"]) == {"step_info", "margins"} and doc["plant"] == "(1) / (s + 1)"
    assert doc["max_deviation"] == pytest.approx(np.max(np.abs(chk.y_fine - chk.y_continuous)))


@pytest.mark.parametrize("kw, match", [
    ({"plant": "s + 1"}, "improper"),
    ({"dt": None}, "dt"),
    ({"substeps": 0}, "substeps"),
    ({"t": 1e5}, "samples"),
    ({"t": -1.0}, "t must be"),
    ({"aliases": -1}, "aliases"),
])
def test_bad_input(kw, match):
    args = {"controller": "1 + 0.5s^-0.5", "plant": "1/(s + 1)", "dt": 0.05, "band": (0.01, 20), "t": 2.0, **kw}
    with pytest.raises(ParameterError, match=match):
        verify_sampled(**args)


def test_the_realisation_method_is_the_module_function():
    from foanalysis.approx.discretise import discretisation

    d = discretisation("1 + 0.5s^-0.5", 0.05, band=(0.01, 20), order=3)
    a = d.verify("1/(s + 1)", t=3, substeps=2)
    b = verify_sampled(d, "1/(s + 1)", t=3, substeps=2)
    assert np.array_equal(a.y_fine, b.y_fine) and a.margins == b.margins and a.discrete is d


def test_a_sample_time_that_destabilises_the_loop_warns_and_still_runs():
    from foanalysis.errors import StabilityWarning

    # continuous: gm 1.94, pm 50 deg; at dt = 0.8 s the loop's phase crossover is at Nyquist, with |L| > 1
    with pytest.warns(StabilityWarning, match="likely unstable"):
        chk = verify_sampled("4 + s^-0.5", "exp(-0.2s)/(s + 1)", 0.8, band=(0.01, 1.5), order=3, t=30, substeps=4)
    assert chk.margins["gain_margin"] < 1 < chk.margins_continuous["gain_margin"]
    assert chk.margins["phase_crossover"] == pytest.approx(np.pi / 0.8)
    assert np.max(np.abs(chk.y[-5:])) > 1e3  # and the samples grow

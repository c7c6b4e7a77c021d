"""Sections in float32 and fixed point against float64: step-by-step float32 and hand-rounded fixed point as oracles."""
import numpy as np
import pytest
from scipy.signal import sosfilt

from foanalysis.approx.discretise import discretisation
from foanalysis.approx.precision import parse_format, precision_report, run_sections
from foanalysis.errors import ParameterError


def _float32_by_hand(sos, x):
    # transposed direct form II, every operation in np.float32
    s = np.asarray(sos, dtype=np.float32)
    w = np.zeros((len(s), 2), dtype=np.float32)
    out = np.zeros(len(x), dtype=np.float32)
    for n, xv in enumerate(np.asarray(x, dtype=np.float32)):
        v = xv
        for i, r in enumerate(s):
            y = np.float32(r[0] * v + w[i, 0])
            w[i, 0] = np.float32(np.float32(r[1] * v - r[4] * y) + w[i, 1])
            w[i, 1] = np.float32(r[2] * v - r[5] * y)
            v = y
        out[n] = v
    return out.astype(float)


def test_float32_is_the_step_by_step_float32_run_and_float64_is_sosfilt():
    d = discretisation("1/(s^0.5 + 1)", 0.01, band=(0.1, 100), order=3)
    x = np.random.default_rng(1).uniform(-1, 1, 400)
    y32, sat = run_sections(d.sos, x, "float32")
    assert sat == 0
    assert np.allclose(y32, _float32_by_hand(d.sos, x), rtol=0, atol=1e-5 * np.max(np.abs(y32)))
    y64, _ = run_sections(d.sos, x, "float64")
    assert np.array_equal(y64, sosfilt(d.sos, x))
    rep = d.precision(n_steps=400, formats=("float32", "float64"), signal=x)
    ref = sosfilt(d.sos, x)
    assert rep["float64"]["max_error"] == 0.0
    assert rep["float32"]["max_error"] == pytest.approx(np.max(np.abs(_float32_by_hand(d.sos, x) - ref)), rel=0.5)
    assert rep["peak"] == pytest.approx(np.max(np.abs(ref)))
    assert rep["float32"]["relative_error"] == pytest.approx(rep["float32"]["max_error"] / rep["peak"])


def test_fixed_point_by_hand_on_one_section():
    # y_n = 0.5 x_n + w, w <- 0.25 y_n (the stored state), in q3.2: multiples of 1/4, nearest with
    # ties up, range [-8, 7.75].  By hand (y; w):
    #   x=1: 0.5; w = q(0.125) = 0.25 (tie up)     x=1: 0.5 + 0.25 = 0.75; w = q(0.1875) = 0.25
    #   x=3: 1.5 + 0.25 = 1.75; w = q(0.4375) = 0.5
    #   x=20 saturates to 7.75: 3.875 + 0.5 = 4.375 -> 4.5 (tie up); w = q(1.125) = 1.25 (tie up)
    #   x=0: 1.25
    sos = [[0.5, 0.0, 0.0, 1.0, -0.25, 0.0]]
    y, sat = run_sections(sos, [1.0, 1.0, 3.0, 20.0, 0.0], "q3.2")
    assert y.tolist() == [0.5, 0.75, 1.75, 4.5, 1.25] and sat == 1


def test_fixed_point_error_shrinks_with_the_fraction_bits_and_saturation_is_counted():
    d = discretisation("1/(s^0.5 + 1)", 0.01, band=(0.1, 100), order=3)
    rep = d.precision(n_steps=300, formats=("q7.12", "q7.24", "q0.15"), signal="noise")
    assert rep["q7.24"]["max_error"] < 1e-2 * rep["q7.12"]["max_error"]
    assert rep["q7.24"]["saturations"] == 0
    assert np.max(np.abs(d.sos)) > 1 and rep["q0.15"]["saturations"] > 0  # coefficients beyond [-1, 1)


def test_the_twenty_pole_realisation_holds_in_float32_split_sections_where_the_polynomial_fails():
    import dataclasses

    from scipy.signal import lfilter, sos2tf

    # 21 real poles over four decades at dt = 0.01 s: the slow ones crowd z = 1
    d = discretisation("s^0.5", 0.01, "oustaloup-bilinear", band=(0.01, 100), order=10)
    split = dataclasses.replace(d, sections="split")
    assert d.poles.size >= 20 and split.sections == "split"
    x = np.ones(3000)
    ref = sosfilt(d.sos, x)
    b, a = sos2tf(d.sos)
    with np.errstate(all="ignore"):
        poly = lfilter(b.astype(np.float32), a.astype(np.float32), x.astype(np.float32)).astype(float)
    poly_err = np.max(np.abs(poly - ref)) if np.all(np.isfinite(poly)) else np.inf
    paired = d.precision(n_steps=x.size, formats=("float32",), signal=x)["float32"]["relative_error"]
    rep = split.precision(n_steps=x.size, formats=("float32",), signal=x)
    assert rep["float32"]["relative_error"] < 1e-4 < 1e-3 < paired
    assert poly_err > 1e3 * rep["float32"]["max_error"]


def test_split_sections_are_the_same_filter_with_real_poles_in_first_order_rows():
    from foanalysis.approx.precision import split_sections

    d = discretisation("1.2 + 0.8s^-0.9 + 0.3s^0.7", 0.001, band=(0.01, 100), rolloff=1000)
    rows = split_sections(d.zeros, d.poles, d.gain)
    n_real = int(np.sum(d.poles.imag == 0))
    assert int(np.sum((rows[:, 5] == 0) & (rows[:, 2] == 0))) >= n_real - 2 * int(np.sum(d.zeros.imag > 0))
    w = np.logspace(-2, 2, 30) * 0.001
    z = np.exp(1j * w)
    want = d.gain * np.prod(z[:, None] - d.zeros, axis=1) / np.prod(z[:, None] - d.poles, axis=1)
    got = np.prod([(r[0] + r[1] / z + r[2] / z**2) / (1 + r[4] / z + r[5] / z**2) for r in rows], axis=0)
    assert np.allclose(got, want, rtol=1e-6)  # rows' coefficients rounded once (poles 1e-5 from z = 1)
    with pytest.raises(ParameterError, match="no more zeros than poles"):
        split_sections([0.1, 0.2], [0.5], 1.0)
    with pytest.raises(ParameterError, match="sections must be one of"):
        discretisation("s^0.5", 0.01, band=(1, 100), sections="cascade")


@pytest.mark.parametrize("fmt, match", [("float16", "format must be"), ("q0.0", "fraction bits"),
                                        ("q40.40", "64 bits"), (3, "format must be")])
def test_bad_formats(fmt, match):
    with pytest.raises(ParameterError, match=match):
        parse_format(fmt)


def test_bad_signal_and_steps():
    with pytest.raises(ParameterError, match="signal must be"):
        precision_report([[1, 0, 0, 1, 0, 0]], signal="ramp")
    with pytest.raises(ParameterError, match="n_steps must be"):
        precision_report([[1, 0, 0, 1, 0, 0]], n_steps=0)

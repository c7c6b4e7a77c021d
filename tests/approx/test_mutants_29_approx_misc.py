"""Issue 29: approx layer details that no test pinned (JSON export keys and layout, Oustaloup's
TransferFunction order cap, the band error message, noise amplitude, matched-gain frequency, real
roots from the classical methods).
"""
import json
import warnings

import numpy as np
import pytest

from foanalysis.approx.discretise import discretisation
from foanalysis.approx.export import export
from foanalysis.approx.methods import _finish, cfe_zpk, matsuda_zpk
from foanalysis.approx.oustaloup import oustaloup, refined_oustaloup
from foanalysis.approx.precision import precision_report
from foanalysis.approx.realise import approximate
from foanalysis.errors import ParameterError


def test_export_json_document_keys_and_readable_layout():
    d = discretisation("s^0.5", 0.01, order=2, band=(0.1, 100))
    text = export(d, "json", name="half")
    doc = json.loads(text)
    assert set(doc) == {"name", "dt", "sos", "note"}
    assert doc["name"] == "half" and doc["dt"] == 0.01
    np.testing.assert_array_equal(np.asarray(doc["sos"]), np.asarray(d.sos))
    # a document meant for review and version control: indented, one value per line
    lines = text.splitlines()
    assert len(lines) > 4 * len(doc["sos"])
    assert any(line.startswith(' "name"') for line in lines)


@pytest.mark.parametrize("fn", [oustaloup, refined_oustaloup])
def test_transfer_function_order_cap(fn):
    with pytest.raises(ParameterError, match=r"order must be an integer in \[1, 20\].*got 21"):
        fn(0.5, band=(0.01, 100), order=21)
    assert fn(0.5, band=(0.01, 100), order=20) is not None


@pytest.mark.parametrize("band", [(1, 2, 3), 5, (1,)])
def test_approximate_bad_band_message_names_band(band):
    with pytest.raises(ParameterError, match=r"^band must be two numbers.*got"):
        approximate("s^0.5", band=band)


def test_noise_signal_in_unit_interval():
    # an identity section y = x: the float64 peak is the noise's max |x|, documented in [-1, 1]
    sos = [[1.0, 0.0, 0.0, 1.0, 0.0, 0.0]]
    rep = precision_report(sos, n_steps=2000, formats=("float32",), signal="noise", seed=3)
    assert 0.99 < rep["peak"] <= 1.0
    assert rep["signal"] == "noise" and rep["n_steps"] == 2000


def test_matched_gain_at_band_geometric_centre():
    # documented: "oustaloup-matched" matches the gain at sqrt(wb wh)
    wb, wh, dt = 0.1, 20.0, 0.05
    d = discretisation("s^0.5", dt, method="oustaloup-matched", band=(wb, wh), order=3)
    wm = np.sqrt(wb * wh)
    assert abs(d.response([wm])[0]) == pytest.approx(abs(d.continuous.response([wm])[0]), rel=1e-10)


@pytest.mark.parametrize("fn", [cfe_zpk, matsuda_zpk])
def test_negative_order_poles_at_origin_without_warnings(fn):
    # s^-0.5 = s^-1 s^0.5: a pole at the origin; computing it must not warn (run with -W error)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        z, p, k = fn(-0.5, (0.01, 100), 3)
    assert np.sum(p == 0) == 1 and np.isrealobj(p) and np.all(p <= 0)


def test_finish_roots_real_up_to_rounding_come_back_real():
    # roots of a real polynomial that are real but carry a rounding-level imaginary part
    p = np.array([-1e3 + 1e-10j, -1e3 - 1e-10j, -2e3 + 0j])
    z = np.array([-5e2 + 1e-11j, -5e2 - 1e-11j])
    zz, pp, k = _finish(0, z, p, 2.0)
    assert np.isrealobj(pp) and np.isrealobj(zz)
    np.testing.assert_allclose(pp, [-2e3, -1e3, -1e3])
    # a genuine complex pair of small modulus stays complex
    zz, pp, _ = _finish(0, [], [-1e-3 + 1e-10j, -1e-3 - 1e-10j], 1.0)
    assert np.iscomplexobj(pp) and np.all(np.abs(pp.imag) == 1e-10)

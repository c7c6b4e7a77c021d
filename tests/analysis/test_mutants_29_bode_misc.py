"""Issue 29: system_bode's documented data, the margins/routh JSON keys, Nyquist's plot(ax=).

Oracles: the closed form of G(jw) = 1/((jw)^a + 1), the textbook auxiliary polynomial of a Routh
row of zeros, the documented keys of the JSON documents.
"""
import json

import numpy as np
import pytest
import sympy as sp

from foanalysis.analysis.bode import system_bode
from foanalysis.analysis.margins import stability_margins
from foanalysis.analysis.nyquist import nyquist_response
from foanalysis.analysis.routh import routh_table

W = np.logspace(-1, 1, 9)
KEYS = {"mag_db", "phase_deg", "mag_err_db", "phase_err_deg", "max_mag_err_db", "max_phase_err_deg",
        "band", "order"}


def _exact(w, a=0.5):
    return 1.0 / ((1j * w) ** a + 1.0)


def test_system_bode_exact_data_match_closed_form():
    b = system_bode("1/(s^0.5+1)", W[::-1])
    np.testing.assert_allclose(b.omega, W)  # sorted increasing
    np.testing.assert_allclose(b.response, _exact(W), rtol=1e-12)
    np.testing.assert_allclose(b.mag_db, 20 * np.log10(np.abs(_exact(W))), rtol=1e-12, atol=1e-12)
    # phase of 1/(1 + (jw)^0.5): between 0 and -45 deg, continuous
    np.testing.assert_allclose(b.phase_deg, np.degrees(np.angle(_exact(W))), atol=1e-9)
    assert b.approximations == {}


def test_system_bode_approximation_entry_documented_keys_and_consistency():
    band, order = (1e-3, 1e3), 5
    b = system_bode("1/(s^0.5+1)", W, approximations=("oustaloup",), band=band, order=order)
    ap = b.approximations["oustaloup"]
    assert isinstance(ap, dict) and KEYS <= set(ap)
    assert ap["band"] == [1e-3, 1e3] and ap["order"] == 5
    # the approximation's curves are the exact ones plus the reported errors
    np.testing.assert_allclose(ap["mag_db"], b.mag_db + ap["mag_err_db"], atol=1e-9)
    np.testing.assert_allclose(ap["phase_deg"], b.phase_deg + ap["phase_err_deg"], atol=1e-9)
    # and close to the closed form well inside the band (Oustaloup, N = 5, 6 decades)
    np.testing.assert_allclose(ap["mag_db"], 20 * np.log10(np.abs(_exact(W))), atol=0.1)
    np.testing.assert_allclose(ap["phase_deg"], np.degrees(np.angle(_exact(W))), atol=1.0)
    assert ap["max_mag_err_db"] == pytest.approx(np.max(np.abs(ap["mag_err_db"])), rel=1e-9, abs=1e-12)
    assert ap["max_phase_err_deg"] == pytest.approx(np.max(np.abs(ap["phase_err_deg"])), rel=1e-9, abs=1e-12)
    doc = json.loads(json.dumps(b.as_dict()))
    assert KEYS <= set(doc["approximations"]["oustaloup"])
    assert doc["approximations"]["oustaloup"]["band"] == [1e-3, 1e3]


def test_margins_json_units():
    d = stability_margins("1/(s^1.5+s)").as_dict()
    assert d["units"] == {"frequencies": "rad/s", "delay_margin": "s", "phase": "deg"}


def test_routh_auxiliary_polynomial_in_json():
    # s^3 + s^2 + s + 1 = (s + 1)(s^2 + 1): the s^1 row vanishes, auxiliary s^2 + 1 (roots +-j)
    d = routh_table([1, 1, 1, 1]).as_dict()
    s = sp.Symbol("s")
    (aux,) = d["auxiliary"]
    assert sp.simplify(sp.sympify(aux, locals={"s": s}) - (s**2 + 1)) == 0
    # s^6 + 2s^5 + 8s^4 + 12s^3 + 20s^2 + 16s + 16: auxiliary 2s^4 + 12s^2 + 16 = 2(s^2+2)(s^2+4)
    (aux,) = routh_table([1, 2, 8, 12, 20, 16, 16]).as_dict()["auxiliary"]
    assert sp.expand(sp.sympify(aux, locals={"s": s}) - 2 * (s**2 + 2) * (s**2 + 4)) == 0


def test_nyquist_plot_draws_into_the_given_axes():
    from matplotlib.figure import Figure

    fig = Figure()
    ax = fig.subplots()
    out = nyquist_response("1/(s^0.5+1)", points=50).plot(ax=ax)
    assert out is fig
    assert len(ax.lines) >= 3  # w > 0, w < 0, the -1 marker

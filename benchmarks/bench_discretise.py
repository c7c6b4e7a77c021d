"""Discretisation of FO controllers: cost and error against the exact response, and python-control's route.

* ours: :func:`foanalysis.approx.discretise.discretisation` (``oustaloup-bilinear``: each zero and
  pole of the Oustaloup filter mapped on its own, second-order sections; ``tustin-cfe``: the CFE of
  Tustin's generating function);
* baseline: ``control.sample_system`` (Tustin) of ``foanalysis.oustaloup(...)``'s multiplied-out
  transfer function, the route a python-control user takes;
* error: the largest gain error in dB against the exact ``G(j w)`` on 200 frequencies a decade inside
  the band (the band's edges carry the continuous filter's own error).

:func:`precision_rows` (issue 25, the precision check): the 21-pole ``oustaloup-bilinear`` realisation
of ``s^0.5`` (order 10, band 0.01..100 rad/s, dt = 0.01 s) run in float32 for 10^5 samples of a unit
step, against the same filter in float64 (``sosfilt``): as split sections (real poles in first-order
rows), as zpk2sos's paired sections, and as the multiplied-out z^-1 polynomial (``lfilter`` in float32).
"""
from _timing import make_row, side_by_side

__all__ = ["run", "precision_rows"]

CASES = (("s^0.5", 1e-3, (0.1, 1e3)), ("1.2 + 0.8s^-0.9 + 0.3s^0.7", 1e-3, (1e-2, 1e2)))


def _inner_error_db(response, G, band):
    import numpy as np

    w = np.logspace(np.log10(band[0]) + 1, np.log10(band[1]) - 1, 200)
    return float(np.max(np.abs(20 * np.log10(np.abs(response(w) / G.freqresp(w))))))


def run(quick=False):
    import warnings

    import control
    import numpy as np

    import foanalysis as fa
    from foanalysis.approx.discretise import discretisation

    warnings.simplefilter("ignore")
    rows = []
    for text, dt, band in CASES:
        G = fa.fotf(text)
        power = text.startswith("s^")  # a bare power s^a: python-control's route exists (fa.oustaloup)
        kw = {} if power else {"rolloff": 10 * band[1]}  # an FOPID: real poles a decade above the band
        med, res = side_by_side({
            "bilinear": lambda: discretisation(G, dt, "oustaloup-bilinear", order=5, band=band, **kw),
            "tustin": lambda: discretisation(G, dt, "tustin-cfe", order=5, band=band, **kw),
        }, repeats=3 if quick else 10)
        for name in ("bilinear", "tustin"):
            d = res[name]
            rows.append(make_row(f"discretise {text}, dt = {dt:g}, order 5", 5, f"discretisation(..., {d.method!r})",
                                 "-", med[name], None, _inner_error_db(d.response, G, band), None,
                                 "max gain error (dB) a decade inside the band",
                                 note="" if power else "target: an FOPID at order 5 in under 10 ms"))
        if power:
            tf = fa.oustaloup(float(text.split("^")[1]), band=band, order=5)
            sd = control.sample_system(tf, dt, method="tustin")

            def peer(w, sd=sd):
                return np.asarray(sd(np.exp(1j * w * dt)))

            rows.append(make_row(f"control.sample_system of the Oustaloup TF, {text}", 5, "-",
                                 "sample_system(oustaloup(...), 'tustin')", None, None, None,
                                 _inner_error_db(peer, G, band), "max gain error (dB) a decade inside the band"))
    return rows + precision_rows(quick)


def precision_rows(quick=False, n_steps=100_000):
    """float32 against float64 over ``n_steps`` samples: split and paired sections, and the polynomial."""
    import dataclasses
    import warnings

    import numpy as np
    from scipy.signal import lfilter, sos2tf, sosfilt

    from foanalysis.approx.discretise import discretisation

    warnings.simplefilter("ignore")
    d = discretisation("s^0.5", 0.01, "oustaloup-bilinear", order=10, band=(0.01, 100.0))
    split = dataclasses.replace(d, sections="split")
    x = np.ones(n_steps)
    ref = sosfilt(d.sos, x)
    peak = float(np.max(np.abs(ref)))
    b, a = sos2tf(d.sos)
    x32 = x.astype(np.float32)
    runs = {"split": lambda: sosfilt(split.sos.astype(np.float32), x32),
            "paired": lambda: sosfilt(d.sos.astype(np.float32), x32),
            "polynomial": lambda: lfilter(b.astype(np.float32), a.astype(np.float32), x32)}
    with np.errstate(all="ignore"):
        med, res = side_by_side(runs, repeats=3 if quick else 7)

    def err(y):
        y = np.asarray(y, dtype=float)
        return float(np.max(np.abs(y - ref))) if np.all(np.isfinite(y)) else float("inf")

    job = f"float32 of the {d.poles.size}-pole s^0.5 filter, 10^{int(np.log10(n_steps))} steps of a step (peak {peak:.3g})"
    note = "target: sections within 1e-4 of float64 where the polynomial fails"
    return [make_row(job, n_steps, "split sections (sosfilt float32)", "z^-1 polynomial (lfilter float32)",
                     med["split"], med["polynomial"], err(res["split"]), err(res["polynomial"]),
                     "max |y32 - y64|", note=note),
            make_row(job, n_steps, "paired sections (zpk2sos, sosfilt float32)", "z^-1 polynomial (lfilter float32)",
                     med["paired"], med["polynomial"], err(res["paired"]), err(res["polynomial"]),
                     "max |y32 - y64|", note=note)]


if __name__ == "__main__":
    import json

    print(json.dumps(run(quick=True), indent=1))

"""impedance.py and frequency.py against closed forms, limits, and eq. 8 term by term."""
import math

import mpmath as mp
import numpy as np
import pytest

from foanalysis.errors import ParameterError
from foanalysis.paper.comparison import compare_bode, frequency_grid
from foanalysis.paper.impedance import (
    approximate_admittance,
    beta_mapped_admittance,
    effective_damping,
    effective_mass,
    eq10_admittance,
    fo_admittance,
    fo_admittance_response,
    fo_impedance,
    io_admittance,
    paper_effective_damping,
    paper_effective_mass,
)
from foanalysis.paper.params import ImpedanceParams
from foanalysis.approx.oustaloup import zpk_response

W = np.logspace(-2, 4, 61)


@pytest.mark.parametrize("alpha,rho", [(1.3, 0.0), (1.7, 2.5), (0.6, 1.0)])
def test_impedance_against_mpmath(alpha, rho):
    p = ImpedanceParams(m_d=1.5, b_d=44.0, alpha=alpha, rho=rho)
    for w in (0.01, 3.0, 700.0):
        s = mp.mpc(0, w)
        exact = complex(p.m_d * mp.power(s, alpha) + p.b_d * (s + rho))
        assert fo_impedance([w], p)[0] == pytest.approx(exact, rel=1e-13)


def test_eq8_expansion_holds_term_by_term():
    # Eq. 8: Z = m w^a cos(a pi/2) + b (jw + rho) + j m w^a sin(a pi/2): the printed expansion is right.
    p = ImpedanceParams(alpha=1.3, rho=0.7)
    printed = (p.m_d * W**p.alpha * math.cos(p.alpha * math.pi / 2) + p.b_d * (1j * W + p.rho)
               + 1j * p.m_d * W**p.alpha * math.sin(p.alpha * math.pi / 2))
    np.testing.assert_allclose(fo_impedance(W, p), printed, rtol=1e-13)
    # ... and the paper's "effective mass + effective damping" split adds up to it too.
    np.testing.assert_allclose(1j * paper_effective_mass(W, p) + paper_effective_damping(W, p), printed, rtol=1e-13)


@pytest.mark.parametrize("alpha", [1.1, 1.3, 1.7, 1.95])
def test_effective_mass_and_damping_reconstruct_Z(alpha):
    # Position-to-force impedance: Re Z = -m_eff w^2 + b rho, Im Z = b_eff w.
    p = ImpedanceParams(alpha=alpha, rho=0.4)
    Z = fo_impedance(W, p)
    np.testing.assert_allclose(Z.real, -effective_mass(W, p) * W**2 + p.b_d * p.rho, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(Z.imag, effective_damping(W, p) * W, rtol=1e-12)


def test_effective_mass_damping_limits():
    p2, p1 = ImpedanceParams(alpha=2.0, m_d=1.7), ImpedanceParams(alpha=1.0, m_d=1.7)
    np.testing.assert_allclose(effective_mass(W, p2), 1.7, rtol=1e-12)
    np.testing.assert_allclose(effective_damping(W, p2), 44.0, rtol=1e-12)
    np.testing.assert_allclose(effective_mass(W, p1), 0.0, atol=1e-12)
    np.testing.assert_allclose(effective_damping(W, p1), 44.0 + 1.7, rtol=1e-12)
    # The paper's "effective mass" has units of N/m (stiffness), not kg: at alpha = 2 it is 0.
    np.testing.assert_allclose(paper_effective_mass(W, p2), 0.0, atol=1e-9 * W.max() ** 2)


@pytest.mark.parametrize("order,alpha", [(2, 2.0), (1, 1.0)])
def test_alpha_limits_recover_integer_order(order, alpha):
    p = ImpedanceParams(alpha=alpha, rho=1.2)
    io = io_admittance(ImpedanceParams(alpha=1.3, rho=1.2, k_d=0.0), order=2)  # eq. 5: no elastic term
    if order == 1:
        expected = 1.0 / ((p.m_d + p.b_d) * 1j * W + p.b_d * p.rho)
    else:
        expected = io(1j * W)
    np.testing.assert_allclose(fo_admittance(W, p), expected, rtol=1e-12)
    # continuity: alpha -> limit
    near = ImpedanceParams(alpha=alpha - 1e-7 if alpha == 2.0 else alpha + 1e-7, rho=1.2)
    np.testing.assert_allclose(fo_admittance(W, near), expected, rtol=1e-4)


def test_eq9_beta_limits():
    s = 1j * W
    hi = beta_mapped_admittance(ImpedanceParams(alpha=2 - 1e-9))(s)
    lo = beta_mapped_admittance(ImpedanceParams(alpha=1 + 1e-9))(s)
    np.testing.assert_allclose(hi, 1 / (s**2 + 44 * s), rtol=1e-6)   # beta -> 1: IO-AIC
    np.testing.assert_allclose(lo, 1 / (44 * s), rtol=1e-6)          # beta -> 0: pure damper


def test_eq9_and_eq10_closed_forms():
    p = ImpedanceParams(alpha=1.3, rho=0.5)
    s = 1j * W
    beta = 0.3
    eq9 = beta / (s**2 + 44 * (s + 0.5)) + (1 - beta) / (44 * (s + 0.5))
    eq10 = 1 / ((1 / beta) * s**2 + 44 / (beta * (1 - beta)) * (s + 0.5))
    np.testing.assert_allclose(beta_mapped_admittance(p)(s), eq9, rtol=1e-10)
    np.testing.assert_allclose(eq10_admittance(p)(s), eq10, rtol=1e-10)
    # eq. 10 is not the time-domain form of eq. 9: at low frequency they differ by beta(1-beta).
    assert abs(eq10[0] / eq9[0]) == pytest.approx(beta * (1 - beta), rel=1e-2)


@pytest.mark.parametrize("method", ["oustaloup", "refined_oustaloup"])
@pytest.mark.parametrize("alpha,rho,N", [(1.3, 0.0, 5), (1.3, 2.0, 20), (1.9, 0.0, 20), (0.6, 1.5, 8)])
def test_approximate_admittance_zpk_matches_substitution(method, alpha, rho, N):
    p = ImpedanceParams(alpha=alpha, rho=rho)
    A = approximate_admittance(p, method, (1e-2, 1e3), N)
    direct = A.response(W)
    np.testing.assert_allclose(A.tf(1j * W), direct, rtol=1e-6)
    # The admittance of the published filter (mpmath, from the formula) at every frequency, not
    # only in band and not within a dB tolerance.
    np.testing.assert_allclose(direct, _mp_admittance_response(alpha, method, 1e-2, 1e3, N, rho, W), rtol=1e-9)


def test_frd_is_named_and_consistent():
    Y = fo_admittance_response(W)
    assert Y.name == "Y_fo"
    np.testing.assert_allclose(Y.complex.ravel(), fo_admittance(W), rtol=1e-14)


def test_compare_bode_errors_and_grid_order():
    omega = np.array([100.0, 1.0, 10.0])
    comp = compare_bode(ImpedanceParams(alpha=1.5), omega)
    assert comp.omega.tolist() == [100.0, 1.0, 10.0]
    assert set(comp.models) == {"exact", "oustaloup", "refined_oustaloup", "beta_mapped", "eq10"}
    exact = fo_admittance(omega, ImpedanceParams(alpha=1.5))
    b9 = beta_mapped_admittance(ImpedanceParams(alpha=1.5))(1j * omega)
    err = 20 * np.log10(np.abs(b9 / exact))
    assert comp.max_error()["beta_mapped"]["mag_db"] == pytest.approx(np.max(np.abs(err)), rel=1e-9)
    assert comp.rms_error()["beta_mapped"]["mag_db"] == pytest.approx(np.sqrt(np.mean(err**2)), rel=1e-9)
    np.testing.assert_allclose(comp.models["exact"].mag_db, 20 * np.log10(np.abs(exact)))


def test_compare_bode_below_one_leaves_out_beta_models():
    comp = compare_bode(ImpedanceParams(alpha=0.7), frequency_grid(1e-1, 1e2, 20))
    assert "beta_mapped" not in comp.models and comp.notes


def test_within_tolerance_range():
    comp = compare_bode(ImpedanceParams(alpha=1.3), frequency_grid(1e-3, 1e5, 400), band=(1e-2, 1e3), order=5)
    lo, hi = comp.within_tolerance()["oustaloup"]
    assert lo <= 1e-1 and 1e2 <= hi <= 1e5


def test_compare_bode_plot_method_draws_the_comparison():
    comp = compare_bode(ImpedanceParams(alpha=1.5), frequency_grid(1e-1, 1e2, 30))
    fig = comp.plot(models=("exact", "beta_mapped"))  # BodeComparison.plot -> plot_bode_comparison
    curves = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    exact = [ln for lab, ln in curves.items() if "exact" in lab][0]
    np.testing.assert_allclose(exact.get_ydata(), 20 * np.log10(np.abs(fo_admittance(comp.omega, comp.params))))


def test_error_atlas_against_closed_forms_and_the_published_filters():
    from foanalysis.paper.comparison import ErrorAtlas, error_atlas

    alphas, orders, eb = [1.3, 1.6], [3], (1e-1, 1e2)
    atlas = error_atlas(alphas, orders, band=(1e-2, 1e3), error_band=eb, points=15)
    assert isinstance(atlas, ErrorAtlas) and atlas.alpha == alphas and atlas.order == orders
    w = np.logspace(-1, 2, 15)
    for j, a in enumerate(alphas):
        be, s = a - 1, 1j * w
        exact = 1 / (s ** a + 44.0 * s)  # m_d = 1, b_d = 44, rho = 0
        eq9 = be / (s**2 + 44.0 * s) + (1 - be) / (44.0 * s)
        assert atlas.models["beta_mapped"]["mag_db"][0][j] == pytest.approx(
            np.max(np.abs(20 * np.log10(np.abs(eq9 / exact)))), rel=1e-9)
        assert atlas.models["beta_mapped"]["phase_deg"][0][j] == pytest.approx(
            np.max(np.abs(np.degrees(np.angle(eq9 / exact)))), rel=1e-9)
        for method in ("oustaloup", "refined_oustaloup"):
            ratio = _mp_admittance_response(a, method, 1e-2, 1e3, 3, 0.0, w) / exact
            assert atlas.models[method]["mag_db"][0][j] == pytest.approx(
                np.max(np.abs(20 * np.log10(np.abs(ratio)))), rel=1e-6, abs=1e-9)
    # the old dict access still works, with a DeprecationWarning; as_dict() is the old dict
    with pytest.warns(DeprecationWarning, match=r"ErrorAtlas is a result object.*use result.models"):
        assert atlas["models"] is atlas.models
    assert list(atlas.as_dict()) == ["alpha", "order", "band", "error_band", "models"]
    # .plot() delegates to plotting.bode.plot_error_atlas: one magnitude and one phase map per model
    fig = atlas.plot()
    titles = [ax.get_title() for ax in fig.axes if ax.get_title()]
    assert titles == [f"{n}: {q}" for q in ("magnitude (dB)", "phase (deg)")
                      for n in ("oustaloup", "refined_oustaloup", "beta_mapped")]
    mesh = fig.axes[0].collections[0]
    np.testing.assert_allclose(np.asarray(mesh.get_array()).ravel(),
                               np.log10(np.asarray(atlas.models["oustaloup"]["mag_db"])).ravel())


@pytest.mark.parametrize("alpha,rho", [(1.3, 0.0), (1.3, 0.7), (1.8, -2.5), (2.0, 1.5)])
def test_effective_stiffness_is_the_constant_of_re_z(alpha, rho):
    # oracle: Re Z(jw) with the principal-branch power written out, Z = m_d (jw)^a + b_d (jw + rho); eq. 8 reads
    # it as -m_eff w^2 + k_eff, so k_eff = Re Z + m_eff w^2 at every w
    from foanalysis.paper.impedance import effective_stiffness

    p = ImpedanceParams(m_d=1.4, b_d=30.0, alpha=alpha, rho=rho)
    w = np.array([[0.05, 1.0], [7.0, 300.0]])
    re_z = (1.4 * w**alpha * np.exp(1j * alpha * np.pi / 2) + 30.0 * (1j * w + rho)).real
    k = effective_stiffness(w, p)
    assert k.shape == w.shape
    np.testing.assert_allclose(k, re_z + effective_mass(w, p) * w**2, rtol=1e-12, atol=1e-9 * np.abs(re_z).max())
    np.testing.assert_array_equal(k, 30.0 * rho)


@pytest.mark.parametrize("bad", [[0.0, 1.0], [-1.0], [np.nan], ["x"]])
def test_effective_stiffness_validates_omega(bad):
    from foanalysis.paper.impedance import effective_stiffness

    with pytest.raises(ParameterError, match="omega"):
        effective_stiffness(bad)


@pytest.mark.parametrize("kw,match", [
    (dict(band=(10, 1)), "wb < wh"),
    (dict(order=0), "order"),
    (dict(omega=[1.0, np.nan]), "omega"),
    (dict(omega=[-1.0]), "omega"),
])
def test_compare_bode_bad_input(kw, match):
    with pytest.raises(ParameterError, match=match):
        compare_bode(**kw)


@pytest.mark.parametrize("kw", [
    dict(rho=1e300),  # numpy: LinAlgError "Array must not contain infs or NaNs"
    dict(m_d=1e-300),  # math.exp: OverflowError
    dict(m_d=1e-300, b_d=1e-300),  # python-control: ValueError "has a zero denominator"
    dict(m_d=1e300, b_d=1e30),  # every coefficient underflows to 0
])
def test_compare_bode_overflow_is_said_in_one_message(kw):
    with pytest.raises(ParameterError, match="overflow double precision") as info:
        compare_bode(ImpedanceParams(**kw), frequency_grid(1e-1, 1e2, 20))
    assert f"{next(iter(kw.values())):g}" in str(info.value)


@pytest.mark.parametrize("exc", [ValueError("operands could not be broadcast together"),
                                 np.linalg.LinAlgError("Singular matrix"), IndexError("index 0 is out of bounds")])
def test_compare_bode_does_not_dress_a_bug_as_overflow(monkeypatch, exc):
    import foanalysis.paper.impedance as imp

    def broken(*args, **kwargs):
        raise exc

    monkeypatch.setattr(imp, "approximate_admittance", broken)
    with pytest.raises(type(exc), match=str(exc)) as info:
        compare_bode(ImpedanceParams(), frequency_grid(1e-1, 1e2, 20))
    assert not isinstance(info.value, ParameterError)


def test_alpha_out_of_range_for_bode_and_beta_models():
    with pytest.raises(ParameterError, match=r"alpha must be in \(0, 2\]"):
        ImpedanceParams(alpha=2.4)
    with pytest.raises(ParameterError, match=r"alpha must be in \(1, 2\)"):
        beta_mapped_admittance(ImpedanceParams(alpha=0.8))


def _mp_poly_mul(a, b):
    """Product of two coefficient lists (highest power first)."""
    out = [mp.mpf(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def _mp_poly_add(a, b):
    n = max(len(a), len(b))
    return [x + y for x, y in zip([mp.mpf(0)] * (n - len(a)) + a, [mp.mpf(0)] * (n - len(b)) + b)]


def _published_filter(alpha, method, wb, wh, N, b=10, d=9):
    """Numerator and denominator coefficients of the published approximation of ``s^alpha``.

    Oustaloup (1991/2000): ``s^g ~ wh^g prod_{k=-N}^{N} (s + w'_k)/(s + w_k)``, ``w'_k = wb (wh/wb)^
    ((k + N + (1 - g)/2)/(2N + 1))``, ``w_k = wb (wh/wb)^((k + N + (1 + g)/2)/(2N + 1))``; refined
    (Xue, Zhao and Chen 2006): the same product times ``(d wh/b)^g (d s^2 + b wh s)/(d (1 - g) s^2 +
    b wh s + d g)`` with the ``wh^g`` left out.  The integer part ``floor(alpha)`` is ``s^n`` exactly.
    Written from the papers' formulas at the working precision (not the package's filter).
    """
    n = math.floor(alpha)
    g = mp.mpf(alpha) - n
    wb, wh = mp.mpf(wb), mp.mpf(wh)
    num, den = [mp.mpf(1)], [mp.mpf(1)]
    for k in range(-N, N + 1):
        num = _mp_poly_mul(num, [mp.mpf(1), wb * (wh / wb) ** ((k + N + (1 - g) / 2) / (2 * N + 1))])
        den = _mp_poly_mul(den, [mp.mpf(1), wb * (wh / wb) ** ((k + N + (1 + g) / 2) / (2 * N + 1))])
    if method == "oustaloup":
        num = [wh ** g * c for c in num]
    else:
        num = _mp_poly_mul([(d * wh / b) ** g * c for c in num], [mp.mpf(d), b * wh, mp.mpf(0)])
        den = _mp_poly_mul(den, [d * (1 - g), b * wh, d * g])
    return num + [mp.mpf(0)] * n, den


def _mp_admittance(alpha, method, wb, wh, N, rho=0.0, dps=50):
    """``Y ~ 1/(m_d G(s) + b_d (s + rho))`` with the published filter ``G = num/den``: ``(den, D)``
    with ``D = m_d num + b_d (s + rho) den`` (its roots are the poles), at ``dps`` digits."""
    p = ImpedanceParams(alpha=alpha, rho=rho)
    with mp.workdps(dps):
        num, den = _published_filter(alpha, method, wb, wh, N)
        D = _mp_poly_add([mp.mpf(p.m_d) * c for c in num], _mp_poly_mul([mp.mpf(p.b_d), mp.mpf(p.b_d) * rho], den))
    return den, D


def _mp_admittance_response(alpha, method, wb, wh, N, rho, omega, dps=30):
    with mp.workdps(dps):
        den, D = _mp_admittance(alpha, method, wb, wh, N, rho, dps)
        return np.array([complex(mp.polyval(den, 1j * mp.mpf(w)) / mp.polyval(D, 1j * mp.mpf(w))) for w in omega])


def _mp_admittance_poles(alpha, method, wb, wh, N, rho=0.0, dps=50, start=None):
    """Roots of ``m_d num + b_d (s + rho) den`` at high precision (independent oracle).

    Newton's iteration on the published polynomial at ``dps`` digits from each point of ``start``
    (the poles under test); it is an oracle because of what is checked after it, not because of
    where it starts: every iterate must converge (its last step below 1e-30 of its size) and the
    limits must be as many as the degree and pairwise distinct, so they are all the roots, whatever
    the starting points were.  (``mp.polyroots`` gives the same roots ten times slower.)
    """
    with mp.workdps(dps):
        _, D = _mp_admittance(alpha, method, wb, wh, N, rho, dps)
        while D[0] == 0:
            D = D[1:]
        assert len(start) == len(D) - 1, "one starting point per root"
        roots = []
        for r0 in start:
            r = mp.mpc(complex(r0))
            for _ in range(60):
                val, der = mp.polyval(D, r, derivative=True)
                step = val / der
                r -= step
                if abs(step) <= mp.mpf(10) ** -30 * abs(r):  # (a root at 0: step 0)
                    break
            else:
                raise AssertionError(f"Newton from {r0} did not converge")
            roots.append(r)
        for i, a in enumerate(roots):
            for b in roots[:i]:
                assert abs(a - b) > 1e-6 * max(abs(a), abs(b)), "two starts reached the same root"
    return np.sort_complex(np.array([complex(r) for r in roots]))


@pytest.mark.parametrize("alpha,method,wb,wh,N,rho", [
    (0.7, "refined_oustaloup", 1e-4, 1e4, 20, 0.0),
    (0.6, "refined_oustaloup", 1e-2, 1e3, 10, 0.0),
    (1.3, "oustaloup", 1e-4, 1e4, 20, 0.0),
    (1.3, "refined_oustaloup", 1e-4, 1e4, 20, 2.0),
])
def test_approximate_admittance_poles_against_mpmath_roots(alpha, method, wb, wh, N, rho):
    A = approximate_admittance(ImpedanceParams(alpha=alpha, rho=rho), method, (wb, wh), N)
    ref = _mp_admittance_poles(alpha, method, wb, wh, N, rho, start=A.poles)
    assert A.poles.size == ref.size
    assert np.all(A.poles.real <= 0.0)  # the admittance of a passive FO impedance has no RHP pole
    np.testing.assert_allclose(A.poles, ref, rtol=1e-9, atol=1e-12 * wb)
    w = np.logspace(np.log10(wb), np.log10(wh), 200)
    np.testing.assert_allclose(zpk_response(A.zeros, A.poles, A.gain, w), A.response(w), rtol=1e-8)

"""Numeric sigma bounds against the sympy derivation, batched eigenvalues and mpmath roots."""
from fractions import Fraction

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

from foanalysis.paper.bounds import (
    exact_s_root_shift,
    sigma_bound_derived,
    sigma_bound_eq19_as_printed,
    sigma_bound_integral_law,
    sigma_bound_laurent,
    sigma_bound_printed,
)
from foanalysis.paper.derivation.chain import (
    DERIVED_BOUND,
    S_LAURENT,
    S_PAPER,
    characteristic,
    printed_eq17,
    printed_eq20,
)
from foanalysis.paper.derivation.model import SYM
from foanalysis.errors import ParameterError

beta, T, m_d, b_d, k_e, sigma, s = (SYM[k] for k in ("beta", "T", "m_d", "b_d", "k_e", "sigma", "s"))
DEF = dict(beta=0.3, dt=0.004, m_d=1.0, b_d=44.0)


def test_default_values_against_exact_fractions():
    bt, Tt, md, bd = Fraction(3, 10), Fraction(4, 1000), Fraction(1), Fraction(44)
    assert sigma_bound_printed(**DEF) == pytest.approx(float(bd * Tt * bt * (1 - bt) / ((1 - bt) * md + bd * Tt)), rel=1e-14)
    assert sigma_bound_derived(**DEF) == pytest.approx(float(bd * Tt / ((1 - bt) * md + bd * Tt)), rel=1e-14)
    assert sigma_bound_laurent(**DEF) == pytest.approx(float(bd * Tt / ((1 - bt) * md + bd * Tt / 2)), rel=1e-14)
    assert sigma_bound_integral_law(**DEF) == pytest.approx(float(bd * Tt / ((1 - bt) * md)), rel=1e-14)
    assert round(sigma_bound_printed(**DEF), 4) == 0.0422 and round(sigma_bound_derived(**DEF), 4) == 0.2009
    # the paper's own range 0..0.05 is outside the printed bound, inside the derived one
    assert sigma_bound_printed(**DEF) < 0.05 < sigma_bound_derived(**DEF)


def _grid(n=64, seed=3):
    rng = np.random.default_rng(seed)
    return dict(beta=rng.uniform(0.05, 0.95, n), dt=rng.uniform(1e-4, 1e-2, n), m_d=rng.uniform(0.2, 5, n),
                b_d=rng.uniform(5, 200, n)), rng.uniform(500, 50000, n)


@pytest.mark.parametrize("func, expr", [
    (sigma_bound_printed, printed_eq20()),
    (sigma_bound_derived, DERIVED_BOUND),
    (sigma_bound_laurent, b_d * T / ((1 - beta) * m_d + b_d * T / 2)),
    (sigma_bound_integral_law, b_d * T / ((1 - beta) * m_d)),
])
def test_closed_forms_match_sympy_formulas(func, expr):
    g, _ = _grid()
    ref = sp.lambdify((beta, T, m_d, b_d), expr, "numpy")(g["beta"], g["dt"], g["m_d"], g["b_d"])
    np.testing.assert_allclose(func(**g), ref, rtol=1e-13)


def _max_real_part(poly, values):
    """Largest root real part of a cubic in s, batched through companion-matrix eigenvalues."""
    coeffs = [sp.lambdify((sigma, beta, T, m_d, b_d, k_e), sp.expand(poly).coeff(s, k), "numpy") for k in (3, 2, 1, 0)]
    c = np.stack([np.broadcast_to(np.asarray(f(*values), float), values[0].shape) for f in coeffs], axis=-1)
    comp = np.zeros(c.shape[:-1] + (3, 3))
    comp[..., 0, :] = -c[..., 1:] / c[..., :1]
    comp[..., 1, 0] = comp[..., 2, 1] = 1.0
    return np.linalg.eigvals(comp).real.max(axis=-1)


@pytest.mark.parametrize("func, poly", [
    (sigma_bound_printed, printed_eq17()),
    (sigma_bound_derived, characteristic(S_PAPER)),
    (sigma_bound_laurent, characteristic(S_LAURENT)),
    (sigma_bound_integral_law, characteristic(1 / (T * s))),
])
def test_bound_separates_stable_from_unstable_roots(func, poly):
    g, kes = _grid()
    bound = func(**g)
    for factor, stable in ((1 - 1e-6, True), (1 + 1e-6, False)):
        vals = (bound * factor, g["beta"], g["dt"], g["m_d"], g["b_d"], kes)
        maxre = _max_real_part(poly, vals)
        assert np.all(maxre < 0) if stable else np.all(maxre > 0)


def test_bounds_do_not_depend_on_k_e_but_eq19_literal_does():
    for kv in (7200.0, 8000.0, 8800.0):
        poly = characteristic(S_PAPER).subs({beta: 0.3, T: 0.004, m_d: 1, b_d: 44, k_e: kv})
        for factor, sign in ((0.999, -1), (1.001, 1)):
            r = np.roots([float(poly.subs(sigma, 0.2009132420091324 * factor).coeff(s, k)) for k in (3, 2, 1, 0)])
            assert np.sign(r.real.max()) == sign
    vals = sigma_bound_eq19_as_printed(k_e=np.array([7200.0, 8000.0, 8800.0]), **DEF)
    assert np.all(np.diff(vals) < 0)
    # literal eq. 19 condition 1 is exactly zero at its bound
    bt, Tt, md, bd, ke = 0.3, 0.004, 1.0, 44.0, 8000.0
    sg = vals[1]
    cond1 = (bd * Tt ** 2 * (bt * (1 - bt) - sg) - (1 - bt) * md * Tt * sg * ke) / (bd * Tt)
    assert abs(cond1) < 1e-15


@pytest.mark.parametrize("sig", [1e-3, 1e-2, 5e-2])
@pytest.mark.parametrize("k", [1, 3])
def test_exact_s_root_shift_matches_mpmath_root(sig, k):
    bt, Tt, md, bd, ke = 0.3, 0.004, 1.0, 44.0, 8000.0
    K = bt * (1 - bt) * ke
    f = lambda z: ((1 - bt) * md * z ** 2 + bd * z + K) * (mp.exp(Tt * z) - 1) + sig * K
    root = mp.findroot(f, 2j * mp.pi * k / Tt + 1e-4)
    shift = exact_s_root_shift(sig, bt, Tt, md, bd, ke, k=k)
    assert float(mp.re(root)) > 0 and shift > 0
    assert shift == pytest.approx(float(mp.re(root)), rel=5e-3)


@pytest.mark.parametrize("kwargs, match", [
    (dict(beta=1.2, dt=0.004, m_d=1, b_d=44), r"beta must be in \(0, 1\)"),
    (dict(beta=0.0, dt=0.004, m_d=1, b_d=44), r"beta must be in \(0, 1\)"),
    (dict(beta=0.3, dt=-1, m_d=1, b_d=44), r"dt must be in \(0, inf\)"),
    (dict(beta=0.3, dt=0.004, m_d=float("nan"), b_d=44), r"m_d must be finite"),
    (dict(beta=0.3, dt=0.004, m_d=1, b_d="x"), r"b_d must be a real number"),
])
def test_bad_inputs(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        sigma_bound_derived(**kwargs)


def test_bad_inputs_of_root_shift():
    with pytest.raises(ParameterError, match=r"k must be an integer in \[1, inf\]"):
        exact_s_root_shift(0.01, 0.3, 0.004, 1, 44, 8000, k=0)
    with pytest.raises(ParameterError, match=r"sigma must be in \[0, inf\)"):
        exact_s_root_shift(-0.01, 0.3, 0.004, 1, 44, 8000)
    with pytest.raises(ParameterError, match=r"k_e must be in \(0, inf\)"):
        sigma_bound_eq19_as_printed(0.3, 0.004, 1, 44, 0)


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=200, deadline=None)
@given(st.floats(0.01, 0.99), st.floats(1e-4, 0.05), st.floats(0.05, 20), st.floats(0.5, 500))
def test_bound_ordering_laws(bt, Tt, md, bd):
    printed = sigma_bound_printed(bt, Tt, md, bd)
    derived = sigma_bound_derived(bt, Tt, md, bd)
    # printed eq. 20 = beta(1-beta) x derived (the factor eq. 17 drops), hence at most a quarter of it
    assert printed == pytest.approx(bt * (1 - bt) * derived, rel=1e-12)
    assert 0 < printed <= 0.25 * derived * (1 + 1e-12)
    # a smaller constant term of S (-1 paper, -1/2 Laurent, 0 integral law) leaves more room, always below 1 first
    assert derived < sigma_bound_laurent(bt, Tt, md, bd) < sigma_bound_integral_law(bt, Tt, md, bd)
    assert derived < 1

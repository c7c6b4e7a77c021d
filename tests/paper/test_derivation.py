"""The derivation chain eq. 1-20: each step as an exact identity, each erratum exhibited, the JSON/markdown."""
import json
import re
from fractions import Fraction

import mpmath as mp
import numpy as np
import pytest
import sympy as sp

from foanalysis.paper.derivation import derivation_markdown, derivation_result, derivation_steps
from foanalysis.paper.derivation.chain import (
    DERIVED_BOUND,
    DERIVED_EQ17,
    S_PAPER,
    characteristic,
    printed_eq17,
    printed_eq19,
    printed_eq20,
)
from foanalysis.paper.derivation.model import SYM
from foanalysis.paper.derivation.prelim import admittance_eq9, admittance_eq10

m_d, b_d, k_e, T, sigma, beta, s, rho, alpha = (SYM[k] for k in
                                                  ("m_d", "b_d", "k_e", "T", "sigma", "beta", "s", "rho", "alpha"))
zero = lambda e: sp.cancel(sp.together(sp.expand(e))) == 0


@pytest.fixture(scope="module")
def result():
    return derivation_result()


@pytest.fixture(scope="module")
def steps():
    return {st.equation: st for st in derivation_steps()}


# Our hand derivation (the lead's sheet, re-done): which printed equations hold.
EXPECTED_AGREES = {"1": True, "2": True, "3": True, "4": True, "5": True, "6": True, "7": False, "8": True, "9": True,
                   "10": False, "11": True, "12": True, "13": True, "14": True, "15": True, "16": False, "17": False,
                   "18": False, "19": False, "20": False}


def test_one_step_per_printed_equation_in_order(result):
    assert [st["equation"] for st in result["steps"]] == [str(i) for i in range(1, 21)]
    for st in result["steps"]:
        assert set(st) >= {"equation", "printed", "derived", "agrees", "note"}
        assert isinstance(st["agrees"], bool) and st["note"]


@pytest.mark.parametrize("eq, agrees", sorted(EXPECTED_AGREES.items(), key=lambda kv: int(kv[0])))
def test_verdicts(steps, eq, agrees):
    assert steps[eq].agrees is agrees


def test_eq2_recursion_gives_signed_binomials_symbolically_and_numerically():
    from foanalysis.time.weights import gl_weights

    c = sp.Integer(1)
    for i in range(1, 9):
        c = c * (1 - (alpha + 1) / i)
        assert zero(c - (-1) ** i * sp.expand_func(sp.binomial(alpha, i)))
    for a in (0.3, 1.3, 1.7, -0.5):
        w = gl_weights(a, 20)
        ref = [float((-1) ** i * mp.binomial(a, i)) for i in range(20)]
        np.testing.assert_allclose(w, ref, rtol=1e-12, atol=1e-15)


def test_eq4_steady_state_by_direct_algebra(steps):
    # independent: static equilibrium k_d e = f_d - f_e, f_e = k_e (x_r + e - x_e)
    x_r, x_e, f_d, e, f_e, kd = sp.symbols("x_r x_e f_d e f_e k_d", real=True)
    sol = sp.solve([kd * e - (f_d - f_e), f_e - k_e * (x_r + e - x_e)], [e, f_e], dict=True)[0]
    ess = sol[f_e] - f_d
    assert zero(ess - kd / (kd + k_e) * (k_e * (x_r - x_e) - f_d))
    assert zero(steps["4"].derived.subs(SYM["k_d"], kd) - ess)


def test_eq8_identity_numerically_on_principal_branch(steps):
    # the derivation's printed and derived eq. 8, and the package's Z(jw) and effective mass/damping,
    # against eq. 8 as printed and (jw)^alpha evaluated here by numpy (principal branch)
    from foanalysis.paper.impedance import effective_damping, effective_mass, fo_impedance
    from foanalysis.paper.params import ImpedanceParams

    rng = np.random.default_rng(0)
    w, md, bd, r = rng.uniform(0.1, 50, 30), 1.3, 44.0, 0.7
    omega = SYM["omega"]
    for a in rng.uniform(1, 2, 4):
        printed = md * w ** a * np.cos(a * np.pi / 2) + bd * (1j * w + r) + 1j * md * w ** a * np.sin(a * np.pi / 2)
        exact = md * (1j * w) ** a + bd * (1j * w + r)
        np.testing.assert_allclose(printed, exact, rtol=1e-12)
        pt = {m_d: md, b_d: bd, rho: r, alpha: a}
        for form in (steps["8"].printed, steps["8"].derived):
            f = sp.lambdify(omega, form.subs(pt), "numpy")
            np.testing.assert_allclose(f(w), exact, rtol=1e-12)
        p = ImpedanceParams(m_d=md, b_d=bd, alpha=a, rho=r)
        np.testing.assert_allclose(fo_impedance(w, p), exact, rtol=1e-12)
        # effective mass/damping: Z = -m_eff w^2 + j b_eff w + b_d rho
        m_eff = -md * w ** (a - 2) * np.cos(a * np.pi / 2)
        b_eff = bd + md * w ** (a - 1) * np.sin(a * np.pi / 2)
        np.testing.assert_allclose(effective_mass(w, p), m_eff, rtol=1e-12)
        np.testing.assert_allclose(effective_damping(w, p), b_eff, rtol=1e-12)
        np.testing.assert_allclose(-m_eff * w ** 2 + 1j * b_eff * w + bd * r, exact, rtol=1e-12)


def test_eq9_and_eq10_are_parallel_and_series_connections():
    Z1, Z2 = b_d * (s + rho), m_d * s ** 2 + b_d * (s + rho)
    assert zero(admittance_eq9() - (beta / Z2 + (1 - beta) / Z1))
    assert zero(1 / admittance_eq10() - (Z2 / beta + Z1 / (1 - beta)))
    pt = {m_d: 1, b_d: 44, rho: 0, beta: sp.Rational(3, 10), s: 2 * sp.I}
    assert sp.nsimplify(admittance_eq9().subs(pt)) != sp.nsimplify(admittance_eq10().subs(pt))
    assert zero(admittance_eq9().subs(beta, 1) - 1 / Z2)
    assert sp.limit(admittance_eq10(), beta, 1) == 0


def test_eq15_sign_convention_is_forced(steps):
    from foanalysis.paper.derivation.chain import _eq15_expr, c

    t = SYM["t"]
    # e_f = f_e - f_d (= -c) gives +k_e c as printed; e_f = f_d - f_e would give a negative stiffness
    assert sp.expand(_eq15_expr(3, e_f_sign=-1)).coeff(c(t)) == k_e
    assert sp.expand(_eq15_expr(3, e_f_sign=1)).coeff(c(t)) == -k_e
    assert steps["15"].agrees


def test_characteristic_polynomial_independent_rederivation():
    # M c'' + B c' + k_e c + sigma k_e sum c(t - nT): char. eq M s^2 + B s + k_e (1 + sigma S) = 0
    M, B = m_d / beta, b_d / (beta * (1 - beta))
    den = M * s ** 2 + B * s + k_e * (1 + sigma * (1 - T * s) / (T * s))
    ours = sp.expand(den * beta * (1 - beta) * T * s)
    assert zero(ours - DERIVED_EQ17) and zero(ours - characteristic(S_PAPER))


def test_eq16_erratum_exhibited(steps):
    st = steps["16"]
    assert not zero(st.printed - st.derived)
    assert zero((st.printed - st.derived).subs(sigma, 0))


def test_eq17_erratum_difference_exhibited():
    diff = printed_eq17() - DERIVED_EQ17
    assert zero(diff - k_e * sigma * (1 - T * s) * (1 - beta + beta ** 2))
    # the print is the polynomial of the gain sigma/b_d, i.e. sigma -> sigma beta(1-beta) in ours
    assert zero(printed_eq17() - DERIVED_EQ17.subs(sigma, sigma / (beta * (1 - beta))))


def test_eq19_first_condition_misplaces_k_e():
    a = beta * (1 - beta) - sigma
    correct = k_e * (b_d * T ** 2 * a - (1 - beta) * m_d * T * sigma) / (b_d * T)
    assert zero(printed_eq19()[0] - correct - T * a * (1 - k_e))


def test_eq20_printed_is_routh_of_printed_eq17_and_derived_is_ours():
    for poly, bound in ((printed_eq17(), printed_eq20()), (DERIVED_EQ17, DERIVED_BOUND)):
        a3, a2, a1, a0 = (poly.coeff(s, k) for k in (3, 2, 1, 0))
        s1 = sp.Poly(sp.expand(a2 * a1 - a3 * a0), sigma)  # numerator of the s^1 entry, linear in sigma
        assert s1.degree() == 1
        lin, const = s1.all_coeffs()
        assert zero(-const / lin - bound)
    assert zero(printed_eq20() / DERIVED_BOUND - beta * (1 - beta))


def test_exact_S_series_shows_paper_approximation_constant_is_wrong():
    # mpmath oracle 1/expm1(x), x = Ts, against the derivation's S_EXACT, its Laurent series and the
    # paper's S: S_exact - (1/x - 1/2 + x/12) = -x^3/720 + O(x^5); S_paper - S_exact -> -1/2
    from foanalysis.paper.derivation.chain import S_EXACT, laurent_S_exact

    lead = laurent_S_exact()
    for x in ("1e-2", "1e-3"):
        pt = {T: 1, s: sp.Rational(x)}
        q = sp.Rational(lead.subs(pt))  # exact rational value of the series at x
        with mp.workdps(40):
            exact = 1 / mp.expm1(mp.mpf(x))
            remainder = float((exact - mp.mpf(q.p) / q.q) / mp.mpf(x) ** 3)
        assert float(S_EXACT.subs(pt).evalf(30)) == pytest.approx(float(exact), rel=1e-12)
        assert remainder == pytest.approx(-1 / 720, rel=1e-2)
        assert float(S_PAPER.subs(pt)) - float(exact) == pytest.approx(-0.5, abs=1e-2)


def test_result_numbers_against_fractions(result):
    bt, Tt, md, bd = Fraction(3, 10), Fraction(4, 1000), Fraction(1), Fraction(44)
    sb = result["sigma_bound"]
    assert sb["printed_eq20"]["value"] == pytest.approx(float(bd * Tt * bt * (1 - bt) / ((1 - bt) * md + bd * Tt)))
    assert sb["derived"]["value"] == pytest.approx(float(bd * Tt / ((1 - bt) * md + bd * Tt)))
    assert sb["printed_eq20"]["paper_range_inside"] is False and sb["derived"]["paper_range_inside"] is True
    assert set(result["values_by_k_e"]) == {"7200", "8000", "8800"}
    for b in (sb["printed_eq20"], sb["derived"]):
        for kv, grid in b["grid_check_by_k_e"].items():
            assert 0 <= grid - b["values_by_k_e"][kv] <= 5e-5  # first failing point of a 5e-5 grid
    names = {v["name"]: v for v in result["variants"]}
    assert names["positive_feedback"]["value"] == 0.0 and names["exact_S"]["paper_range_inside"] is False
    assert names["eq7_gain"]["value"] == pytest.approx(sb["printed_eq20"]["value"], rel=1e-14)


def test_errata_list(result):
    eqs = {e["equation"] for e in result["errata"]}
    assert {"7", "10", "16", "17", "19", "20"} <= eqs
    for e in result["errata"]:
        assert e["printed"] and e["correct"] and e["evidence"]


def test_json_roundtrip_and_fresh_copies(result):
    text = json.dumps(result, allow_nan=False)
    assert json.loads(text)["routh_table"][2][1] == "0"
    again = derivation_result()
    again["steps"].clear()
    assert len(derivation_result()["steps"]) == 20


def test_routh_table_in_result_is_sympy_readable(result):
    rows = [[sp.sympify(c, locals={str(v): v for v in SYM.values()}) for c in row] for row in result["routh_table"]]
    a2, a1, a0 = DERIVED_EQ17.coeff(s, 2), DERIVED_EQ17.coeff(s, 1), DERIVED_EQ17.coeff(s, 0)
    assert zero(rows[2][0] - (a2 * a1 - DERIVED_EQ17.coeff(s, 3) * a0) / a2)


def test_markdown_renders_in_mathtext():
    from matplotlib.mathtext import MathTextParser

    md = derivation_markdown()
    assert "\\begin{matrix}" not in md and "| $s^{1}$ |" in md
    parser = MathTextParser("agg")
    segments = re.findall(r"\$([^$]+)\$", md)
    assert len(segments) > 30
    for seg in sorted(set(segments)):
        parser.parse(f"${seg}$")


def test_cli_json_markdown_and_bad_flags(capsys):
    from foanalysis.cli import main

    assert main(["derive", "--json"]) == 0
    out, err = capsys.readouterr()
    doc = json.loads(out)  # stdout is exactly one JSON document
    assert err == ""
    assert doc["sigma_bound"]["derived"]["formula"] == "b_d*T/((1 - beta)*m_d + b_d*T)"
    assert main(["derive", "--markdown"]) == 0
    out, _ = capsys.readouterr()
    assert out.startswith("# Derivation")
    with pytest.raises(SystemExit) as exc:
        main(["derive", "--json", "--markdown"])
    assert exc.value.code == 2
    assert "not allowed with" in capsys.readouterr().err


def test_derivation_step_rejects_unknown_equation():
    from foanalysis.paper.derivation import derivation_step
    from foanalysis.errors import ParameterError

    with pytest.raises(ParameterError, match=r"equation must be one of 1..20, got '21'"):
        derivation_step("21")


def test_eq12_to_eq15_hold_for_concrete_signals():
    """Independent numeric oracle: pick signals, define e_f by eq. 10 (with ê) and rho by eq. 11, then
    the printed eq. 12-15 (re-entered here) must vanish at any time instant."""
    t = sp.Symbol("t")
    md, bd, bt, sg, ke, Tt, N = 1.0, 44.0, 0.3, 0.05, 8000.0, 0.004, 6
    M, B = md / bt, bd / (bt * (1 - bt))
    e = lambda x: sp.sin(3 * x) + x / 2
    dp = lambda x: x ** 2 / 3 + sp.exp(-x) / 100
    f_d = lambda x: 30 + sp.cos(2 * x)
    f_e = lambda x: -ke * e(x)                    # elastic environment
    c = lambda x: f_d(x) - f_e(x)
    fh = lambda x: ke * dp(x)                     # hat f_e = k_e delta p_e
    r = lambda x: f_d(x) - fh(x)
    # rho(t - T) accumulated from rho(0) = 0 over N samples (eq. 11)
    rho_prev = sg * bt * (1 - bt) / bd * sum(c(t - n * Tt) for n in range(2, N + 1))
    rho = rho_prev + sg * bt * (1 - bt) * (f_d(t - Tt) - f_e(t - Tt)) / bd
    ehat = e(t) + dp(t)
    e_f = M * sp.diff(ehat, t, 2) + B * (sp.diff(ehat, t) + rho)   # eq. 10 with ê defines e_f
    d = lambda f, k=1: sp.diff(f, t, k)
    eq12 = (M * d(e(t), 2) + B * d(e(t)) - e_f + B * rho_prev + sg * (f_d(t - Tt) - f_e(t - Tt))
            + M * d(dp(t), 2) + B * d(dp(t)))
    eq13 = (-M * d(f_e(t), 2) - B * d(f_e(t)) - ke * e_f + B * ke * rho_prev + sg * ke * (f_d(t - Tt) - f_e(t - Tt))
            + ke * (M * d(dp(t), 2) + B * d(dp(t))))
    eq14 = (M * (d(f_d(t), 2) - d(f_e(t), 2)) + B * (d(f_d(t)) - d(f_e(t))) - ke * e_f + B * ke * rho_prev
            + sg * ke * (f_d(t - Tt) - f_e(t - Tt)) - M * (d(f_d(t), 2) - d(fh(t), 2)) - B * (d(f_d(t)) - d(fh(t))))
    # eq. 15 needs e_f = f_e - f_d: the printed +k_e c holds iff the force error of eq. 10 is f_e - f_d.
    eq15 = (M * d(c(t), 2) + B * d(c(t)) + ke * c(t) + sg * ke * sum(c(t - n * Tt) for n in range(1, N + 1))
            - M * d(r(t), 2) - B * d(r(t)))
    for t0 in (0.37, 1.9):
        scale = float(abs(ke * M * d(e(t), 2)).subs(t, t0)) + 1.0
        for expr in (eq12, eq13, eq14):
            assert abs(float(expr.subs(t, t0))) < 1e-9 * scale
        # eq. 15 is eq. 14 with e_f replaced by -c: its residual is -k_e (e_f + c)
        res15 = float((eq15 - (eq14 + ke * (e_f + c(t)))).subs(t, t0))
        assert abs(res15) < 1e-9 * scale


def test_eq7_is_not_the_image_of_eq11():
    # independent: z-domain of rho_k = rho_{k-1} + g c_{k-1} gives rho = g z^-1/(1 - z^-1) c, z = e^{Ts}
    z = sp.exp(T * s)
    g = sigma * beta * (1 - beta) / b_d
    E_f = sp.Symbol("E_f")
    image = g * (1 / z) / (1 - 1 / z) * (-E_f)
    from foanalysis.paper.derivation import derivation_step

    st = derivation_step("7")
    assert zero(sp.cancel(st.derived - image))
    assert not zero(sp.cancel(st.derived - st.printed.subs(sp.Symbol("b"), b_d)))


# ---------------------------------------------------------------- runtime checks survive python -O
def _break_derived_rows(monkeypatch):
    """Plant an error in the stored readable Routh rows that eq. 18 checks against the computation."""
    from foanalysis.paper.derivation import chain

    rows = [list(r) for r in chain.DERIVED_ROWS]
    rows[2][0] = rows[2][0] + 1  # the s^1 entry, off by one
    monkeypatch.setattr(chain, "DERIVED_ROWS", rows)
    return chain


def test_a_failed_derivation_check_raises_instead_of_asserting(monkeypatch):
    from foanalysis.errors import ConsistencyError

    chain = _break_derived_rows(monkeypatch)
    with pytest.raises(ConsistencyError, match="DERIVED_ROWS equal the Routh table of the corrected eq. 17"):
        chain.chain_steps()  # uncached: eq. 18 reaches the check


def test_the_check_is_kept_under_python_O():
    import subprocess
    import sys

    code = ("import foanalysis.paper.derivation.chain as c\n"
            "c.DERIVED_ROWS = [list(r) for r in c.DERIVED_ROWS]; c.DERIVED_ROWS[2][0] += 1\n"
            "try:\n    c.derived_routh_rows()\nexcept Exception as e:\n    print(type(e).__name__)\n")
    out = subprocess.run([sys.executable, "-O", "-c", code], capture_output=True, text=True, timeout=120)
    assert out.stdout.strip() == "ConsistencyError", out.stderr


def test_the_cli_shows_a_failed_check_as_an_internal_error_with_its_traceback(monkeypatch, capsys):
    import foanalysis.paper.derivation
    from foanalysis.cli import main

    chain = _break_derived_rows(monkeypatch)
    monkeypatch.setattr(foanalysis.paper.derivation, "derivation_result", lambda: chain.derived_routh_rows())
    assert main(["derive"]) == 1
    err = capsys.readouterr().err
    assert "Traceback" in err and "ConsistencyError: internal check failed: DERIVED_ROWS" in err
    assert "internal error (a bug, not your input)" in err.splitlines()[-1]


def test_derivation_sigma_bounds_is_a_result_object_with_deprecated_dict_access():
    import warnings

    from foanalysis.paper.derivation.variants import DerivedBounds, sigma_bounds

    b = sigma_bounds()
    assert isinstance(b, DerivedBounds)
    assert b.as_dict() == {"printed_eq20": b.printed_eq20, "derived": b.derived, "variants": list(b.variants)}
    with pytest.warns(DeprecationWarning, match=r"result\['derived'\] is deprecated; use result.derived"):
        assert b["derived"] is b.derived
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert b.derived["formula"] == "b_d*T/((1 - beta)*m_d + b_d*T)"
        assert [v["name"] for v in b.variants][:2] == ["eq7_gain", "laurent_S"]
    with pytest.raises(AttributeError):
        b.derived = {}

"""The stability chain eq. 10 -> 20 as step functions (printed beside derived).

Model assumptions (Sec. 3.3): position-based impedance with ideal position tracking, elastic
environment ``f_e = -k_e e``, adaptive law eq. 11 at sample period ``T`` with ``rho(0) = 0``, and the
paper's approximation ``S = sum_{n>=1} e^{-nTs} ~ (1 - Ts)/(Ts)``.  Sign convention: see
:mod:`foanalysis.paper.derivation.model` (``e_f = f_e - f_d``, ``c = f_d - f_e``).
"""
import functools

import sympy as sp

from ...errors import require
from ...analysis.routh import routh_table
from .model import SYM, Step, delay_sum, is_zero, laplace_image, same_equation
from .prelim import admittance_eq9, admittance_eq10

__all__ = ["chain_steps", "CHAIN", "characteristic", "printed_eq17", "printed_eq18", "printed_eq19", "printed_eq20",
           "derived_bound", "derived_routh_rows", "laurent_S_exact", "DERIVED_EQ17", "DERIVED_ROWS", "DERIVED_BOUND", "S_PAPER", "S_EXACT", "S_LAURENT"]

m_d, b_d, k_e, T, sigma, beta, rho, s, t, S = (SYM[k] for k in
                                                 ("m_d", "b_d", "k_e", "T", "sigma", "beta", "rho", "s", "t", "S"))
M = m_d / beta                      # effective mass of eq. 10
B = b_d / (beta * (1 - beta))       # effective damping of eq. 10
e, e_f, rho_f, f_d, f_e, dp, fh, c, r = (sp.Function(n) for n in
                                          ("e", "e_f", "rho", "f_d", "f_e", "delta_p", "fhat_e", "c", "r"))
D = lambda f, k=1: sp.Derivative(f(t), (t, k))

# Approximations of S(s) = sum_{n>=1} e^{-nTs} = 1/(e^{Ts} - 1).
S_PAPER = (1 - T * s) / (T * s)
S_EXACT = 1 / (sp.exp(T * s) - 1)
S_LAURENT = 1 / (T * s) - sp.Rational(1, 2)


def characteristic(S_expr=S, gain=sigma * beta * (1 - beta), sign=1):
    """Characteristic polynomial of eq. 15-16 with ``S`` replaced by ``S_expr``, times ``T s``.

    ``gain/b_d`` is the per-sample increment of ``rho`` per unit ``c`` (eq. 11: ``sigma beta(1-beta)``);
    ``sign = -1`` is the other sign convention (positive feedback).  Returns the numerator of
    ``(1-beta) m_d s^2 + b_d s + beta(1-beta) k_e + sign gain k_e S`` (expanded; exact S is kept).

    Paper: eq. 16, eq. 17

    Parameters
    ----------
    S_expr : sympy expression
        The approximation of ``S = sum_{n>=1} e^{-nTs}`` (``S_PAPER``, ``S_LAURENT``, ``S_EXACT``, ...).
    gain : sympy expression
        Per-sample increment of ``rho`` per unit ``c``, times ``b_d`` (eq. 11: ``sigma beta(1-beta)``).
    sign : {1, -1}
        1: eq. 11's sign convention (negative feedback); -1 the other (positive feedback).
    """
    den = (1 - beta) * m_d * s ** 2 + b_d * s + beta * (1 - beta) * k_e + sign * gain * k_e * S_expr
    if S_expr is S_EXACT:
        return den
    return sp.expand(sp.cancel(den * T * s))


# Our results written in a readable arrangement; each is checked against the computation.
DERIVED_EQ17 = ((1 - beta) * m_d * T * s ** 3 + b_d * T * s ** 2 + beta * (1 - beta) * k_e * T * (1 - sigma) * s
                + sigma * beta * (1 - beta) * k_e)
DERIVED_ROWS = [[(1 - beta) * m_d * T, beta * (1 - beta) * k_e * T * (1 - sigma)],
                [b_d * T, sigma * beta * (1 - beta) * k_e],
                [beta * (1 - beta) * k_e * (b_d * T * (1 - sigma) - (1 - beta) * m_d * sigma) / b_d, 0],
                [sigma * beta * (1 - beta) * k_e, 0]]
DERIVED_BOUND = b_d * T / ((1 - beta) * m_d + b_d * T)


def _gt0(x):
    return sp.StrictGreaterThan(x, 0, evaluate=False)


def _interval(upper):
    return sp.And(sp.StrictLessThan(0, sigma, evaluate=False), sp.StrictLessThan(sigma, upper, evaluate=False),
                  evaluate=False)


def derived_routh_rows():
    """Routh rows of the corrected eq. 17 in readable form (checked against routh_table).

    Paper: eq. 18
    """
    table = routh_table(characteristic(S_PAPER), s).table
    require(all(is_zero(sp.together(a - b)) for ra, rb in zip(table, DERIVED_ROWS) for a, b in zip(ra, rb)),
            "DERIVED_ROWS equal the Routh table of the corrected eq. 17")
    return [list(r) for r in DERIVED_ROWS]


def laurent_S_exact():
    """``1/(Ts) - 1/2 + Ts/12``: Laurent series of ``S = 1/(e^{Ts} - 1)`` to O(s^2), checked exactly.

    Check without ``series`` (slow): with ``x = Ts`` and the degree-5 Taylor polynomial ``E`` of
    ``e^x - 1``, ``E (1/x - 1/2 + x/12) - 1`` has no terms below ``x^3``.

    Paper: eq. 17
    """
    x = sp.Symbol("x")
    E = sum(x ** k / sp.factorial(k) for k in range(1, 6))
    lead = 1 / x - sp.Rational(1, 2) + x / 12
    rem = sp.Poly(sp.expand((E * lead - 1) * x), x)  # times x: a polynomial
    require(all(rem.coeff_monomial(x ** k) == 0 for k in range(0, 4)),
            "1/(Ts) - 1/2 + Ts/12 is the Laurent series of 1/(e^(Ts) - 1) to O(s^2)")
    return lead.subs(x, T * s)


def printed_eq17():
    """Eq. 17 as printed: the characteristic polynomial after the paper's approximation of S.

    Paper: eq. 17
    """
    return (1 - beta) * m_d * T * s ** 3 + b_d * T * s ** 2 + k_e * T * (beta * (1 - beta) - sigma) * s + sigma * k_e


def printed_eq18():
    """Eq. 18 as printed; the two-line s^1 entry read as one fraction over b_d T (as in eq. 19).

    Paper: eq. 18
    """
    a = beta * (1 - beta) - sigma
    return [[(1 - beta) * m_d * T, k_e * T * a],
            [b_d * T, sigma * k_e],
            [(b_d * T ** 2 * k_e * a - (1 - beta) * m_d * T * sigma * k_e) / (b_d * T), 0],
            [sigma * k_e, 0]]


def printed_eq19():
    """Eq. 19 as printed: the three Routh conditions (first condition with k_e as printed).

    Paper: eq. 19
    """
    a = beta * (1 - beta) - sigma
    return [(b_d * T ** 2 * a - (1 - beta) * m_d * T * sigma * k_e) / (b_d * T), k_e * T * a, sigma * k_e]


def printed_eq20():
    """Eq. 20 as printed: the upper bound on sigma.

    Paper: eq. 20
    """
    return b_d * T * beta * (1 - beta) / ((1 - beta) * m_d + b_d * T)


def upper_bound(first_column):
    """Upper bounds on sigma from the first-column entries that fall with sigma (linear in sigma)."""
    out = []
    for entry in first_column:
        num = sp.numer(sp.together(entry))
        p = sp.Poly(sp.expand(num), sigma)
        if p.degree() == 1:
            a1, a0 = p.all_coeffs()
            out.append(sp.factor(-a0 / a1))
    return out


def derived_bound():
    """Our bound: Routh of the corrected eq. 17, ``b_d T / ((1-beta) m_d + b_d T)``.

    Paper: eq. 20
    """
    (bound,) = [b for b in upper_bound(routh_table(characteristic(S_PAPER), s).first_column[2:3])]
    return bound


def _eq10():
    """Step of eq. 10: the time-domain adaptive FO impedance, and whether it is the time form of eq. 9.

    Paper: eq. 10
    """
    printed = sp.Eq(e_f(t), M * D(e, 2) + B * (D(e) + rho_f(t)))
    Y9, Y10 = admittance_eq9(), admittance_eq10()
    Z1, Z2 = b_d * (s + rho), m_d * s ** 2 + b_d * (s + rho)
    series = is_zero(sp.together(1 / Y10 - (Z2 / beta + Z1 / (1 - beta))))
    parallel = is_zero(sp.together(Y9 - (beta / Z2 + (1 - beta) / Z1)))
    a = beta * Z1 / ((1 - beta) * Z2)
    gap = 2 + a + 1 / a  # Y9 / Y10: parallel over series admittance of the same two branches
    require(is_zero(sp.together(Y9 / Y10 - gap)), "Y9 / Y10 = 2 + a + 1/a (eq. 9 over eq. 10)")
    lim1 = sp.limit(Y10, beta, 1)
    # Time-domain form of eq. 9 (rho constant): b_d (D + rho)(m_d D^2 + b_d(D + rho)) e = ((1-beta) m_d D^2 + b_d(D + rho)) e_f
    num9, den9 = sp.fraction(sp.cancel(sp.together(Y9)))
    # Readable form, checked: b_d (D + rho)(m_d D^2 + b_d (D + rho)) e = ((1-beta) m_d D^2 + b_d (D + rho)) e_f
    ode_num, ode_den = (1 - beta) * m_d * s ** 2 + b_d * (s + rho), b_d * (s + rho) * (m_d * s ** 2 + b_d * (s + rho))
    require(is_zero(sp.together(num9 / den9 - ode_num / ode_den)), "the time-domain form of eq. 9 equals Y9")
    step = Step("10", "time-domain FO impedance vs eq. 9", printed,
                sp.Eq(sp.Symbol("E") * ode_den, sp.Symbol("E_f") * ode_num), False,
                "Eq. 10 is NOT the time-domain form of eq. 9. With rho a constant compensation, eq. 10's admittance is "
                "1/(m_d s^2/beta + b_d (s+rho)/(beta(1-beta))) = 1/(Z2/beta + Z1/(1-beta)) (Z2 = m_d s^2 + b_d(s+rho), "
                f"Z1 = b_d(s+rho)): the SERIES connection of the two branches (verified: {series}) that eq. 9 connects "
                f"in PARALLEL, Y9 = beta/Z2 + (1-beta)/Z1 (verified: {parallel}). Y9/Y10 = 2 + a + 1/a with a = beta Z1/((1-beta) Z2) "
                "(>= 4 wherever a is real positive, so never 1 there); eq. 9 "
                f"is third order, eq. 10 second order; at beta -> 1 eq. 9 -> 1/Z2 (eq. 5) but eq. 10 -> {sp.sstr(lim1)} "
                "(its damping b_d/(beta(1-beta)) diverges at both ends). The chain eq. 11-20 is built on eq. 10 "
                "(effective mass m_d/beta, damping b_d/(beta(1-beta))), and so is ours. Eq. 12 also shows that eq. 10 "
                "is meant with the estimated position ê = e + delta p_e.", difference=gap)
    step.erratum = {"printed": sp.sstr(printed) + " (presented as the time-domain form of eq. 9)",
                    "correct": "time-domain form of eq. 9 (D = d/dt, rho constant): b_d (D + rho)(m_d D^2 + b_d (D + rho)) e "
                               "= ((1-beta) m_d D^2 + b_d (D + rho)) e_f; eq. 10 is the series (impedance-sum) connection "
                               "Z2/beta + Z1/(1-beta) of the branches eq. 9 puts in parallel",
                    "evidence": f"sympy: 1/Y10 - (Z2/beta + Z1/(1-beta)) = 0, Y9 - (beta/Z2 + (1-beta)/Z1) = 0, "
                                "Y9/Y10 = 2 + a + 1/a, a = beta Z1/((1-beta) Z2); beta -> 1: Y9 -> 1/Z2, Y10 -> 0",
                    "own_error": True}
    return step


def _law():
    """rho(t) of eq. 11 (with the c notation of eq. 15).

    Paper: eq. 11
    """
    return sigma * beta * (1 - beta) * (f_d(t - T) - f_e(t - T)) / b_d + rho_f(t - T)


def _eq11():
    """Step of eq. 11: the sampled adaptive law.

    Paper: eq. 11
    """
    printed = sp.Eq(rho_f(t), _law())
    derived = sp.Eq(rho_f(t), rho_f(t - T) + sigma * beta * (1 - beta) * c(t - T) / b_d)
    return Step("11", "adaptive law (sampled accumulation)", printed, derived, True,
                "Definition, with c = f_d - f_e. Under e_f = f_e - f_d (forced by the +k_e c term of eq. 15, see there) "
                "this law is a NEGATIVE feedback: in eq. 16 the sigma term enters the characteristic equation with the "
                "same sign as k_e. rho(0) = 0 makes the accumulated sum finite.", kind="definition")


@functools.lru_cache(maxsize=None)  # pure; reused by later steps
def _eq12_derived():
    ehat = lambda x: e(x) + dp(x)
    expr = M * sp.diff(ehat(t), t, 2) + B * (sp.diff(ehat(t), t) + _law()) - e_f(t)
    return sp.expand(expr)  # = 0; RHS terms moved left


def _eq12():
    """Step of eq. 12: eq. 10 with the estimated environment position substituted.

    Paper: eq. 12
    """
    lhs = M * D(e, 2) + B * D(e) - e_f(t) + B * rho_f(t - T) + sigma * (f_d(t - T) - f_e(t - T))
    rhs = -M * D(dp, 2) - B * D(dp)
    derived = _eq12_derived()
    ok = is_zero(sp.expand(lhs - rhs) - derived)
    return Step("12", "substitute ê = e + delta p_e and eq. 11 into eq. 10", sp.Eq(lhs, rhs), sp.Eq(derived, 0), ok,
                "Exact: B rho(t) = B rho(t-T) + sigma c(t-T) because B sigma beta(1-beta)/b_d = sigma.")


@functools.lru_cache(maxsize=None)  # pure; reused by later steps
def _eq13_derived():
    expr = k_e * _eq12_derived()
    return sp.expand(expr.subs(e(t), -f_e(t) / k_e).doit())


def _eq13():
    """Step of eq. 13: the elastic environment f_e = -k_e e brought in.

    Paper: eq. 13
    """
    lhs = (-M * D(f_e, 2) - B * D(f_e) - k_e * e_f(t) + B * k_e * rho_f(t - T)
           + sigma * k_e * (f_d(t - T) - f_e(t - T)))
    rhs = -k_e * (M * D(dp, 2) + B * D(dp))
    derived = _eq13_derived()
    ok = is_zero(sp.expand(lhs - rhs) - derived)
    return Step("13", "elastic environment f_e = -k_e e", sp.Eq(lhs, rhs), sp.Eq(derived, 0), ok,
                "Exact: eq. 12 times k_e with k_e e = -f_e (ideal tracking).")


def _eq14():
    """Step of eq. 14: the desired-force terms added to both sides.

    Paper: eq. 14
    """
    # The print's \dot{\ddot f}_e / \ddot{\ddot f}_e on the right are read as the estimate hat f_e.
    lhs = (M * (D(f_d, 2) - D(f_e, 2)) + B * (D(f_d) - D(f_e)) - k_e * e_f(t) + B * k_e * rho_f(t - T)
           + sigma * k_e * (f_d(t - T) - f_e(t - T)))
    rhs = M * (D(f_d, 2) - D(fh, 2)) + B * (D(f_d) - D(fh))
    derived = sp.expand(_eq13_derived().subs(dp(t), fh(t) / k_e).doit())
    ok = is_zero(sp.expand(lhs - rhs) - derived)
    return Step("14", "add M f_d'' + B f_d' to both sides; hat f_e = k_e delta p_e", sp.Eq(lhs, rhs),
                sp.Eq(derived, 0), ok,
                "Exact (the added term cancels from lhs - rhs). Typesetting: the print's \\ddot{\\ddot f}_e and "
                "\\dot{\\ddot f}_e on the right-hand side stand for the derivatives of hat f_e.")


@functools.lru_cache(maxsize=None)  # pure; reused by later steps
def _eq15_expr(N, e_f_sign=-1):
    """Eq. 14 with c, r and rho(t-T) expanded over N samples; ``e_f = e_f_sign * c``."""
    expr = _eq13_derived().subs(dp(t), fh(t) / k_e).doit()
    reps = {e_f(t): e_f_sign * c(t), f_e(t): f_d(t) - c(t), f_e(t - T): f_d(t - T) - c(t - T),
            fh(t): f_d(t) - r(t)}
    expr = expr.subs(reps).doit()
    rho_past = sigma * beta * (1 - beta) / b_d * delay_sum(c, t, T, 2, N)  # rho(t-T), rho(0) = 0
    return sp.expand(expr.subs(rho_f(t - T), rho_past))


def _eq15():
    """Step of eq. 15: the compensation expanded into the sum of delayed errors (the sign is forced).

    Paper: eq. 15
    """
    N = sp.Symbol("N", integer=True, positive=True)
    n = sp.Symbol("n", integer=True, positive=True)
    printed = sp.Eq(M * D(c, 2) + B * D(c) + k_e * c(t) + sigma * k_e * sp.Sum(c(t - n * T), (n, 1, N)),
                    M * D(r, 2) + B * D(r))
    ok = True
    for Nv in range(1, 5):
        pr = (M * D(c, 2) + B * D(c) + k_e * c(t) + sigma * k_e * delay_sum(c, t, T, 1, Nv) - M * D(r, 2) - B * D(r))
        ok &= is_zero(sp.expand(pr) - _eq15_expr(Nv))
    wrong = sp.expand(_eq15_expr(3, e_f_sign=1)).coeff(c(t))
    return Step("15", "delay-differential equation in c = f_d - f_e", printed,
                sp.Eq(M * D(c, 2) + B * D(c) + k_e * c(t) + sigma * k_e * sp.Sum(c(t - n * T), (n, 1, N)),
                      M * D(r, 2) + B * D(r)), ok,
                "Exact for N = 1..4 samples (sum written out; rho(0) = 0 ends it). The +k_e c term needs e_f = -c, i.e. "
                f"e_f = f_e - f_d: with e_f = f_d - f_e the coefficient of c(t) would be {sp.sstr(wrong)} (negative "
                "stiffness, unstable even at sigma = 0). This fixes the sign convention.")


def _eq16_derived():
    C, R = sp.symbols("C R")
    Nv = 3
    img = laplace_image(_eq15_expr(Nv), {c: C, r: R}, t, s, T)
    cC, cR = img.coeff(C), -img.coeff(R)
    S_N = sp.Add(*[sp.exp(-n * T * s) for n in range(1, Nv + 1)])
    require(is_zero(sp.expand(cC.coeff(sigma) - k_e * S_N)), "the sigma term of eq. 16 is k_e sum e^(-nTs)")
    den = (cC.subs(sigma, 0) + sigma * k_e * S) * beta * (1 - beta)
    return sp.expand(cR * beta * (1 - beta)) / sp.expand(den)


def _eq16():
    """Step of eq. 16: the Laplace transform of eq. 15.

    Paper: eq. 16
    """
    N0 = (1 - beta) * m_d * s ** 2 + b_d * s
    printed = N0 / (N0 + k_e * beta * (1 - beta)) + sigma * k_e * beta * (1 - beta) * S
    derived = _eq16_derived()
    correct = N0 / (N0 + beta * (1 - beta) * k_e * (1 + sigma * S))
    ok_corr = is_zero(sp.together(derived - correct))
    point = {m_d: 1, b_d: 1, k_e: 1, T: 1, sigma: 1, S: 1, s: 1, beta: sp.Rational(1, 2)}
    diff = sp.nsimplify((printed - derived).subs(point))
    at0 = is_zero(sp.together((printed - derived).subs(sigma, 0)))
    step = Step("16", "Laplace transform: c(s)/r(s)", printed, correct, False,
                f"Laplace of eq. 15 (zero initial state, c(t-nT) -> e^(-nTs) C, S = sum e^(-nTs)) gives "
                f"{sp.sstr(correct)} (verified: {ok_corr}). The print adds the sigma term OUTSIDE the fraction; "
                f"printed - derived is not zero (= {diff} at m_d = b_d = k_e = T = sigma = S = s = 1, beta = 1/2) and "
                f"vanishes at sigma = 0 ({at0}).", difference=diff)
    step.erratum = {"printed": sp.sstr(printed), "correct": sp.sstr(correct),
                    "evidence": f"Laplace of eq. 15 (sympy); printed - correct = {diff} at m_d = b_d = k_e = T = sigma = S = s = 1, "
                                "beta = 1/2; zero at sigma = 0", "own_error": True}
    return step


def _eq17():
    """Step of eq. 17: the characteristic equation with S ~ (1 - Ts)/(Ts).

    Paper: eq. 17
    """
    printed = printed_eq17()
    derived = DERIVED_EQ17
    require(is_zero(derived - characteristic(S_PAPER)), "DERIVED_EQ17 equals the characteristic polynomial with "
            "S = (1 - Ts)/(Ts)")
    diff = sp.factor(printed - derived)
    via_eq7 = is_zero(characteristic(S_PAPER, gain=sigma) - printed)
    series = laurent_S_exact()
    step = Step("17", "characteristic polynomial with S ~ (1 - Ts)/(Ts)", printed, derived,
                same_equation(printed, derived, s, sigma),
                f"Denominator of eq. 16 times T s with S = (1-Ts)/(Ts): {sp.sstr(derived)}. printed - derived = "
                f"{sp.sstr(diff)}. The print is exactly what the gain sigma/b_d (eq. 7, no beta(1-beta)) gives "
                f"(sympy identity: {via_eq7}), i.e. eq. 17 drops the factor beta(1-beta) that eq. 11 and eq. 16 carry on sigma. "
                f"Exact S = 1/(e^(Ts)-1) = {sp.sstr(series)} + O(s^2): the paper's (1-Ts)/(Ts) = 1/(Ts) - 1 has the "
                "wrong constant term (-1 instead of -1/2).", difference=diff)
    step.erratum = {"printed": sp.sstr(printed) + " = 0", "correct": sp.sstr(derived) + " = 0",
                    "evidence": f"denominator of the Laplace of eq. 15 with eq. 11 as printed; printed - correct = "
                                f"{sp.sstr(diff)}; the printed form equals the gain sigma/b_d without beta(1-beta)",
                    "own_error": True}
    return step


def _eq18():
    """Step of eq. 18: the Routh table of eq. 17.

    Paper: eq. 18
    """
    ours_printed = routh_table(printed_eq17(), s).table
    same = all(is_zero(sp.together(a - b)) for ra, rb in zip(ours_printed, printed_eq18()) for a, b in zip(ra, rb))
    derived = routh_table(characteristic(S_PAPER), s)
    pretty = derived_routh_rows()
    step = Step("18", "Routh table", [list(r) for r in printed_eq18()], pretty, False,
                f"The printed table IS the correct Routh array of the printed eq. 17 ({same}; its two-line s^1 entry "
                "read as one fraction over b_d T, as eq. 19 writes it), so eq. 18 adds no error of its own; it differs "
                "from the array of the corrected eq. 17 only through eq. 17.")
    step.erratum = {"printed": "; ".join(str(r) for r in printed_eq18()),
                    "correct": "; ".join(str(r) for r in pretty),
                    "evidence": "Routh array (foanalysis.symbolic.routh_table) of the printed eq. 17 equals the print; "
                                "of the corrected eq. 17 it is the 'correct' rows", "own_error": False}
    return step


def _eq19():
    """Step of eq. 19: the Routh conditions.

    Paper: eq. 19
    """
    printed = printed_eq19()
    fc = routh_table(printed_eq17(), s).first_column
    for_printed17 = [fc[2], k_e * T * (beta * (1 - beta) - sigma), fc[3]]
    diff = sp.factor(sp.together(printed[0] - for_printed17[0]))
    correct1 = k_e * (b_d * T ** 2 * (beta * (1 - beta) - sigma) - (1 - beta) * m_d * T * sigma) / (b_d * T)
    require(is_zero(sp.together(correct1 - for_printed17[0])), "the s^1 entry of the Routh array of the printed "
            "eq. 17")
    own = [is_zero(sp.together(a - b)) for a, b in zip(printed, for_printed17)]
    dfc = routh_table(characteristic(S_PAPER), s).first_column
    derived = [DERIVED_ROWS[2][0], DERIVED_EQ17.coeff(s, 1), DERIVED_ROWS[3][0]]
    require(all(is_zero(sp.together(a - b)) for a, b in
                zip(derived, [dfc[2], characteristic(S_PAPER).coeff(s, 1), dfc[3]])),
            "the eq. 19 conditions of the corrected eq. 17 equal its Routh first column")
    step = Step("19", "stability conditions", [_gt0(p) for p in printed], [_gt0(d) for d in derived], False,
                f"Against the Routh array of the printed eq. 17, conditions 2-3 agree, condition 1 does not "
                f"(per condition: {own}): the print drops k_e from the b_d T^2 term (printed - correct = "
                f"{sp.sstr(diff)}; its two terms have different units). Our conditions come from the corrected eq. 17.",
                difference=diff)
    step.erratum = {"printed": sp.sstr(printed[0]) + " > 0",
                    "correct": sp.sstr(correct1) + " > 0 (for the printed eq. 17); "
                               + sp.sstr(derived[0]) + " > 0 (corrected eq. 17)",
                    "evidence": f"s^1 entry (a2 a1 - a3 a0)/a2 of eq. 17; printed - correct = {sp.sstr(diff)}; "
                                "b_d T^2 (N s^3/m) and (1-beta) m_d T sigma k_e (N^2 s^3/m^2) cannot be subtracted",
                    "own_error": True}
    return step


def _eq20():
    """Step of eq. 20: the bound on sigma.

    Paper: eq. 20
    """
    printed = printed_eq20()
    (from_printed17,) = upper_bound(routh_table(printed_eq17(), s).first_column[2:3])
    derived = DERIVED_BOUND
    require(is_zero(sp.together(derived - derived_bound())), "DERIVED_BOUND equals the Routh bound of the corrected "
            "eq. 17")
    ratio = beta * (1 - beta)
    require(is_zero(sp.together(printed / derived - ratio)), "printed eq. 20 / derived bound = beta (1 - beta)")
    step = Step("20", "bound on the update rate", _interval(printed), _interval(derived), False,
                f"The printed bound is the correct Routh consequence of the printed eq. 17 "
                f"({is_zero(sp.together(printed - from_printed17))}; k_e cancels) - not of eq. 19 as printed. From the "
                f"corrected eq. 17: 0 < sigma < {sp.sstr(derived)} (also k_e-free; the a1 > 0 condition sigma < 1 is "
                f"weaker). printed/derived = {sp.sstr(ratio)}.", difference=ratio)
    step.erratum = {"printed": "0 < sigma < " + sp.sstr(printed), "correct": "0 < sigma < " + sp.sstr(derived),
                    "evidence": f"Routh of the corrected eq. 17; printed/correct = {sp.sstr(ratio)}; at Sec. 4.1 values "
                                "the paper's own range 0..0.05 exceeds the printed bound", "own_error": False}
    return step


CHAIN = {"10": _eq10, "11": _eq11, "12": _eq12, "13": _eq13, "14": _eq14, "15": _eq15, "16": _eq16, "17": _eq17,
         "18": _eq18, "19": _eq19, "20": _eq20}


def chain_steps():
    """Steps for eq. 10-20 in order."""
    return [f() for f in CHAIN.values()]

"""Steps for the preliminaries, eq. 1-9: GL weights, IO steady state, FO frequency form, eq. 9.

Each function returns a :class:`~foanalysis.paper.derivation.model.Step` with the printed equation
entered verbatim and our own derivation beside it.
"""
import sympy as sp

from ...errors import require
from .model import SYM, Step, is_zero, laplace_image

__all__ = ["prelim_steps", "PRELIM", "eq1", "eq2", "eq3", "eq4", "eq5", "eq6", "eq7", "eq8", "eq9",
           "admittance_eq9", "admittance_eq10"]

m_d, b_d, k_d, k_e = SYM["m_d"], SYM["b_d"], SYM["k_d"], SYM["k_e"]
beta, alpha, omega, rho, s, t, h = (SYM[k] for k in ("beta", "alpha", "omega", "rho", "s", "t", "h"))
sigma = SYM["sigma"]
_i = sp.Symbol("i", integer=True, positive=True)
_C = sp.IndexedBase("C")  # C[i] is the paper's C_i^alpha


def _recursion_weights(a, n):
    """C_0..C_n from the recursion of eq. 2, as exact expressions in ``a``."""
    w = [sp.Integer(1)]
    for i in range(1, n + 1):
        w.append(sp.expand(w[-1] * (1 - (a + 1) / sp.Integer(i))))
    return w


def eq1():
    """Eq. 1 (GL definition) with the eq. 2 weights reduces to y' and y'' for alpha = 1, 2.

    Paper: eq. 1
    """
    # A quartic test function makes the truncated GL sum a polynomial in h: its h -> 0 limit is h = 0.
    y = t ** 4 - 3 * t ** 3 + 2 * t
    ok = True
    for order in (1, 2):
        w = _recursion_weights(sp.Integer(order), order + 2)
        require(all(wi == 0 for wi in w[order + 1:]), f"the eq. 2 weights of order {order} end after {order + 1} terms")
        gl = sp.cancel(sum(wi * y.subs(t, t - i * h) for i, wi in enumerate(w)) / h ** order)
        ok &= is_zero(gl.subs(h, 0) - sp.diff(y, t, order))
    printed = sp.Limit(sp.Sum(_C[_i] * sp.Function("y")(t - _i * h), (_i, 0, sp.Symbol("N"))) / h ** alpha, h, 0)
    return Step("1", "Grunwald-Letnikov definition", printed,
                "for alpha = 1, 2 with the eq. 2 weights: (y(t) - y(t-h))/h -> y', (y(t) - 2y(t-h) + y(t-2h))/h^2 -> y''",
                ok, "Checked on y = t^4 - 3t^3 + 2t: the h -> 0 limit of the truncated GL sum equals the integer derivative "
                "(series in h). The sum runs over i = 0..(t-a)/h, so a is the lower terminal (start of memory), "
                "not a 'window length' as the text says.", kind="definition")


def eq2():
    """Eq. 2: the recursion gives C_i = (-1)^i binom(alpha, i) for symbolic alpha.

    Paper: eq. 2
    """
    n = 12
    w = _recursion_weights(alpha, n)
    ok = all(is_zero(w[i] - (-1) ** i * sp.expand_func(sp.binomial(alpha, i))) for i in range(n + 1))
    # For symbolic i: the ratio of consecutive signed binomials is exactly the recursion factor.
    signed = lambda k: (-1) ** k * sp.gamma(alpha + 1) / (sp.gamma(k + 1) * sp.gamma(alpha - k + 1))
    ratio = sp.gammasimp(signed(_i) / signed(_i - 1))
    ok &= is_zero(ratio - (1 - (alpha + 1) / _i))
    printed = sp.Eq(_C[_i], _C[_i - 1] * (1 - (alpha + 1) / _i))
    derived = sp.Eq(_C[_i], (-1) ** _i * sp.binomial(alpha, _i))
    return Step("2", "GL weights by recursion", printed, derived, ok,
                "Exact for symbolic alpha: C_i from the recursion equals (-1)^i binom(alpha, i) for i = 0..12 "
                "(polynomials in alpha), and for symbolic i the ratio (-1)^i binom(alpha,i) / "
                "((-1)^(i-1) binom(alpha,i-1)) gammasimp's to 1 - (alpha+1)/i. Notation: the paper's C_i^alpha is the "
                "SIGNED weight (-1)^i binom(alpha, i), not the binomial coefficient C_alpha^i = binom(alpha, i) "
                "of the usual notation.")


def eq3():
    """Eq. 3: second-order IO impedance (definition, used by eq. 4).

    Paper: eq. 3
    """
    G = 1 / (m_d * s ** 2 + b_d * s + k_d)
    return Step("3", "IO impedance filter", G, G, True,
                "Definition: the position correction E obeys (m_d s^2 + b_d s + k_d) E = -E_f (used in eq. 4).",
                kind="definition")


def eq4():
    """Eq. 4: steady-state force error of the IO impedance (k_d) in an elastic environment.

    Paper: eq. 4
    """
    x_r, x_e, f_d = sp.symbols("x_r x_e f_d", real=True)
    E, Fe = sp.symbols("E F_e")
    # Position-based impedance with ideal tracking: x = x_r + e; the filter of eq. 3 is driven by
    # -e_f = f_d - f_e so that too much force backs the robot off; environment f_e = k_e (x - x_e).
    sol = sp.solve([sp.Eq((m_d * s ** 2 + b_d * s + k_d) * E, f_d / s - Fe),
                    sp.Eq(Fe, k_e * (x_r / s + E - x_e / s))], [E, Fe], dict=True)[0]
    e_f = sol[Fe] - f_d / s  # e_f = f_e - f_d
    derived = sp.factor(sp.limit(s * e_f, s, 0))
    x, x_d = sp.symbols("x x_d", real=True)
    printed = k_d / (k_d + k_e) * (k_e * (x - x_d) - f_d)
    ok = is_zero(printed.subs({x: x_r, x_d: x_e}) - derived)
    return Step("4", "steady-state force error of the IO impedance", printed, derived, ok,
                "Final-value theorem on steps f_d, x_r, x_e with e_f = f_e - f_d, f_e = k_e (x - x_e), "
                "x = x_r + e, (m_d s^2 + b_d s + k_d) e = -e_f. Agrees with the print when its undefined x, x_d "
                "are read as x = x_r (reference trajectory) and x_d = x_e (environment rest position); if x_d "
                "denotes the desired trajectory the first term has the wrong sign. With e_f = f_d - f_e the whole "
                "expression changes sign. Independent of m_d, b_d; zero for every k_e only if k_d = 0, which is "
                "the motivation for eq. 5.")


def eq5():
    """Eq. 5: adaptive IO impedance (definition); alpha = 2 limit of eq. 6.

    Paper: eq. 5
    """
    G = 1 / (m_d * s ** 2 + b_d * (s + rho))
    return Step("5", "adaptive IO impedance", G, G, True,
                "Definition: the stiffness k_d of eq. 3 is replaced by the adaptive damping term b_d rho.",
                kind="definition")


def eq6():
    """Eq. 6: FO adaptive admittance; reduces to eq. 5 at alpha = 2.

    Paper: eq. 6
    """
    Y = 1 / (m_d * s ** alpha + b_d * (s + rho))
    ok = is_zero(Y.subs(alpha, 2) - 1 / (m_d * s ** 2 + b_d * (s + rho)))
    return Step("6", "FO adaptive admittance", Y, Y, ok,
                "Definition; at alpha = 2 it is exactly eq. 5 (sympy).", kind="definition")


def eq7():
    """Eq. 7: rho = -(sigma/b) e_f, against the Laplace image of the law actually used (eq. 11).

    Paper: eq. 7
    """
    T = SYM["T"]
    E_f, R, C = sp.symbols("E_f R C")
    rho_f, c = sp.Function("rho"), sp.Function("c")
    law = rho_f(t) - rho_f(t - T) - sigma * beta * (1 - beta) * c(t - T) / b_d  # eq. 11 = 0, c = f_d - f_e
    img = laplace_image(law, {rho_f: R, c: C}, t, s, T)
    R_sol = -img.subs(R, 0) / img.coeff(R)  # the image is linear in R
    derived = sp.factor(sp.cancel(R_sol.subs(C, -E_f)))  # e_f = f_e - f_d = -c
    S_exact = 1 / (sp.exp(T * s) - 1)
    ok_form = is_zero(sp.cancel(derived - (-sigma * beta * (1 - beta) / b_d * S_exact * E_f).rewrite(sp.exp)))
    printed = -sigma / sp.Symbol("b") * E_f
    ratio = beta * (1 - beta) / (sp.exp(T * s) - 1)
    require(is_zero(sp.cancel(derived / printed.subs(sp.Symbol("b"), b_d) - ratio)),
            "the Laplace image of eq. 11 over eq. 7 is beta (1 - beta) / (e^(Ts) - 1)")
    step = Step("7", "adaptive compensation law vs eq. 11", printed, derived, False,
                "'b' read as b_d. Same sign as eq. 11 under e_f = f_e - f_d (rho grows while the force is below the "
                "desired one), but eq. 7 is not the law the analysis uses: the Laplace image of eq. 11 (shift theorem, "
                f"rho(0) = 0) is rho(s) = -sigma beta(1-beta)/b_d S(s) E_f(s), S = 1/(e^(Ts)-1) (verified: {ok_form}); "
                f"its ratio to eq. 7 is {sp.sstr(ratio)}: an accumulation (integral action, S ~ 1/(Ts)) instead of a "
                "proportional gain, and an extra factor beta(1-beta). The printed eq. 17 is what eq. 7's gain "
                "sigma/b_d (no beta(1-beta)) gives once accumulated.", kind="definition",
                difference=ratio)
    step.erratum = {"printed": "rho(s) = -(sigma/b) e_f(s)",
                    "correct": "rho(s) = -sigma beta(1-beta)/b_d * e_f(s)/(e^(Ts) - 1) (the Laplace image of eq. 11)",
                    "evidence": f"shift theorem on eq. 11 with rho(0) = 0 (sympy); ratio to eq. 7 = {sp.sstr(ratio)}",
                    "own_error": True}
    return step


def eq8():
    """Eq. 8: Z(j w) of the FO impedance; effective mass and damping of the text checked too.

    Paper: eq. 8
    """
    printed = (m_d * omega ** alpha * sp.cos(alpha * sp.pi / 2) + b_d * (sp.I * omega + rho)
               + sp.I * m_d * omega ** alpha * sp.sin(alpha * sp.pi / 2))
    derived = m_d * (sp.I * omega) ** alpha + b_d * (sp.I * omega + rho)
    diff = sp.expand((printed - derived).rewrite(sp.exp))
    ok = is_zero(sp.powsimp(diff.rewrite(sp.exp)))
    # Effective mass / damping: Z = -m_eff w^2 + j b_eff w + b_d rho (rho real).
    m_eff = -m_d * omega ** (alpha - 2) * sp.cos(alpha * sp.pi / 2)
    b_eff = b_d + m_d * omega ** (alpha - 1) * sp.sin(alpha * sp.pi / 2)
    ok_eff = is_zero(sp.expand((derived - (-m_eff * omega ** 2 + sp.I * b_eff * omega + b_d * rho)).rewrite(sp.exp)))
    limits = (is_zero(m_eff.subs(alpha, 2) - m_d) and is_zero(b_eff.subs(alpha, 2) - b_d)
              and is_zero(m_eff.subs(alpha, 1)) and is_zero(b_eff.subs(alpha, 1) - (b_d + m_d)))
    step = Step("8", "frequency form of the FO impedance", printed, derived, ok,
                "Identity for omega > 0 (principal branch (j w)^alpha = w^alpha e^{j alpha pi/2}). The text after "
                "eq. 8 calls m_d w^alpha sin(alpha pi/2) the effective mass and m_d w^alpha cos(alpha pi/2) + "
                "b_d(j w + rho) the effective damping; matching Z = -m_eff w^2 + j b_eff w + b_d rho gives "
                f"m_eff = {sp.sstr(m_eff)}, b_eff = {sp.sstr(b_eff)} (verified: {ok_eff}; limits alpha=2 -> "
                f"(m_d, b_d), alpha=1 -> (0, b_d + m_d): {limits}): the text swaps the real and imaginary parts "
                "and omits the w^-2 and w^-1 normalisation.")
    step.erratum = {
        "printed": "effective mass m_d w^alpha sin(alpha pi/2), effective damping m_d w^alpha cos(alpha pi/2) + b_d (j w + rho(j w)) (text after eq. 8)",
        "correct": f"m_eff = {sp.sstr(m_eff)}, b_eff = {sp.sstr(b_eff)} (from Re Z = -m_eff w^2 + b_d rho, Im Z = b_eff w)",
        "evidence": "sympy identity Z(jw) = -m_eff w^2 + j b_eff w + b_d rho; alpha = 2 gives m_eff = m_d, b_eff = b_d; "
                    "the printed 'effective mass' has the units of m_d w^alpha (N/m, an impedance), not of a mass, and the "
                    "printed 'effective damping' is complex.",
        "own_error": True,
    }
    return step


def admittance_eq9(beta_=beta):
    """Eq. 9: beta/(m_d s^2 + b_d(s+rho)) + (1-beta)/(b_d(s+rho)) (parallel admittances).

    Paper: eq. 9

    Parameters
    ----------
    beta_ : sympy expression
        The percentage factor (the symbol ``beta`` by default).
    """
    return beta_ / (m_d * s ** 2 + b_d * (s + rho)) + (1 - beta_) / (b_d * (s + rho))


def admittance_eq10(beta_=beta):
    """Admittance e/e_f of eq. 10 with rho as a constant damping compensation.

    Paper: eq. 10

    Parameters
    ----------
    beta_ : sympy expression
        The percentage factor (the symbol ``beta`` by default).
    """
    return 1 / (m_d / beta_ * s ** 2 + b_d / (beta_ * (1 - beta_)) * (s + rho))


def eq9():
    """Eq. 9: beta-mapped admittance; limits against the FO admittance of eq. 6.

    Paper: eq. 9
    """
    Y9 = admittance_eq9()
    derived = ((1 - beta) * m_d * s ** 2 + b_d * (s + rho)) / (b_d * (s + rho) * (m_d * s ** 2 + b_d * (s + rho)))
    ok = is_zero(sp.together(Y9 - derived))
    fo = lambda a: 1 / (m_d * s ** a + b_d * (s + rho))
    at1 = is_zero(Y9.subs(beta, 1) - fo(2))
    at0 = sp.factor(sp.together(1 / Y9.subs(beta, 0) - 1 / fo(1)))
    hf = sp.limit(s * Y9, s, sp.oo)
    return Step("9", "beta-mapped (percentage) admittance", Y9, derived, ok,
                "A modelling choice (approximation of eq. 6), checked for what it is: a PARALLEL sum of the IO "
                f"admittance weighted beta and the damping admittance weighted 1-beta. beta = 1 gives eq. 6 at "
                f"alpha = 2 exactly ({at1}); beta = 0 gives 1/(b_d(s+rho)) whereas eq. 6 at alpha = 1 is "
                f"1/((m_d+b_d)s + b_d rho): the impedances differ by {sp.sstr(at0)}. At high frequency "
                f"s Y9 -> {sp.sstr(hf)} (-20 dB/dec) while |Y_FO| ~ 1/(m_d w^alpha) (-20 alpha dB/dec).",
                kind="approximation")


PRELIM = {"1": eq1, "2": eq2, "3": eq3, "4": eq4, "5": eq5, "6": eq6, "7": eq7, "8": eq8, "9": eq9}


def prelim_steps():
    """Steps for eq. 1-9 in order."""
    return [f() for f in PRELIM.values()]

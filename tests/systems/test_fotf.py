"""FO transfer functions as objects (issue 11): grammar, normalisation, exact evaluation, arithmetic,
feedback, mixing with python-control.

Oracles: every value is checked POINTWISE against an evaluation written here in mpmath (30 digits,
principal branch ``s^a = exp(a Log s)``, ``|arg s| < pi``), from the mathematical expression of the
system, never from the code's parse tree; python-control's own evaluation for integer orders; exact
rationals for orders and delays; closed forms (``s + exp(-tau s)`` is stable iff ``tau < pi/2``).
"""
import cmath
import math
from fractions import Fraction as F

import control
import mpmath as mp
import numpy as np
import pytest

from foanalysis.errors import ParameterError, ParseError
from foanalysis.systems import FOTF, feedback, fotf, parallel, series

M = mp.mpf
J = mp.mpc(0, 1)


@pytest.fixture(autouse=True)
def _mp_precision():
    """30 digits in every test, whatever other test modules set at import."""
    with mp.workdps(30):
        yield


def P(s, a):
    """Principal power s^a with an exact decimal order."""
    return mp.power(s, M(a))


def E(L, s):
    return mp.exp(-M(L) * s)


# --- evaluation points ---------------------------------------------------------------------------
_rng = np.random.default_rng(20261215)
RHP = [complex(x, y) for x, y in zip(_rng.uniform(0.05, 4.0, 6), _rng.uniform(-8.0, 8.0, 6))]
AXIS = [1j * w for w in (1e-3, 0.07, 0.9, 3.3, 41.0, 870.0)] + [-2.5j, -0.3j]
# left half plane inside the principal sheet (away from the cut arg = pi)
LHP = [cmath.rect(r, t) for r, t in zip(_rng.uniform(0.2, 3.0, 4), _rng.uniform(0.6 * math.pi, 0.93 * math.pi, 4))]
LHP += [z.conjugate() for z in LHP[:2]]
POINTS = RHP + AXIS
ALL_POINTS = POINTS + LHP


def close(got, expected, rtol=1e-11, atol=1e-300):
    expected = complex(expected)
    return abs(complex(got) - expected) <= rtol * abs(expected) + atol


def assert_pointwise(G, oracle, points=POINTS, rtol=1e-11):
    for s in points:
        want = oracle(mp.mpc(s))
        got = G(s)
        assert close(got, want, rtol), f"{G} at s={s}: got {got}, mpmath {complex(want)}"


# --- systems and their mpmath expressions -------------------------------------------------------
SYSTEMS = {
    "2*exp(-0.3s)/(1.5s^0.8 + 1)": lambda s: 2 * E("0.3", s) / (M("1.5") * P(s, "0.8") + 1),
    "1/(0.8s^2.2 + 0.5s^0.9 + 1)": lambda s: 1 / (M("0.8") * P(s, "2.2") + M("0.5") * P(s, "0.9") + 1),
    "1 + 2s^-0.5": lambda s: 1 + 2 * P(s, "-0.5"),
    "(s+1)/(s^2 + 0.4s + 4)": lambda s: (s + 1) / (s**2 + M("0.4") * s + 4),
    "exp(-0.1s)*(s^(1/3) - 2)/(s^1.5 + 3s^0.5 + 1)":
        lambda s: E("0.1", s) * (mp.power(s, mp.mpf(1) / 3) - 2) / (P(s, "1.5") + 3 * P(s, "0.5") + 1),
    "-0.7s^0.5exp(-0.25s)": lambda s: -M("0.7") * P(s, "0.5") * E("0.25", s),
    "(s^0.5 + 1)^-2 * 3": lambda s: 3 / (P(s, "0.5") + 1) ** 2,
}


@pytest.mark.parametrize("text", list(SYSTEMS))
def test_evaluation_matches_mpmath_principal_branch(text):
    assert_pointwise(fotf(text), SYSTEMS[text], ALL_POINTS)


@pytest.mark.parametrize("text", list(SYSTEMS))
def test_freqresp_is_evaluation_on_the_axis(text):
    G = fotf(text)
    w = np.array([1e-3, 0.5, 2.0, 77.0, -3.0])
    got = G.freqresp(w)
    for wi, gi in zip(w, got):
        want = SYSTEMS[text](J * M(float(wi)))
        assert close(gi, want), (wi, gi, complex(want))
    # vectorised __call__ agrees elementwise with scalar calls
    pts = np.array(POINTS)
    vec = G(pts)
    assert vec.shape == pts.shape
    for p, v in zip(pts, vec):
        assert close(v, G(complex(p)), 1e-13)


# --- the grammar: every form in the parse.py docstring -----------------------------------------
GRAMMAR_FORMS = [
    # numbers
    ("2", lambda s: 2),
    (".5", lambda s: M("0.5")),
    ("1e-3", lambda s: M("0.001")),
    ("2.", lambda s: 2),
    ("1E+2 s", lambda s: 100 * s),
    # s, signs, +, -
    ("s", lambda s: s),
    ("-s + 1", lambda s: 1 - s),
    ("+2s - 3", lambda s: 2 * s - 3),
    # ^ and **, exact orders, ratios, signed orders
    ("0.8s^2.2", lambda s: M("0.8") * P(s, "2.2")),
    ("0.8*s**2.2", lambda s: M("0.8") * P(s, "2.2")),
    ("s^(1/3)", lambda s: mp.power(s, mp.mpf(1) / 3)),
    ("s^(-1/3)", lambda s: mp.power(s, -mp.mpf(1) / 3)),
    ("s^-0.5", lambda s: P(s, "-0.5")),
    ("s^+0.5", lambda s: P(s, "0.5")),
    ("s^(+2)", lambda s: s**2),
    ("s^(0.5/2)", lambda s: P(s, "0.25")),
    ("1 + 2s^-0.5", lambda s: 1 + 2 * P(s, "-0.5")),
    # * and /, juxtaposition multiplies s, '(' and exp(
    ("(s+1)(s+2)", lambda s: (s + 1) * (s + 2)),
    ("s(s+1)", lambda s: s * (s + 1)),
    ("2exp(-0.3s)", lambda s: 2 * E("0.3", s)),
    ("3/s/2", lambda s: M(3) / s / 2),
    ("1/(s + 1)*s", lambda s: s / (s + 1)),
    # delays
    ("exp(-0.3s)", lambda s: E("0.3", s)),
    ("exp(-0.3*s)", lambda s: E("0.3", s)),
    ("exp(-s)", lambda s: E("1", s)),
    ("exp(-s*0.3)", lambda s: E("0.3", s)),
    ("exp( - 0.3 s )", lambda s: E("0.3", s)),
    ("exp(-0s)", lambda s: 1),
    ("exp(-2s)/exp(-s)", lambda s: E("1", s)),
    ("2*exp(-0.3s)/(1.5s^0.8 + 1)", lambda s: 2 * E("0.3", s) / (M("1.5") * P(s, "0.8") + 1)),
    # integer powers of any system, fractional powers of a monomial c s^a with c > 0
    ("(s + 1)^2", lambda s: (s + 1) ** 2),
    ("(s^0.5 + 1)^-1", lambda s: 1 / (P(s, "0.5") + 1)),
    ("(s+1)**-2", lambda s: (s + 1) ** -2),
    ("(2s)^0.5", lambda s: mp.sqrt(2) * P(s, "0.5")),
    ("2^0.5", lambda s: mp.sqrt(2)),
    ("(s^0.5)^3", lambda s: P(s, "1.5")),
    # spaces anywhere between tokens
    ("  1 /  ( 0.8 s ^ 2.2 +0.5s^0.9+ 1 ) ", lambda s: 1 / (M("0.8") * P(s, "2.2") + M("0.5") * P(s, "0.9") + 1)),
]


@pytest.mark.parametrize("text, oracle", GRAMMAR_FORMS, ids=[t for t, _ in GRAMMAR_FORMS])
def test_grammar_forms_evaluate_to_their_mathematics(text, oracle):
    assert_pointwise(fotf(text), lambda s: mp.mpc(oracle(s)), ALL_POINTS)


def test_monomial_power_identity_in_the_right_half_plane():
    # (4 s^2)^0.5 = 2 s holds on |arg s| < pi/2 (the operator rule c^q s^(a q)); not checked in the LHP
    assert_pointwise(fotf("(4s^2)^0.5"), lambda s: 2 * s, RHP + AXIS)


def test_orders_and_delays_are_exact_rationals():
    G = fotf("0.8s^2.2 + 0.5s^0.9 + 1")
    assert G.num.orders == (F(11, 5), F(9, 10), 0)
    assert G.commensurate_order() == F(1, 10)
    assert fotf("s^1.798").num.orders == (F(899, 500),)
    assert fotf("s^(1/3) + s^(1/2)").commensurate_order() == F(1, 6)
    assert fotf("2*exp(-0.3s)/(1.5s^0.8 + 1)").delay == F(3, 10)
    assert fotf("exp(-0.1s)*exp(-0.2s)").delay == F(3, 10)  # exact: 0.1 + 0.2 == 0.3


# --- ParseError with the 1-based position -------------------------------------------------------
BAD_STRINGS = [
    ("", 1),
    ("3 4", 3),
    ("s +", 4),
    ("1/0", 3),
    ("(s + 1", 7),
    ("s^", 3),
    ("2*/s", 3),
    ("s # 1", 3),
    ("exp(+0.3s)", 5),
    ("exp(s)", 5),
    ("exp(0.3s)", 5),
    ("1 + exp(-0.3)", 13),
    ("s^(1/0)", 6),
    ("(s+1)^0.5", 7),
    ("1e400", 1),
    ("1 + 1e400*s", 5),
    ("1e-400", 1),
    ("2*s + 1e-999", 7),
    ("exp(-1e400s)", 6),
    ("1/(s-s)", 3),
    ("S + 1", 1),
]


@pytest.mark.parametrize("text, pos", BAD_STRINGS, ids=[repr(t) for t, _ in BAD_STRINGS])
def test_parse_error_points_at_the_offending_character(text, pos):
    with pytest.raises(ParseError, match=rf"position {pos}\b"):
        fotf(text)


@pytest.mark.parametrize("text, what", [
    ("exp(+0.3s)", "prediction"),
    ("1e400", "overflow"),
    ("1e-400", "underflow"),
    ("(s+1)^0.5", "integer exponent"),
    ("(-2s)^0.5", "positive coefficient"),
    ("s^1001.5", "order must be in"),
    ("1/exp(-s)", "negative delay"),
])
def test_parse_error_says_why(text, what):
    with pytest.raises(ParseError, match=what):
        fotf(text)


@pytest.mark.parametrize("text", ["exp(-s*1e400)", "exp(-s*1e-400)", "s^1e-400"])
def test_overflow_underflow_refused_in_every_position(text):
    with pytest.raises(ParseError, match="flow"):
        fotf(text)


def test_parse_error_is_not_raised_for_non_strings_but_parameter_error():
    with pytest.raises(ParameterError, match="must be a system"):
        fotf(None)
    with pytest.raises(ParameterError, match="must be a system"):
        fotf([1, 2])


# --- repr / str read back ----------------------------------------------------------------------
READBACK = [
    "2*exp(-0.3s)/(1.5s^0.8 + 1)",
    "1/(0.8s^2.2 + 0.5s^0.9 + 1)",
    "1 + 2s^-0.5",
    "-(s^(1/3) - 2.5e-7)/(1e+300 s^1.5 + 3s^0.5 + 1e-300)",
    "exp(-0.1s)*(1 + 3s*exp(-0.25s))/(s^2 + 0.1s + 4)",
    "1/(s^1.9999+s+1) - 0.125",
]


def _read_back_cases():
    out = [fotf(t) for t in READBACK]
    out.append(feedback(fotf("2*exp(-0.3s)/(1.5s^0.8 + 1)"), fotf("exp(-0.2s)/(s+2)")))  # loop delays in D
    out.append(fotf.from_terms(num=[(-0.1, 0), (3.25, 1.75)], den=[(1, 2.5), (0.3, 0)], delay=0.05))
    out.append(fotf(1.0 / 3.0) * fotf("s^0.5"))  # a coefficient with 17 digits
    return out


@pytest.mark.parametrize("G", _read_back_cases(), ids=str)
def test_repr_and_str_read_back(G):
    G1 = eval(repr(G), {"fotf": fotf})
    G2 = fotf(str(G))
    for H in (G1, G2):
        assert H.num == G.num and H.den == G.den
        for s in POINTS:
            assert close(H(s), G(s), 1e-15)


@pytest.mark.parametrize("G", [fotf("exp(-s)^(1/3)/(s+1)"), fotf("1", "s + 1", delay=F(1, 3))], ids=str)
def test_rational_delay_reads_back(G):
    assert fotf(str(G)).num == G.num
    assert eval(repr(G), {"fotf": fotf}).num == G.num


# --- normalisation rule ------------------------------------------------------------------------
def test_normalisation_cancels_the_common_power_of_s():
    G = fotf("1 + 2s^-0.5")
    assert G.num.orders == (F(1, 2), 0) and G.den.orders == (F(1, 2),)
    for text in ["s^3/(s^2 + s^1.5)", "1/(s^-1 + s^-2)", "s^-0.5 * (s + 1)"]:
        H = fotf(text)
        assert min(H.num.orders + H.den.orders) == 0
        assert all(a >= 0 for a in H.num.orders + H.den.orders)
    assert str(fotf("s/s^2")) == str(fotf("1/s"))
    assert str(fotf("s^0.5/s")) == str(fotf("1/s^0.5"))


def test_normalisation_cancels_the_common_delay_and_keeps_coefficients():
    G = fotf("exp(-2s)/(exp(-s)*s + exp(-s))")
    assert G.delay == 1 and not G.den.has_delay
    assert min(G.den.delays) == 0
    assert_pointwise(G, lambda s: E("1", s) / (s + 1))
    H = fotf("2/(4s + 2)")  # no monic scaling, no cancellation of the common factor 2
    assert H.num.coefficients == (2.0,) and H.den.coefficients == (4.0, 2.0)
    assert fotf("s + s + 1").num.terms == ((1, 0, 2.0), (0, 0, 1.0))  # like terms collected
    assert fotf("s - s + 1").num.terms == ((0, 0, 1.0),)  # and zeros dropped


# --- arithmetic and feedback identities, pointwise in mpmath -------------------------------------
PAIRS = [
    ("2*exp(-0.3s)/(1.5s^0.8 + 1)", "exp(-0.1s)*(s^(1/3) - 2)/(s^1.5 + 3s^0.5 + 1)"),
    ("1/(0.8s^2.2 + 0.5s^0.9 + 1)", "1 + 2s^-0.5"),
    ("(s+1)/(s^2 + 0.4s + 4)", "-0.7s^0.5exp(-0.25s)"),
    ("1/(0.8s^2.2 + 0.5s^0.9 + 1)", "1/(0.8s^2.2 + 0.5s^0.9 + 1)"),  # equal denominators
]


@pytest.mark.parametrize("a, b", PAIRS)
def test_arithmetic_pointwise(a, b):
    G, H = fotf(a), fotf(b)
    g, h = SYSTEMS[a], SYSTEMS[b]
    assert_pointwise(G + H, lambda s: g(s) + h(s))
    assert_pointwise(G - H, lambda s: g(s) - h(s))
    assert_pointwise(H - G, lambda s: h(s) - g(s))
    assert_pointwise(G * H, lambda s: g(s) * h(s))
    assert_pointwise(-G, lambda s: -g(s))
    assert_pointwise(series(G, H, G), lambda s: g(s) * h(s) * g(s))
    assert_pointwise(parallel(G, H, 2.5), lambda s: g(s) + h(s) + M("2.5"))
    if H.delay <= G.delay:  # G/H is causal
        assert_pointwise(G / H, lambda s: g(s) / h(s))


@pytest.mark.parametrize("a, b", PAIRS)
@pytest.mark.parametrize("sign", [-1, 1])
def test_feedback_identity_pointwise(a, b, sign):
    G, H = fotf(a), fotf(b)
    g, h = SYSTEMS[a], SYSTEMS[b]
    assert_pointwise(feedback(G, H, sign=sign), lambda s: g(s) / (1 - sign * g(s) * h(s)), rtol=1e-10)
    assert_pointwise(G.feedback(H, sign=sign), lambda s: g(s) / (1 - sign * g(s) * h(s)), rtol=1e-10)


@pytest.mark.parametrize("a", list(SYSTEMS))
def test_unit_feedback_and_sensitivity(a):
    G, g = fotf(a), SYSTEMS[a]
    assert_pointwise(feedback(G), lambda s: g(s) / (1 + g(s)), rtol=1e-10)
    assert_pointwise(1 / (1 + G), lambda s: 1 / (1 + g(s)), rtol=1e-10)
    assert_pointwise(feedback(1, G), lambda s: 1 / (1 + g(s)), rtol=1e-10)


def test_division_needing_a_prediction_is_refused():
    with pytest.raises(ParameterError, match="negative delay"):
        fotf("1/(s+1)") / fotf("exp(-0.5s)/(s+2)")


@pytest.mark.parametrize("a", ["2*exp(-0.3s)/(1.5s^0.8 + 1)", "(s+1)/(s^2 + 0.4s + 4)", "1 + 2s^-0.5"])
def test_integer_powers(a):
    G, g = fotf(a), SYSTEMS[a]
    assert_pointwise(G**3, lambda s: g(s) ** 3)
    assert_pointwise(G ** np.int64(2), lambda s: g(s) ** 2)
    assert_pointwise(G**2.0, lambda s: g(s) ** 2)
    assert_pointwise(G**0, lambda s: mp.mpc(1))
    if G.delay == 0:
        assert_pointwise(G**-2, lambda s: g(s) ** -2)
    else:
        with pytest.raises(ParameterError, match="negative delay"):
            G**-1
    with pytest.raises(ParameterError, match="only a monomial"):
        G**0.5
    with pytest.raises(ParameterError, match=r"\[-64, 64\]"):
        G**65


def test_symbol_form_equals_string_form():
    s = fotf("s")
    G = 1 / (0.8 * s**2.2 + 0.5 * s**0.9 + 1)
    H = fotf("1", "0.8s^2.2 + 0.5s^0.9 + 1")
    assert G.num == H.num and G.den == H.den
    assert_pointwise(G, SYSTEMS["1/(0.8s^2.2 + 0.5s^0.9 + 1)"])
    K = 2 * fotf.from_terms(num=[(1, 0)], delay=0.3) / (1.5 * s**0.8 + 1)
    assert_pointwise(K, SYSTEMS["2*exp(-0.3s)/(1.5s^0.8 + 1)"])
    assert_pointwise(s ** (1 / 3 * 3), lambda z: z)  # 1/3*3 == 1.0 exactly
    assert_pointwise(s**0.5 * s**0.5, lambda z: z)
    assert (s**0.5 * s**0.5).num.orders == (1,)


def test_from_terms_and_delay_argument():
    G = fotf.from_terms(num=[(2, 0)], den=[(1.5, 0.8), (1, 0)], delay=0.3)
    assert_pointwise(G, SYSTEMS["2*exp(-0.3s)/(1.5s^0.8 + 1)"])
    K = fotf("2", "1.5s^0.8 + 1", delay=0.3)
    assert_pointwise(K, SYSTEMS["2*exp(-0.3s)/(1.5s^0.8 + 1)"])
    assert fotf.from_terms(num=[(1, 0), (2, -0.5)]).den.orders == (F(1, 2),)  # negative order: division


# --- numpy scalars and python-control -----------------------------------------------------------
def test_numpy_scalars_compose_from_both_sides():
    G, g = fotf("2*exp(-0.3s)/(1.5s^0.8 + 1)"), SYSTEMS["2*exp(-0.3s)/(1.5s^0.8 + 1)"]
    for x in (np.float64(2.5), np.int64(3), np.float32(0.5)):
        c = M(float(x))
        for got, want in [(x * G, lambda s: c * g(s)), (G * x, lambda s: c * g(s)),
                          (x + G, lambda s: c + g(s)), (G - x, lambda s: g(s) - c),
                          (x - G, lambda s: c - g(s)), (G / x, lambda s: g(s) / c),
                          (x / (G + 1), lambda s: c / (g(s) + 1))]:
            assert isinstance(got, FOTF)
            assert_pointwise(got, want)


def test_python_control_transfer_function_both_orders():
    tf = control.tf([1, 2], [1, 3, 2])
    t = lambda s: (s + 2) / (s**2 + 3 * s + 2)  # noqa: E731
    G, g = fotf("2*exp(-0.3s)/(1.5s^0.8 + 1)"), SYSTEMS["2*exp(-0.3s)/(1.5s^0.8 + 1)"]
    cases = [(tf * G, lambda s: t(s) * g(s)), (G * tf, lambda s: g(s) * t(s)),
             (G + tf, lambda s: g(s) + t(s)), (tf + G, lambda s: t(s) + g(s)),
             (tf - G, lambda s: t(s) - g(s)), (G - tf, lambda s: g(s) - t(s)),
             (G / tf, lambda s: g(s) / t(s)),
             (feedback(G, tf), lambda s: g(s) / (1 + g(s) * t(s))),
             (feedback(tf, G), lambda s: t(s) / (1 + t(s) * g(s)))]
    for got, want in cases:
        assert isinstance(got, FOTF)
        assert_pointwise(got, want, rtol=1e-10)


def test_python_control_tf_divided_by_fotf():
    # an FOTF subclasses control.TransferFunction, so Python tries FOTF.__rtruediv__ first
    tf = control.tf([1], [1, 1])
    got = tf / fotf("s^0.5 + 1")
    assert_pointwise(got, lambda s: 1 / ((s + 1) * (P(s, "0.5") + 1)))


def test_control_round_trip_against_controls_own_evaluation():
    sys = control.tf([2, 0.5, 3], [1, 0.2, 4, 1])
    G = fotf.from_control(sys)
    for s in ALL_POINTS:
        assert close(G(s), sys(s), 1e-12)
    back = G.to_control()
    assert np.allclose(back.num[0][0], [2, 0.5, 3], rtol=0, atol=0)
    assert np.allclose(back.den[0][0], [1, 0.2, 4, 1], rtol=0, atol=0)
    ss = control.ss(sys)
    H = fotf(ss)
    for s in POINTS:
        assert close(H(s), sys(s), 1e-10)
    with pytest.raises(ParameterError, match="fractional orders or delays"):
        fotf("1/(s^0.5+1)").to_control()
    with pytest.raises(ParameterError, match="fractional orders or delays"):
        fotf("exp(-s)/(s+1)").to_control()
    with pytest.raises(ParameterError, match="SISO"):
        fotf.from_control(control.tf([[[1], [1]]], [[[1, 1], [1, 2]]]))
    with pytest.raises(ParameterError, match="continuous-time"):
        fotf.from_control(control.tf([1], [1, 0.5], dt=0.1))


# --- frequency response objects -----------------------------------------------------------------
def test_frequency_response_is_a_named_frd_with_exact_values():
    G = fotf("2*exp(-0.3s)/(1.5s^0.8 + 1)", name="plant")
    w = np.logspace(-2, 2, 9)
    frd = G.frequency_response(w)
    assert isinstance(frd, control.FrequencyResponseData)
    assert frd.name == "plant"
    assert np.array_equal(frd.omega, w)
    resp = frd.frdata[0, 0]
    for wi, r in zip(w, resp):
        assert close(r, SYSTEMS["2*exp(-0.3s)/(1.5s^0.8 + 1)"](J * M(float(wi))))
    # python-control evaluates the FRD at its own points to the same values
    assert np.allclose(frd.eval(w[3]), resp[3], rtol=1e-12, atol=0)
    for bad in ([0.0, 1.0], [-1.0], [np.nan], [1e31], []):
        with pytest.raises(ParameterError, match="omega"):
            G.frequency_response(bad)


def test_continuous_phase_against_its_definition():
    w = np.logspace(-2, 2, 41)
    # delay keeps turning the phase down: -0.3 w - arg(1.5 (jw)^0.8 + 1), the argument continuous
    # because Re(1.5 (jw)^0.8 + 1) > 0
    G = fotf("exp(-0.3s)/(1.5s^0.8 + 1)")
    want = [-float(mp.degrees(M("0.3") * wi + mp.arg(M("1.5") * P(J * wi, "0.8") + 1))) for wi in w]
    assert np.allclose(G.phase(w), want, rtol=0, atol=1e-9)
    assert np.allclose(G.phase(w, deg=False), np.radians(want), rtol=0, atol=1e-11)
    assert np.allclose(fotf("1/s^2.2").phase([0.1, 1.0, 10.0]), -198.0, rtol=0, atol=1e-10)
    assert np.allclose(fotf("-1/(s+1)").phase([1e-3]), -180 - math.degrees(math.atan(1e-3)), atol=1e-9)
    # an FO resonance that sweeps through -180 deg: phase of 1/(0.8 s^2.2 + 0.5 s^0.9 + 1) goes 0 -> -198
    H = fotf("1/(0.8s^2.2 + 0.5s^0.9 + 1)")
    wf = np.logspace(-3, 3, 3001)
    ref = np.unwrap([float(mp.arg(SYSTEMS["1/(0.8s^2.2 + 0.5s^0.9 + 1)"](J * x))) for x in wf[::10]])
    assert np.allclose(H.phase(wf[::10], deg=False), ref, atol=1e-10)
    assert abs(H.phase(wf)[-1] - (-198.0)) < 0.1


def test_continuous_phase_of_a_grid_starting_at_high_frequency():
    H = fotf("1/(0.8s^2.2 + 0.5s^0.9 + 1)")
    w = np.logspace(1, 3, 5)
    # continuous phase from w -> 0 by unwrapping mpmath values on a fine grid from 1e-3 rad/s
    wf = np.concatenate((np.logspace(-3, 1, 2001)[:-1], w))
    ref = np.degrees(np.unwrap([float(mp.arg(SYSTEMS["1/(0.8s^2.2 + 0.5s^0.9 + 1)"](J * x))) for x in wf]))
    assert np.allclose(H.phase(w), ref[-5:], atol=1e-8)


def test_dcgain_closed_forms():
    assert fotf("2*exp(-0.3s)/(1.5s^0.8 + 1)").dcgain() == 2
    assert fotf("-3/(s+2)").dcgain() == -1.5
    assert fotf("s/(s+1)").dcgain() == 0
    assert fotf("1/s^0.5").dcgain() == complex(math.inf, 0)
    assert fotf("1 + 2s^-0.5").dcgain().real == math.inf
    assert fotf("(s^0.5 + 4)/(2s^1.5 + 8s^0.5 + 2)")(0) == 2.0
    with pytest.raises(ParameterError, match="cancel"):
        fotf("(1 - exp(-s))/s").dcgain()


# --- poles and stability -------------------------------------------------------------------------
def test_poles_on_the_principal_sheet():
    # s^1.5 + 1 = 0 with w = s^0.5: w^3 = -1, w in {-1, e^(+-j pi/3)}; |arg w| < pi/2 keeps e^(+-j pi/3)
    p = fotf("1/(s^1.5+1)").poles()
    want = sorted([cmath.exp(2j * math.pi / 3), cmath.exp(-2j * math.pi / 3)], key=lambda z: z.imag)
    assert len(p) == 2
    assert np.allclose(sorted(p, key=lambda z: z.imag), want, atol=1e-12)
    assert fotf("1/(s^1.5+1)").is_stable()
    G = fotf("1/(s^1.5 - 1)")
    assert np.allclose(G.poles(), [1.0], atol=1e-12) and not G.is_stable()
    # zeros of (s^0.5 - 2)(s^0.5 + 3) = s + s^0.5 - 6: w = 2 -> s = 4 only
    assert np.allclose(fotf("s + s^0.5 - 6").zeros(), [4.0], atol=1e-12)
    with pytest.raises(ParameterError, match="not supported"):
        feedback(fotf("exp(-s)/s")).poles()


@pytest.mark.parametrize("tau, stable", [(0.5, True), (1.5, True), (1.56, True), (1.59, False), (2.0, False),
                                         (3.0, False)])
def test_delay_loop_stability_closed_form(tau, stable):
    # s + exp(-tau s) has all its zeros in Re s < 0 iff tau < pi/2 (classical result)
    T = feedback(fotf(f"exp(-{tau}s)/s"))
    assert T.has_loop_delay
    assert T.is_stable() is stable
    assert T.stability().method == "argument-principle (delays)"


@pytest.mark.parametrize("alpha", ["0.5", "0.8", "1.2", "1.5"])
def test_fo_delay_loop_stability_closed_form(alpha):
    # s^a + exp(-tau s): on the axis |w|^a = 1 -> w = 1, and a pi/2 = pi - tau: tau_c = pi (1 - a/2);
    # stable at tau = 0 (0 < a < 2), so stable iff tau < tau_c
    tau_c = math.pi * (1 - float(alpha) / 2)
    for f, stable in ((0.97, True), (1.03, False)):
        T = feedback(fotf(f"exp(-{round(f * tau_c, 6)}s)/s^{alpha}"))
        assert T.is_stable() is stable


@pytest.mark.parametrize("text, n_unstable", [
    # D = s (s + exp(-0.5 s)): the factor s puts a zero at the origin; s + exp(-tau s) with tau < pi/2
    # has none in Re s >= 0 (classical), so exactly one zero counts, the origin
    ("exp(-0.5s)/(s^2 + s*exp(-0.5s))", 1),
    # D = s^0.5 (s + exp(-0.5 s)): a fractional factor at the branch point counts once as well
    ("exp(-0.5s)/(s^1.5 + s^0.5*exp(-0.5s))", 1),
    # D = s (s + exp(-2 s)): tau = 2 > pi/2 adds the conjugate pair of s + exp(-2 s) in Re s > 0
    ("exp(-2s)/(s^2 + s*exp(-2s))", 3),
])
def test_delay_argument_principle_counts_the_zero_at_the_origin(text, n_unstable):
    from foanalysis.systems.roots import delay_argument_principle

    G = fotf(text)
    assert G.den.has_delay
    ap = delay_argument_principle(G.den)
    assert ap.zero_at_origin and not ap.on_axis
    assert ap.n_unstable == n_unstable and ap.stable is False
    st = G.stability()
    assert st.method == "argument-principle (delays)" and st.n_unstable == n_unstable and not st.stable
    with pytest.warns(DeprecationWarning):  # the dict it returned before still answers
        assert ap["n_unstable"] == n_unstable


def test_delay_argument_principle_and_the_pseudo_polynomial_test_agree_without_delays():
    # the one counting kernel: with all delays 0 the quasi-polynomial count is the FO one
    from foanalysis.systems.stability import argument_principle_test
    from foanalysis.systems.roots import delay_argument_principle

    for text in ("s^2.2 + 0.5s^0.9 + 1", "s^1.5 - 2s + 3", "s^3 + s^1.7 + 2s^0.5"):
        ref = argument_principle_test(text)
        got = delay_argument_principle(fotf("1", text).den)
        assert (got.n_unstable, got.stable, got.zero_at_origin) == (ref.n_unstable, ref.stable, ref.zero_at_origin)


def test_neutral_delay_loop_is_refused_not_guessed():
    # 1 + exp(-s) as the top-order part of D: s + s*exp(-s) + 1 is neutral
    T = feedback(fotf("s*exp(-s)/(s + 1)"))
    with pytest.raises(ParameterError, match="neutral"):
        T.is_stable()


# --- bad input ---------------------------------------------------------------------------------------
def test_zero_denominator_refused():
    with pytest.raises(ParameterError, match="zero system"):
        fotf("1", "0")
    with pytest.raises(ParameterError, match="zero system"):
        fotf("1", "s - s")
    with pytest.raises(ParameterError, match="identically zero"):
        fotf.from_terms(num=[(1, 0)], den=[])
    with pytest.raises(ParameterError, match="identically zero"):
        fotf.from_terms(num=[(1, 0)], den=[(1, 1), (-1, 1)])
    with pytest.raises(ParameterError, match="zero system"):
        fotf("s+1") / 0
    with pytest.raises(ParseError, match="non-zero divisor"):
        fotf("1/(s - s)")


@pytest.mark.parametrize("s", ["x", ["a", "b"], [1j, [2j, 3j]], {}])
def test_evaluation_at_non_numbers_is_a_parameter_error(s):
    with pytest.raises(ParameterError, match="s must be complex numbers, got"):
        fotf("1/(s+1)")(s)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_nan_inf_coefficients_refused(bad):
    G = fotf("1/(s+1)")
    with pytest.raises(ParameterError, match="finite"):
        fotf.from_terms(num=[(bad, 0)])
    with pytest.raises(ParameterError, match="finite"):
        fotf.from_terms(num=[(1, 0)], den=[(1, 1), (bad, 0)])
    with pytest.raises(ParameterError, match="finite"):
        fotf(bad)
    with pytest.raises(ParameterError, match="finite"):
        G * bad
    with pytest.raises(ParameterError, match="finite"):
        G + np.float64(bad)
    with pytest.raises(ParameterError, match="finite"):
        fotf.from_terms(num=[(1, bad)])  # an order
    with pytest.raises(ParameterError, match="finite"):
        fotf("1", "s+1", delay=bad)


def test_negative_delay_refused():
    with pytest.raises(ParameterError, match="delay must be >= 0"):
        fotf("1", "s + 1", delay=-0.1)
    with pytest.raises(ParameterError, match="delay must be >= 0"):
        fotf.from_terms(num=[(1, 0)], den=[(1, 1), (1, 0)], delay=-1)
    with pytest.raises(ParseError, match="prediction"):
        fotf("exp(+0.1s)/(s+1)")


@pytest.mark.parametrize("bad", [1j, 1 + 2j, np.complex128(1.0)])
def test_complex_coefficient_refused(bad):
    G = fotf("1/(s+1)")
    with pytest.raises(ParameterError, match="real"):
        fotf(bad)
    with pytest.raises(ParameterError, match="real"):
        G * bad
    with pytest.raises(ParameterError, match="real"):
        bad + G
    with pytest.raises(ParameterError, match="real number"):
        fotf.from_terms(num=[(bad, 0)])


def test_other_bad_input():
    G = fotf("1/(s+1)")
    with pytest.raises(ParameterError, match="sign must be"):
        feedback(G, 1, sign=0)
    with pytest.raises(ParameterError, match="pairs"):
        fotf.from_terms(num=[(1, 2, 3)])
    with pytest.raises(ParameterError, match="order must be in"):
        fotf.from_terms(num=[(1, 1000.5)])
    with pytest.raises(ParameterError, match="at least one"):
        series()
    with pytest.raises(TypeError):
        G * [1, 2]
    with pytest.raises(TypeError):
        G + True


def test_python_control_plots_draw_the_exact_response():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    G = fotf("2*exp(-0.3s)/(1.5s^0.8 + 1)")
    w = np.logspace(-2, 1, 60)
    frd = G.frequency_response(w)
    want = np.array([complex(SYSTEMS["2*exp(-0.3s)/(1.5s^0.8 + 1)"](J * M(float(x)))) for x in w])
    try:
        cp = control.bode_plot(frd, dB=False, deg=True)
        line = cp.axes[0, 0].get_lines()[0]
        assert np.allclose(line.get_xdata(), w) and np.allclose(line.get_ydata(), np.abs(want), rtol=1e-12)
        plt.close("all")
        cp = control.nyquist_plot(frd)
        assert cp.lines.size >= 1
        plt.close("all")
    finally:
        plt.close("all")


def test_overflowing_products_are_refused():
    with pytest.raises(ParseError, match="finite"):
        fotf("1e200s*1e200")
    with pytest.raises(ParameterError, match="finite"):
        fotf("1e200*s") * fotf("1e200*s")


def test_underflowing_products_are_refused():
    with pytest.raises(ParseError, match="underflow"):
        fotf("1e-200s*1e-200")
    with pytest.raises(ParameterError, match="underflow"):
        fotf("1e-200*s") * fotf("1e-200*s")


def test_prediction_by_division_error_has_a_position():
    with pytest.raises(ParseError, match=r"position \d+"):
        fotf("1/exp(-s)")

"""Time responses of high-order systems: every method against closed forms, at the scheme's order.

Oracles: ``1 - e^-t sum_{j<k} t^j/j!`` for ``1/(s+1)^k``; partial fractions at 40 digits (mpmath) from
poles chosen by hand or at random; mpmath's Talbot inverse Laplace transform at 30 digits for FO
systems.  None of them uses the code under test.
"""
import warnings

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from foanalysis.errors import AccuracyWarning, StabilityWarning
from foanalysis.systems import fotf

STEPPING = {"gl": 1, "lubich1": 1, "lubich2": 2, "lubich3": 3}
FLOOR = 1e-11  # round-off floor of the sectioned schemes on these grids (measured 4e-13 .. 8e-11)


def repeated_pole_step(k, t):
    """Step response of 1/(s+1)^k: the Erlang distribution function, 1 - e^-t sum_{j<k} t^j/j!."""
    return np.array([float(1 - mp.exp(-x) * mp.fsum(mp.mpf(x) ** j / mp.factorial(j) for j in range(k)))
                     for x in t])


def partial_fraction_step(poles, gain, t):
    """Step response of gain / prod (s - p_i) (distinct poles) by residues at 40 digits."""
    with mp.workdps(40):
        ps = [mp.mpc(p) for p in poles]
        d0 = mp.fprod(-p for p in ps)
        out = []
        for x in t:
            y = gain / d0
            for i, p in enumerate(ps):
                dp = mp.fprod(p - q for j, q in enumerate(ps) if j != i)
                y += gain * mp.exp(p * x) / (p * dp)
            out.append(float(mp.re(y)))
    return np.array(out)


def grid(dt, t_end):
    return np.arange(round(t_end / dt) + 1) * dt


def _errors(g, ref_of_t, method, dts, t_end):
    out = []
    for dt in dts:
        t = grid(dt, t_end)
        probe = np.unique(np.linspace(0, t.size - 1, 41).round().astype(int))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            y = g.step_response(t, method=method).y
        out.append(float(np.max(np.abs(y[probe] - ref_of_t(t[probe])))))
    return out


def _check_order(errs, p, label):
    # each tenfold smaller step divides the error by ~10^p, until the round-off floor
    for (e1, e2) in zip(errs, errs[1:]):
        assert e2 < max(FLOOR, 2.0 * e1 / 10.0**p), f"{label}: errors {errs} do not fall at order {p}"
    assert errs[0] < 0.1, f"{label}: {errs}"


@pytest.mark.parametrize("k", range(1, 21))
@pytest.mark.parametrize("method", STEPPING)
def test_repeated_pole_every_method_converges_at_its_order(k, method):
    # the expanded form gave 19.88 for k = 6 at dt = 1e-3 (truth 0.384) and 1e152 with lubich3
    errs = _errors(fotf(f"1/(s+1)^{k}"), lambda t: repeated_pole_step(k, t), method, (1e-1, 1e-2, 1e-3), 5.0)
    _check_order(errs, STEPPING[method], f"1/(s+1)^{k} {method}")


@pytest.mark.parametrize("k", [6, 20])
def test_small_steps_do_not_degrade(k):
    # dt = 1e-4: 5e4 samples; the second- and third-order schemes sit at their round-off floor
    t = grid(1e-4, 5.0)
    probe = np.arange(0, t.size, 2500)
    ref = repeated_pole_step(k, t[probe])
    for method, bound in (("gl", 5e-5), ("lubich2", 1e-9), ("lubich3", 2e-10)):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            y = fotf(f"1/(s+1)^{k}").step_response(t, method=method).y
        assert np.max(np.abs(y[probe] - ref)) < bound, method


def test_products_of_distinct_and_lightly_damped_poles():
    cases = [
        ([-1, -2, -3, -4, -5, -6], "1/((s+1)*(s+2)*(s+3)*(s+4)*(s+5)*(s+6))", None),
        ([-0.05 + 1j, -0.05 - 1j, -0.1 + 2j, -0.1 - 2j, -0.15 + 3j, -0.15 - 3j],
         "1/((s^2+0.1s+1.0025)*(s^2+0.2s+4.01)*(s^2+0.3s+9.0225))", None),
    ]
    for poles, text, _ in cases:
        g = fotf(text)
        gain = float(np.real(np.prod([-p for p in poles])) * np.real(g.dcgain()))
        for method, p in STEPPING.items():
            errs = _errors(g, lambda t: partial_fraction_step(poles, gain, t), method, (1e-1, 1e-2, 1e-3), 10.0)
            _check_order(errs, p, f"{text} {method}")


FO_CASES = [
    ("1/(s^0.5+1)^4", lambda s: (mp.sqrt(s) + 1) ** 4),
    ("1/((s^1.5+1)*(s^1.5+2)*(s^1.5+0.5))", lambda s: (s ** mp.mpf(1.5) + 1) * (s ** mp.mpf(1.5) + 2) * (s ** mp.mpf(1.5) + 0.5)),
    ("1/(s^0.8+1)^5", lambda s: (s ** mp.mpf(0.8) + 1) ** 5),
]


@pytest.mark.parametrize("text, den", FO_CASES, ids=[c[0] for c in FO_CASES])
def test_fo_sectioned_systems_against_talbot(text, den):
    times = [0.5, 1.0, 2.0, 4.0]
    with mp.workdps(30):
        ref = np.array([float(mp.invertlaplace(lambda s: 1 / (s * den(s)), x, method="talbot")) for x in times])
    g = fotf(text)
    for method, p in STEPPING.items():
        errs = []
        for dt in (1e-1, 1e-2, 1e-3):
            t = grid(dt, 4.0)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", AccuracyWarning)
                y = g.step_response(t, method=method).y
            errs.append(float(np.max(np.abs(y[[round(x / dt) for x in times]] - ref))))
        _check_order(errs, p, f"{text} {method}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        r = g.step_response(np.array(times), method="exact")
    assert np.max(np.abs(r.y - ref)) < 1e-10


@settings(max_examples=12, deadline=None)
@given(st.lists(st.tuples(st.floats(0.2, 3.0), st.floats(0.0, 3.0)), min_size=1, max_size=5),
       st.sampled_from(sorted(STEPPING)))
def test_random_stable_systems_against_partial_fractions(pairs, method):
    # up to degree 10: each (a, b) a real pole -a (b < 0.5) or the pair -a +- i b
    poles = []
    for a, b in pairs:
        poles += [complex(-a, 0)] if b < 0.5 else [complex(-a, b), complex(-a, -b)]
    spread = min((abs(p - q) for i, p in enumerate(poles) for q in poles[i + 1:]), default=1.0)
    if spread < 0.05:  # partial fractions of nearly repeated poles are the oracle's weak spot
        return
    coefs = np.real(np.poly(poles))
    text = "1/(" + " + ".join(f"{float(c)!r}*s^{len(coefs) - 1 - i}" for i, c in enumerate(coefs)) + ")"
    g = fotf(text)
    t = grid(1e-3, 4.0)
    probe = np.arange(0, t.size, 400)
    ref = partial_fraction_step(poles, 1.0, t[probe])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        r = g.step_response(t, method=method)
    err = np.max(np.abs(r.y[probe] - ref))
    assert err < {1: 5e-2, 2: 1e-4, 3: 1e-6}[STEPPING[method]] * max(1.0, np.max(np.abs(ref)))
    # the step-doubling estimate is an upper estimate of the error of y_dt
    assert err <= 1.5 * np.max(r.error_estimate) + FLOOR


@pytest.mark.parametrize("k", [1, 2, 3, 5, 6, 8, 12, 16, 20])
def test_exact_method_on_repeated_poles(k):
    t = np.array([0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 40.0])
    r = fotf(f"1/(s+1)^{k}").step_response(t, method="exact")
    err = np.max(np.abs(r.y - repeated_pole_step(k, t)))
    assert err < 1e-9 and err <= np.max(r.error_estimate) + 1e-13


@pytest.mark.parametrize("k", [32, 64])
def test_exact_method_is_right_or_says_so(k):
    # at 64-fold poles the Laurent sums carry 1.25^63 of their round-off: the result is then
    # flagged and warned about, never a silent number
    t = np.array([0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 40.0])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = fotf(f"1/(s+1)^{k}").step_response(t, method="exact")
    err = np.max(np.abs(r.y - repeated_pole_step(k, t)))
    warned = any(issubclass(w.category, AccuracyWarning) for w in caught)
    assert (err < 1e-8 and r.within_tol) or (not r.within_tol and warned), (err, r.within_tol)


def test_auto_chooses_exact_or_a_high_order_scheme_and_says_which():
    t = grid(1e-2, 10.0)
    r6 = fotf("1/(s+1)^6").step_response(t)
    assert r6.method == "exact" and r6.method_choice.startswith("auto: exact") and r6.within_tol
    assert np.max(np.abs(r6.y - repeated_pole_step(6, t))) < 1e-10
    r20 = fotf("1/(s+1)^20").step_response(t)
    assert np.max(np.abs(r20.y - repeated_pole_step(20, t))) < 1e-8
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        r64 = fotf("1/(s+1)^64").step_response(t)  # the exact method cannot: the scheme takes over
    assert r64.method == "lubich3" and "exact: error estimate" in r64.method_choice
    # a forced response has no exact method: the third-order scheme with its estimate
    u = np.sin(t)
    rf = fotf("1/(s+1)^3").forced_response(t, u)
    assert rf.method == "lubich3" and rf.error_estimate is not None


def test_tol_chooses_the_step():
    t = grid(0.1, 5.0)
    g = fotf("1/(s+1)^6")
    with pytest.warns(AccuracyWarning):
        coarse = g.step_response(t, method="lubich2")
    fine = g.step_response(t, method="lubich2", tol=1e-8)
    ref = repeated_pole_step(6, t)
    assert not coarse.within_tol and fine.within_tol and "chosen by tol" in fine.scheme
    assert np.max(np.abs(fine.y - ref)) < 1e-8 < np.max(np.abs(coarse.y - ref))


def test_old_num_den_path_carries_an_estimate_and_keeps_its_nan_flag():
    from foanalysis.time.gl import step_response

    with pytest.warns(AccuracyWarning):
        r = step_response("1", "s^6 + 6s^5 + 15s^4 + 20s^3 + 15s^2 + 6s + 1", 10.0, 1e-3)
    assert abs(r.y[-1] - repeated_pole_step(6, [10.0])[0]) < 1e-3  # 4.4e6 before the sections
    assert r.error_estimate is not None and r.within_tol is False
    with pytest.warns(StabilityWarning, match="overflows double precision"):
        bad = step_response("1", "s^2 - 1", 1000.0, 1e-2)
    assert bad.overflow_at is not None and bad.error_estimate is None


def test_incommensurate_systems_use_the_expanded_form_and_say_so():
    from foanalysis.systems.fopoly import parse_fo_poly
    from foanalysis.time.sections import realise

    real = realise(parse_fo_poly("1"), parse_fo_poly("s^1.798 + 44 s + 8000"))
    assert not real.sectioned and "expanded form (degree 899" in real.describe()
    real = realise(parse_fo_poly("1"), parse_fo_poly("s^3 + 3s^2 + 3s + 1"))
    assert real.sectioned and real.describe() == "3 first-order recursion(s) in s"


@pytest.mark.parametrize("alpha", [1.3, 1.9, 2.0])
@pytest.mark.parametrize("dt, bound", [(4e-3, 1e-11), (1e-4, 2e-9)])
def test_online_kernel_laws_are_well_conditioned_in_expanded_form(alpha, dt, bound):
    # The one online kernel runs the paper's impedance laws m_d s^alpha + b_d s + k_d from their
    # expanded sequence, sample by sample (no cascade: the simulator steps one sample at a time).
    # Checked here against the sectioned realisation, at the simulator's dt and 40 times finer,
    # k_d = b_d^2 / (4 m_d) included (a double root at alpha = 2, the critically damped case).
    from foanalysis.systems.fopoly import FOPoly
    from foanalysis.time.online import OnlineToeplitz, system_sequence
    from foanalysis.time.sections import realise, solve_realisation

    n = 2000
    den = FOPoly.from_terms([(alpha, 1.0), (1, 44.0), (0, 484.0)])
    for scheme in ("gl", "lubich2", "lubich3"):
        kernel = OnlineToeplitz(system_sequence([(1.0, alpha), (44.0, 1.0), (484.0, 0.0)], n, dt, scheme)[0], n)
        online = np.array([kernel.solve(1.0)[0] for _ in range(n)])
        sectioned = solve_realisation(realise(FOPoly.from_terms([(0, 1.0)]), den), np.ones(n), dt, scheme)
        assert np.max(np.abs(online - sectioned)) <= bound * np.max(np.abs(sectioned)), scheme


# review findings of the sectioned stepping and the estimates, each against its oracle
def test_zero_where_the_scheme_factor_has_no_constant_term():
    # (s - 100)/(s + 1)^2 at dt = 0.01: the GL factor 1/dt - z vanishes (a one-step shift, not a
    # root at 0); it raised "overflows" before. Oracle: partial fractions by hand,
    # y = -100 + e^-t (100 + 101 t)
    t = grid(1e-3, 5.0)
    ref = -100.0 + np.exp(-t) * (100.0 + 101.0 * t)
    for method, p in STEPPING.items():
        errs = []
        for dt in (1e-2, 1e-3):
            tt = grid(dt, 5.0)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", AccuracyWarning)
                y = fotf("(s-100)/(s+1)^2").step_response(tt, method=method).y
            at = np.arange(0, tt.size, round(0.1 / dt))  # t = 0, 0.1, ..., 5 on both grids
            errs.append(np.max(np.abs(y[at] - (-100.0 + np.exp(-tt[at]) * (100.0 + 101.0 * tt[at])))))
        assert errs[1] < 2.0 * errs[0] / 10.0**p + FLOOR, (method, errs)
    assert ref[-1] < 0


def test_estimate_where_the_doubled_step_cannot_hold_the_delay():
    # 15 steps of 0.02 s: 2 dt cannot hold it, the half step can; tol= then chooses the step
    t = np.arange(251) * 0.02
    r = fotf("exp(-0.3s)/(s+1)^4").step_response(t, method="lubich3", tol=1e-7)
    tau = np.clip(t - 0.3, 0.0, None)
    ref = 1 - np.exp(-tau) * (1 + tau + tau**2 / 2 + tau**3 / 6)
    assert r.error_estimate is not None and r.within_tol
    assert np.max(np.abs(r.y - ref)) < 1e-7


def test_fractional_numerator_over_a_real_pole_is_exact_and_not_flagged():
    # s^0.5/(s+1): the pole s = -1 sits on the cut of s^0.5, which the contour takes
    t = np.array([0.5, 1.0, 2.0, 4.0])
    with mp.workdps(30):
        ref = np.array([float(mp.invertlaplace(lambda s: mp.sqrt(s) / (s * (s + 1)), x, method="talbot")) for x in t])
    r = fotf("s^0.5/(s+1)").step_response(t, method="exact")
    assert np.max(np.abs(r.y - ref)) < 1e-12 and r.within_tol


def test_auto_keeps_the_exact_result_when_its_estimate_is_the_smaller():
    t = grid(1e-2, 5.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        r = fotf("1/s^2").step_response(t)
    assert r.method == "exact" and np.max(np.abs(r.y - t**2 / 2)) < 1e-10


def test_a_zero_on_the_axis_grid_is_marginal_not_a_crash():
    # 1/(s^2+1)^3: its argument principle met the zero exactly (NaN phase); the GL response runs
    with pytest.warns(StabilityWarning):
        r = fotf("1/(s^2+1)^3").step_response(grid(1e-2, 5.0), method="gl")
    assert np.all(np.isfinite(r.y))


ONLINE = [("1", "(s+1)^12"), ("s - 100", "s^2 + 2s + 1"), ("s^2 + s + 4", "(s+1)^3*(s+2)"), ("1", "(s^0.8+1)^5"),
          ("s^0.5 + 2", "s^1.5 + 3 s^0.5 + 1"), ("s^0.5 + 3", "s^0.5 + 1"), ("1", "s^1.798 + 44 s + 8000"),
          # review: biproper with an order of den alone (Lubich's feedthrough split), a complex zero on
          # real-pole sections, a zero without a pole of its own
          ("s^0.5", "s^0.5 + 1"), ("s^2 + 1", "s^2 + 3s + 2"), ("s + 1", "s^1.5 + 6 s + 11 s^0.5 + 6"),
          ("s^1.5 + 0.01 s + 0.0004 s^0.5 + 0.000004", "s^1.5 + 0.12 s + 0.0022 s^0.5 + 0.00002")]


@pytest.mark.parametrize("num, den", ONLINE, ids=[f"({a})/({b})" for a, b in ONLINE])
def test_online_system_steps_the_offline_scheme_sample_by_sample(num, den):
    # the one online kernel on the sectioned realisation: the offline response to round-off,
    # integer (first-order recursions), fractional (sections) and expanded (degree 899) alike;
    # the offline response is itself checked against closed forms above
    from foanalysis.time.online import OnlineSystem

    g = fotf(f"({num})/({den})")
    t = grid(1e-2, 3.0)
    u = np.cos(t) + 0.5
    for scheme in ("gl", "lubich2", "lubich3"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            off = g.forced_response(t, u, method=scheme).y
        sysn = OnlineSystem(g.num.to_fopoly(), g.den.to_fopoly(), 1e-2, t.size, scheme=scheme)
        on = np.array([sysn.step(x) for x in u])
        # round-off apart: the sections' own, or the bound of an expanded form judged well conditioned
        bound = 1e-11 + 10 * (getattr(getattr(sysn, "real", None), "roundoff", None) or 0.0)
        assert np.max(np.abs(on - off)) <= bound * max(1.0, np.max(np.abs(off))), scheme


def test_well_conditioned_fractional_systems_keep_the_expanded_form_and_agree_with_the_sections():
    # one solve instead of 22 for 0.8 s^2.2 + 0.5 s^0.9 + 1 (q = 1/10) where the expanded form is
    # well conditioned at the step; the clustered (s^0.8+1)^5 from dt = 1e-3 down
    from foanalysis.systems.fopoly import parse_fo_poly
    from foanalysis.time.sections import realise, solve_realisation

    one = parse_fo_poly("1")
    den = parse_fo_poly("0.8s^2.2 + 0.5s^0.9 + 1")
    for dt in (1e-2, 1e-3, 1e-4):
        chosen = realise(one, den, dt=dt, scheme="gl")
        assert not chosen.sectioned and chosen.roundoff < 0.1 * dt
        u = np.ones(2001)
        a = solve_realisation(chosen, u, dt, "gl")
        b = solve_realisation(realise(one, den), u, dt, "gl")
        assert np.max(np.abs(a - b)) <= chosen.roundoff * np.max(np.abs(b))
    assert realise(one, den, dt=1e-3, scheme="lubich3").sectioned  # 2e-7 against BDF3's 1e-9 errors
    clustered = parse_fo_poly("s^4 + 5s^3.2 + 10s^2.4 + 10s^1.6 + 5s^0.8 + 1")
    assert all(realise(one, clustered, dt=dt, scheme="gl").sectioned for dt in (1e-3, 1e-4))
    assert not realise(one, clustered, dt=1e-2, scheme="gl").sectioned  # 5e-9 against GL's 1e-3: kept


def test_stiff_systems_are_sectioned_by_their_slow_poles():
    # (s^0.8+1)^3 (s^0.8+100): the fast pole must not buy the expanded form for the slow cluster
    # (BDF3 at dt = 1e-3 was 9.6e-7 off with it, 7.8e-9 sectioned); oracle: the exact method
    g = fotf("1/(s^3.2 + 103 s^2.4 + 303 s^1.6 + 301 s^0.8 + 100)")
    t = grid(1e-3, 10.0)
    ref = g.step_response(t[::500], method="exact").y
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        y = g.step_response(t, method="lubich3").y
    assert np.max(np.abs(y[::500] - ref)) < 2e-8 * np.max(np.abs(ref))

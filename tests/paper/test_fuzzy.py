"""Fuzzy scheduler of Sec. 3.4 / Table 1: memberships and rule firing by hand, inference against
scikit-fuzzy, bounds and symmetries of Table 1."""
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from foanalysis.errors import ParameterError
from foanalysis.paper.simulation.fuzzy import CENTRES, LABELS, RULE_TABLE, FuzzyScheduler, memberships

# Table 1 of the paper, retyped from the print row by row (e_f NB..PB; columns de_f NB..PB).
PRINTED = """NB NB NM PM NM NB NB
NB NB NM PM NM NB NB
NM NM NS PS NS NM NM
NM ZO PM PB PM ZO NM
NM NM NS PS NS NM NM
NB NB NM PM NM NB NB
NB NB NM PM NM NB NB"""


def test_rule_table_is_table_1_as_printed():
    assert [list(r) for r in RULE_TABLE] == [row.split() for row in PRINTED.splitlines()]
    assert len(LABELS) == 7 and sum(len(r) for r in RULE_TABLE) == 49


@pytest.mark.parametrize("x, expected", [
    (0.0, {"ZO": 1.0}),
    (5.0, {"PS": 0.5, "PM": 0.5}),
    (-10.0, {"NB": 1.0}),
    (-25.0, {"NB": 1.0}),          # clipped to the universe: NB acts as a shoulder
    (1.0, {"ZO": 0.7, "PS": 0.3}),  # 1 - 1/(10/3) and 1 - (10/3 - 1)/(10/3)
    (-8.0, {"NB": 0.4, "NM": 0.6}),
])
def test_memberships_by_hand(x, expected):
    mu = memberships(x)
    want = np.array([expected.get(lab, 0.0) for lab in LABELS])
    np.testing.assert_allclose(mu, want, atol=1e-12)


def test_rule_firing_by_hand():
    # e_f = 0 (ZO = 1), de_f at x = 5 (PS = PM = 0.5): rules (ZO,PS) -> PM and (ZO,PM) -> ZO fire at 0.5
    s = FuzzyScheduler(0.05, X_ef=30.0, X_def=300.0)
    w = s.firing(0.0, 150.0)
    fired = {(LABELS[i], LABELS[j]): round(float(w[i, j]), 12) for i, j in zip(*np.nonzero(w > 1e-12))}
    assert fired == {("ZO", "PS"): 0.5, ("ZO", "PM"): 0.5}
    # centroid of two equal clipped triangles centred at 0 (ZO) and 20/3 (PM): 10/3
    assert s.crisp(0.0, 150.0) == pytest.approx(10.0 / 3.0, abs=1e-3)  # 20/3 falls between grid points
    assert s(0.0, 150.0) == pytest.approx(0.05 * (10.0 / 3.0 + 10.0) / 20.0, abs=1e-5)
    # eq. 21 as printed: weights (ZO=1)*(PS=0.5) and (ZO=1)*(PM=0.5), output centres 20/3 (PM) and 0 (ZO)
    ws = FuzzyScheduler(0.05, defuzz="weighted")
    assert ws.crisp(0.0, 150.0) == pytest.approx(10.0 / 3.0, abs=1e-12)


@pytest.mark.parametrize("x, dx, fired, by_hand", [
    # x = 1: ZO 0.7, PS 0.3; dx = -8: NB 0.4, NM 0.6.  Table 1: (ZO,NB) -> NM, (ZO,NM) -> ZO,
    # (PS,NB) -> NM, (PS,NM) -> NM.  Eq. 21: (0.28 + 0.12 + 0.18) (-20/3) / 1 = -58/15
    # (the min t-norm would give (0.4 + 0.3 + 0.3) (-20/3) / 1.6 = -25/6).
    (1.0, -8.0, {("ZO", "NB"): 0.28, ("ZO", "NM"): 0.42, ("PS", "NB"): 0.12, ("PS", "NM"): 0.18}, -58.0 / 15.0),
    # x = 1: ZO 0.7, PS 0.3; dx = 2: ZO 0.4, PS 0.6.  (ZO,ZO) -> PB 10, (ZO,PS) -> PM 20/3,
    # (PS,ZO) -> PS 10/3, (PS,PS) -> NS -10/3: 0.28*10 + 0.42*20/3 + 0.12*10/3 - 0.18*10/3 = 5.4
    # (min: (0.4*10 + 0.6*20/3 + 0.3*10/3 - 0.3*10/3) / 1.6 = 5).
    (1.0, 2.0, {("ZO", "ZO"): 0.28, ("ZO", "PS"): 0.42, ("PS", "ZO"): 0.12, ("PS", "PS"): 0.18}, 5.4),
])
def test_weighted_rule_eq21_with_fractional_grades_by_hand(x, dx, fired, by_hand):
    s = FuzzyScheduler(0.05, X_ef=10.0, X_def=10.0, defuzz="weighted")  # inputs are fuzzy-universe values
    w = s.firing(x, dx)
    got = {(LABELS[i], LABELS[j]): round(float(w[i, j]), 12) for i, j in zip(*np.nonzero(w > 1e-12))}
    assert got == pytest.approx(fired, abs=1e-12)
    assert s.crisp(x, dx) == pytest.approx(by_hand, abs=1e-12)
    assert s(x, dx) == pytest.approx(0.05 * (by_hand + 10.0) / 20.0, abs=1e-14)  # eq. 22-23, affine map


def test_single_rule_centroid_closed_form():
    # ZO x ZO fires PB alone at 1: the PB set on [20/3, 10] is a right triangle, centroid 10 - (10/3)/3
    s = FuzzyScheduler(1.0)
    assert s.crisp(0.0, 0.0) == pytest.approx(10.0 - 10.0 / 9.0, abs=1e-3)
    assert FuzzyScheduler(1.0, defuzz="weighted")(0.0, 0.0) == pytest.approx(1.0)


def test_sigma_min_lifts_the_bottom_of_the_schedule_affinely():
    # by hand: ZO x ZO fires PB alone, centroid 80/9 on [-10, 10] -> (80/9 + 10)/20 = 17/18 of the range;
    # NB x ZO (e_f = -X_ef) fires PM alone, centroid 20/3 -> 5/6 of the range; both mapped onto [lo, hi]
    lo, hi = 0.01, 0.05
    s = FuzzyScheduler(hi, sigma_min=lo)
    assert s(0.0, 0.0) == pytest.approx(lo + (hi - lo) * 17.0 / 18.0, abs=1e-4 * (hi - lo))
    assert s(-30.0, 0.0) == pytest.approx(lo + (hi - lo) * 5.0 / 6.0, abs=1e-4 * (hi - lo))
    grid = np.linspace(-60.0, 60.0, 25)
    out = s(grid[:, None], 10 * grid[None, :])
    assert out.min() >= lo and out.max() <= hi
    # sigma_min = 0 is the scheduler of before (exactly)
    np.testing.assert_array_equal(FuzzyScheduler(hi, sigma_min=0.0)(grid, grid), FuzzyScheduler(hi)(grid, grid))


def _skfuzzy_centroid(x, dx, n_grid=201):
    import skfuzzy as fuzz

    u = np.linspace(-10.0, 10.0, n_grid)
    mfs = [fuzz.trimf(u, [c - 10.0 / 3.0, c, c + 10.0 / 3.0]) for c in CENTRES]
    xe, xd = np.clip(x, -10, 10), np.clip(dx, -10, 10)
    # input grades from skfuzzy's trimf at the crisp input (interp_membership would interpolate the
    # sampled sets and cut their peaks, which lie between grid points)
    abc = [[c - 10.0 / 3.0, c, c + 10.0 / 3.0] for c in CENTRES]
    mu_e = [float(fuzz.trimf(np.array([xe]), p)[0]) for p in abc]
    mu_d = [float(fuzz.trimf(np.array([xd]), p)[0]) for p in abc]
    agg = np.zeros_like(u)
    for i in range(7):
        for j in range(7):
            strength = min(mu_e[i], mu_d[j])
            out = mfs[LABELS.index(RULE_TABLE[i][j])]
            agg = np.fmax(agg, np.fmin(strength, out))
    return fuzz.defuzz(u, agg, "centroid")


@settings(max_examples=40, deadline=None)
@given(st.floats(-12, 12), st.floats(-12, 12))
def test_centroid_matches_scikit_fuzzy(x, dx):
    s = FuzzyScheduler(0.05, X_ef=10.0, X_def=10.0)  # unit scaling: inputs are fuzzy-universe values
    assert s.crisp(x, dx) == pytest.approx(_skfuzzy_centroid(x, dx), abs=1e-6)


@settings(max_examples=60, deadline=None)
@given(st.floats(-200, 200), st.floats(-5000, 5000), st.sampled_from(["centroid", "weighted"]))
def test_sigma_in_range_and_table_symmetry(e, de, defuzz):
    s = FuzzyScheduler(0.05, defuzz=defuzz)
    v = s(e, de)
    assert 0.0 <= v <= 0.05
    # Table 1 is symmetric under e_f -> -e_f (rows) and de_f -> -de_f (columns)
    assert s(-e, de) == pytest.approx(v, abs=1e-12)
    assert s(e, -de) == pytest.approx(v, abs=1e-12)


def test_vectorised_equals_scalar():
    s = FuzzyScheduler(0.05)
    e = np.array([-30.0, -3.0, 0.0, 7.5, 40.0])
    d = np.array([300.0, -20.0, 0.0, 100.0, -900.0])
    np.testing.assert_allclose(s(e, d), [s(a, b) for a, b in zip(e, d)], rtol=0, atol=1e-15)


@pytest.mark.parametrize("kwargs, match", [
    ({"sigma_max": -0.1}, r"sigma_max must be in \[0, inf\), got -0.1"),
    ({"sigma_max": 0.05, "X_ef": 0.0}, r"X_ef must be in \(0, inf\), got 0"),
    ({"sigma_max": 0.05, "defuzz": "mom"}, r"defuzz must be one of centroid, weighted, got 'mom'"),
    ({"sigma_max": 0.05, "n_grid": 2}, r"n_grid must be an integer in \[3, inf\], got 2"),
    ({"sigma_max": 0.05, "sigma_min": 0.06}, r"sigma_min must be in \[0, sigma_max=0.05\], got 0.06"),
    ({"sigma_max": 0.05, "sigma_min": -0.01}, r"sigma_min must be in \[0, inf\), got -0.01"),
])
def test_bad_input(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        FuzzyScheduler(**kwargs)

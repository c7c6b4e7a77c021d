"""Multiple poles of FO systems as one kernel (issue 22, the cost criterion): right, and as right as before.

``numpy.roots`` splits an m-fold root of the polynomial in ``lambda = s^q`` into m roots ``eps^(1/m)``
apart; :func:`foanalysis.time.sections.multiple_roots` recognises the cluster as one root, and the
cascade solves for one section kernel and convolves.  Oracles, none of them the code under test:
``1 - e^-t sum_{j<k} t^j/j!`` for ``1/(s+1)^k``; the Prabhakar function for ``1/(s^q+1)^k``
(``t^(qk) E^k_{q,qk+1}(-t^q)``, its series at 40 digits), itself checked against mpmath's Talbot
inversion; and the O(N^2) recursion ``recursive_solve`` on the exact roots as the reference of the same
discrete scheme.
"""
import mpmath as mp
import numpy as np
import pytest

from foanalysis.systems import fotf
from foanalysis.time import convolution, sections
from foanalysis.time.convolution import recursive_solve
from foanalysis.time.sections import multiple_roots, realise, solve_realisation
from foanalysis.time.weights import system_sequence


def prabhakar_step(q, k, t):
    """Step response of 1/(s^q+1)^k: t^(qk) E^k_{q,qk+1}(-t^q), the Prabhakar series at 40 digits."""
    out = []
    with mp.workdps(40):
        qm = mp.mpf(q)
        for x in t:
            z = -mp.mpf(x) ** qm
            s = mp.nsum(lambda j: mp.rf(k, j) / mp.factorial(j) / mp.gamma(qm * j + qm * k + 1) * z ** j, [0, mp.inf])
            out.append(float(mp.mpf(x) ** (qm * k) * s))
    return np.array(out)


def reference(q, poles, zeros, n, dt, scheme, f):
    """The scheme of prod (lambda - z) / prod (lambda - p) on f by the O(N^2) recursion, one section per root."""
    W = system_sequence([(1.0, q)], n, dt, scheme)[0].astype(complex)
    y = np.asarray(f, dtype=complex)
    for z in zeros:
        B = W.copy()
        B[0] -= z
        y = np.convolve(B, y)[:n]
    for p in poles:
        A = W.copy()
        A[0] -= p
        y = recursive_solve(A / A[0], y / A[0])
    return y.real


def rhs(n, scheme):
    """The right-hand side the schemes step for a unit step (Lubich: the starting correction)."""
    from foanalysis.time.lubich import STARTING_CORRECTION

    f = np.ones(n)
    if scheme != "gl":
        for j, a in enumerate(STARTING_CORRECTION[int(scheme[-1])], start=1):
            f[j - 1] += a
    return f


def realisation(text):
    g = fotf(text)
    return realise(g.num.to_fopoly(), g.den.to_fopoly())


# --- recognising multiple roots -----------------------------------------------------------------

@pytest.mark.parametrize("roots", [[-1.0] * 2, [-1.0] * 5, [-1.0] * 12, [-0.3] * 3, [-7.0] * 4 + [-1.0] * 4,
                                   [-0.5 + 1j] * 3 + [-0.5 - 1j] * 3 + [-2.0], [-1e-8] * 3, [-1.0] * 2 + [-1.001]],
                         ids=["double", "5-fold", "12-fold", "rounded coefficients", "two 4-fold", "complex 3-fold",
                              "small scale", "double next to a simple root"])
def test_a_true_multiple_root_is_merged(roots):
    coef = np.real(np.poly(roots))  # rounded coefficients: no longer an exact multiple root, to round-off one
    split = np.roots(coef)
    got = multiple_roots(coef, split)
    want = np.array(roots, dtype=complex)
    # every multiple root comes back as exactly equal values, each within round-off of the true root
    for r in set(roots):
        m = roots.count(r)
        near = got[np.argsort(np.abs(got - r))[:m]]
        if m > 1:
            assert np.all(near == near[0]), (r, near)
        assert abs(near[0] - r) <= 1e-9 * abs(r), (r, near[0])
    assert np.array_equal(np.sort_complex(got), np.sort_complex(got.conj()))
    assert got.size == want.size


@pytest.mark.parametrize("roots", [[-1.0, -1.01], [-1.0, -1.0 - 1e-5], [-1e-8, -1.01e-8], [-1.0, -1.5, -2.0],
                                   [-1.0 + 1e-3j, -1.0 - 1e-3j]],
                         ids=["1% apart", "1e-5 apart", "1% apart at 1e-8", "distinct", "close pair"])
def test_distinct_close_roots_are_not_merged(roots):
    coef = np.real(np.poly(roots))
    got = multiple_roots(coef, np.roots(coef))
    assert np.unique(got).size == len(roots)
    for r in roots:
        assert np.min(np.abs(got - r)) <= 1e-6 * abs(r)


def test_fo_multiple_pole_realised_as_equal_sections_and_one_solve(monkeypatch):
    # the solves' path, kept where the contour kernel does not apply (tests/time/test_sections_contour_22.py)
    monkeypatch.setattr(sections, "contour_applies", lambda *a: False)
    real = realisation("1/(s^0.8+1)^5")
    assert real.sectioned and np.all(real.poles == real.poles[0]) and abs(real.poles[0] + 1.0) < 1e-14
    calls = []
    solve = convolution.toeplitz_solve
    monkeypatch.setattr(convolution, "toeplitz_solve", lambda A, r: calls.append(1) or solve(A, r))
    y = solve_realisation(real, np.ones(400), 1e-2, "gl")
    assert len(calls) == 1  # one kernel; the five sections are convolutions with it
    assert np.max(np.abs(y - reference(0.8, [-1.0] * 5, [], 400, 1e-2, "gl", np.ones(400)))) < 1e-13


def test_close_distinct_fo_poles_stay_right():
    # (lambda+1)(lambda+1.01): two sections, each its own solve, against the recursion on the exact roots
    real = realisation("1/((s^0.8+1)*(s^0.8+1.01))")
    assert np.unique(real.poles).size == 2
    n, dt = 1500, 4e-3
    for scheme in ("gl", "lubich3"):
        f = rhs(n, scheme)
        ref = reference(0.8, [-1.0, -1.01], [], n, dt, scheme, f)
        got = solve_realisation(real, f, dt, scheme)
        assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref)), scheme


# --- the same discrete scheme as the O(N^2) recursion --------------------------------------------

CASES = [("1/(s^0.8+1)^5", 0.8, [-1.0] * 5, []),
         ("1/(s^0.5+1)^4", 0.5, [-1.0] * 4, []),
         ("1/(s^1.5+1)^3", 1.5, [-1.0] * 3, []),
         ("(s^0.8+2)/(s^0.8+1)^3", 0.8, [-1.0] * 3, [-2.0]),
         ("1/((s^0.8+1)^2*(s^0.8+3))", 0.8, [-1.0, -1.0, -3.0], []),
         ("1/(s^1.6+s^0.8+1)^2", 0.8, [np.exp(2j * np.pi / 3), np.exp(-2j * np.pi / 3)] * 2, [])]


@pytest.mark.parametrize("text, q, poles, zeros", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("scheme", ["gl", "lubich1", "lubich2", "lubich3"])
def test_fast_cascade_equals_the_recursion_on_exact_roots(text, q, poles, zeros, scheme):
    n, dt = 1200, 5e-3
    real = realisation(text)
    f = rhs(n, scheme)
    ref = reference(q, poles, zeros, n, dt, scheme, f)
    # q = 1.5: the section's column is dt^-1.5 w against a pole of 1, and two O(N^2) recursions in
    # different orders already differ by 1.6e-11 (measured; q < 1: 1e-13 at most)
    tol = 1e-12 if q < 1 else 5e-11
    got = solve_realisation(real, f, dt, scheme)
    assert np.max(np.abs(got - ref)) <= tol * np.max(np.abs(ref))
    # and the toolkit's own O(N^2) path (every section its recursion) agrees too
    rec = solve_realisation(real, f, dt, scheme, method="recursive")
    assert np.max(np.abs(rec - ref)) <= tol * np.max(np.abs(ref))


def test_merged_roots_are_closer_to_the_exact_scheme_than_the_split_ones(monkeypatch):
    # 1/(s^1.5+1)^3 at dt = 5e-3: numpy's split roots move the solves' discrete solution by ~1e-7, the
    # merged one not (the contour kernel, which evaluates the factors pointwise, is exact on both)
    from foanalysis.time.sections import Realisation

    monkeypatch.setattr(sections, "contour_applies", lambda *a: False)
    real = realisation("1/(s^1.5+1)^3")
    split = Realisation(real.q, real.num, real.den, real.zeros, np.roots([1.0, 3.0, 3.0, 1.0]), real.gain)
    n, dt = 2000, 5e-3
    ref = reference(1.5, [-1.0] * 3, [], n, dt, "gl", np.ones(n))
    e_merged = np.max(np.abs(solve_realisation(real, np.ones(n), dt, "gl") - ref))
    e_split = np.max(np.abs(solve_realisation(split, np.ones(n), dt, "gl") - ref))
    assert e_merged <= 1e-11 * np.max(np.abs(ref)) and e_merged < 1e-2 * e_split


def test_online_kernel_on_a_multiple_fo_pole_equals_offline():
    from foanalysis.time.online import OnlineSystem

    n, dt = 300, 1e-3  # (at 1e-2 the expanded form is well conditioned and kept)
    sysn = OnlineSystem("1", "s^4 + 5 s^3.2 + 10 s^2.4 + 10 s^1.6 + 5 s^0.8 + 1", dt, n, scheme="lubich2")
    assert sysn.kind == "fractional" and np.all(sysn.real.poles == sysn.real.poles[0])
    y = np.array([sysn.step(1.0) for _ in range(n)])
    off = fotf("1/(s^0.8+1)^5").step_response(np.arange(n) * dt, method="lubich2").y
    assert np.max(np.abs(y - off)) < 1e-12


# --- against closed forms --------------------------------------------------------------------------

def test_prabhakar_oracle_agrees_with_talbot():
    with mp.workdps(30):
        talbot = float(mp.invertlaplace(lambda s: 1 / (s * (s ** mp.mpf(0.8) + 1) ** 5), 1.5, method="talbot"))
    assert abs(prabhakar_step(0.8, 5, [1.5])[0] - talbot) < 1e-14


@pytest.mark.parametrize("q, k", [(0.8, 5), (0.5, 3), (1.5, 2), (0.3, 2)])
@pytest.mark.parametrize("scheme, order", [("gl", 1), ("lubich2", 2), ("lubich3", 3)])
def test_fo_repeated_pole_step_converges_at_the_scheme_order(q, k, scheme, order):
    times = np.array([0.5, 1.0, 2.0])
    exact = prabhakar_step(q, k, times)
    g = fotf(f"1/(s^{q}+1)^{k}")
    errs = []
    for dt in (1e-1, 1e-2, 1e-3):
        t = np.arange(round(2.0 / dt) + 1) * dt
        y = g.step_response(t, method=scheme).y
        errs.append(float(np.max(np.abs(y[np.round(times / dt).astype(int)] - exact))))
    for e1, e2 in zip(errs, errs[1:]):
        assert e2 < max(1e-11, 2.0 * e1 / 10.0 ** order), errs
    assert errs[-1] < 10.0 ** (-2 * order - 1) or errs[-1] < 1e-10, errs


def test_integer_repeated_pole_against_the_erlang_closed_form():
    t = np.arange(5001) * 1e-3
    probe = np.arange(0, t.size, 500)
    exact = np.array([float(1 - mp.exp(-x) * mp.fsum(mp.mpf(x) ** j / mp.factorial(j) for j in range(8)))
                      for x in t[probe]])
    poles = realisation("1/(s+1)^8").poles
    assert np.all(poles == poles[0]) and abs(poles[0] + 1.0) < 1e-14
    y = fotf("1/(s+1)^8").step_response(t, method="lubich3").y
    assert np.max(np.abs(y[probe] - exact)) < 1e-9

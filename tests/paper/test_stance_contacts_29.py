"""Contact episodes per stance on hand-made force records (issue 29, item 3).

A planted bug counted only contacts that begin inside the scheduled stance and so missed an
early touch-down; the oracle here is the record itself, written so that the count is known.
"""
import numpy as np
import pytest

from foanalysis.paper.quadruped.metrics import gait_checks

DT, PERIOD, CYCLES = 0.01, 1.0, 4
T = np.arange(0.0, CYCLES * PERIOD + DT, DT) + DT / 2  # midpoints: no sample on a window edge; CYCLES whole cycles
PHASE = T % PERIOD
STANCE = np.repeat(((PHASE >= 0.5) & (PHASE < 0.9))[:, None], 4, axis=1)  # every leg: [0.5, 0.9)


def _count(fz):
    return gait_checks(T, fz, t_from=0.0, period=PERIOD, weight=100.0, stance=STANCE, threshold=1.0)


def _force(*episodes):
    on = np.zeros(T.size, bool)
    for a, b in episodes:
        on |= (PHASE >= a) & (PHASE < b)
    return np.repeat(np.where(on, 50.0, 0.0)[:, None], 4, axis=1)


@pytest.mark.parametrize("episodes, per_stance", [
    ([(0.5, 0.9)], 1),                 # on schedule
    ([(0.45, 0.88)], 1),               # early touch-down: begins in the swing before the stance
    ([(0.52, 0.6), (0.65, 0.9)], 2),   # a bounce inside the stance
    ([(0.42, 0.47), (0.55, 0.9)], 1),  # a touch in the swing that ends before the stance: not this stance's
])
def test_contact_episodes_per_stance(episodes, per_stance):
    out = _count(_force(*episodes))
    # stances cut by the window's edges are not counted: the first starts at 0.5 (inside), the last
    # ends at 3.9 < 4.0, so all CYCLES stances of each of the 4 legs count
    assert out["stances"] == 4 * CYCLES
    assert out["contacts_per_stance"] == per_stance and out["contacts_per_stance_max"] == per_stance


def test_weight_balance_is_the_mean_summed_force_over_weight():
    fz = _force((0.5, 0.9))
    out = _count(fz)
    # 4 legs x 50 N for 40 % of the time, over a weight of 100 N
    assert out["weight_balance"] == pytest.approx(4 * 50.0 * 0.4 / 100.0, rel=1e-12)

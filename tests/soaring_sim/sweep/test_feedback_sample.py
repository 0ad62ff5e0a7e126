"""What the feedback does in a sweep: a seeded sample of its climbs, each flown three ways."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from soaring_sim.sweep.config import sweep_config_from_mapping
from soaring_sim.sweep.feedback_sample import feedback_sample, sample_indices
from soaring_sim.vehicles import fly_climb
from sweep_helpers import TINY_SWEEP


def test_sample_indices_are_distinct_sorted_and_seeded() -> None:
    picks = sample_indices(100, 30, seed=4)
    assert len(set(picks.tolist())) == 30 and np.all(np.diff(picks) > 0)
    assert picks.tolist() == sample_indices(100, 30, seed=4).tolist()
    assert picks.tolist() != sample_indices(100, 30, seed=5).tolist()
    assert sample_indices(10, 30, seed=0).tolist() == list(range(10))


def test_the_summary_is_that_of_the_sampled_climbs_flown_by_hand() -> None:
    """Each sampled climb flown with fly_climb as the ESC, with a1 = 0 and with a1 = a2 = 0:
    the share quartiles, the fraction at the 25% floor and the gain over constant C_L of the
    summary are those of the hand-flown gains."""
    config = sweep_config_from_mapping(TINY_SWEEP | {'species': ['BBA'], 'objectives': ['wdot']})
    (summary,) = feedback_sample(config, size=6, seed=2, engine='numpy')
    picks = sample_indices(config.combinations(), 6, seed=2)

    def gain(c) -> float:  # noqa: ANN001
        E = fly_climb(c).column('E')
        return float(E[-1] - E[0])
    shares, over = [], []
    for i in picks:
        (c,) = config.climb_configs(0, int(i), int(i) + 1)
        esc = gain(c)
        dither = gain(dataclasses.replace(c, a1=0.0))
        shares.append((esc - dither) / abs(dither))
        over.append(esc - gain(dataclasses.replace(c, a1=0.0, a2=0.0)))
    sample = summary['sample']
    assert sample['climbs'] == 6
    assert sample['share_quartiles'] == pytest.approx(np.percentile(shares, [25, 50, 75]),
                                                      rel=1e-9)
    assert sample['at_share_floor'] == pytest.approx(np.mean(np.array(shares) >= 0.25))
    assert sample['gain_over_constant_mean_J'] == pytest.approx(np.mean(over), rel=1e-9)
    assert sample['gain_over_constant_median_J'] == pytest.approx(np.median(over), rel=1e-9)
    assert summary['candidates']['climbs'] <= 6

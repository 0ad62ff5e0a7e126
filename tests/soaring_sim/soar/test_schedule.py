"""The held schedule's fit: a bank made of a mean and three harmonics is recovered exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest

from soaring_sim.soar.schedule import fit_schedule


def test_a_bank_of_three_harmonics_is_fitted_back_term_by_term() -> None:
    t = np.arange(0.0, 60.0, 0.01)
    w = 2.0 * math.pi / 7.0
    phi = (0.05 + 0.9 * np.cos(w * t) - 0.3 * np.sin(w * t) + 0.12 * np.sin(2 * w * t)
           - 0.04 * np.cos(3 * w * t))
    fit = fit_schedule(t, phi, 7.0)
    expected = {'schedule_bank_c0_deg': 0.05, 'schedule_bank_c1_deg': 0.9,
                'schedule_bank_s1_deg': -0.3, 'schedule_bank_c2_deg': 0.0,
                'schedule_bank_s2_deg': 0.12, 'schedule_bank_c3_deg': -0.04,
                'schedule_bank_s3_deg': 0.0}
    assert fit['schedule_period_s'] == 7.0
    for name, rad in expected.items():
        assert fit[name] == pytest.approx(math.degrees(rad), abs=1e-9), name


def test_a_schedule_without_a_period_is_refused() -> None:
    with pytest.raises(ValueError, match='positive period'):
        fit_schedule(np.arange(3.0), np.zeros(3), math.nan)

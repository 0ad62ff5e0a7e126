"""The roll schedule held fixed: the bank a guided flight flew, replayed against the clock.

A reference flight (the same settings, its C_L held) is flown in process for up to REFERENCE_S
(at REFERENCE_DT_S at the finest); its bank is fitted, by least squares over the whole
reference, with a mean and SCHEDULE_HARMONICS harmonics of its mean cycle (the cycles after the
first, which begins at the start). The fit becomes the guidance's ``schedule_*`` settings: the
flight then banks by the clock alone, its phases still sensed and counted but steering nothing.
What the sensing adds is the difference between the two flights.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from soaring_guidance.law import SCHEDULE_HARMONICS, SCHEDULE_NAMES
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.model import FloatArray

REFERENCE_S = 120.0
"""How long the reference flight is flown (at most), s."""
REFERENCE_DT_S = 0.01
"""The reference's step at the coarsest (s): the fit of its bank against the clock needs no
finer one, and the reference flies in process."""


def fit_schedule(t_s: FloatArray, phi_rad: FloatArray, period_s: float) -> dict[str, float]:
    """The ``schedule_*`` settings (deg, and the period in s) of the least-squares fit of
    ``phi_rad`` against ``t_s`` by a mean and SCHEDULE_HARMONICS harmonics of ``period_s``."""
    if not (math.isfinite(period_s) and period_s > 0.0):
        raise ValueError(f'a held schedule needs a positive period, got {period_s}')
    w = 2.0 * math.pi / period_s
    basis = [np.ones_like(t_s)]
    for k in range(1, SCHEDULE_HARMONICS + 1):
        basis += [np.cos(k * w * t_s), np.sin(k * w * t_s)]
    coef, *_ = np.linalg.lstsq(np.stack(basis, axis=1), phi_rad, rcond=None)
    return {'schedule_period_s': float(period_s)} | {
        name: math.degrees(float(c)) for name, c in zip(SCHEDULE_NAMES, coef, strict=True)}


def held_schedule(config: ClimbConfig) -> dict[str, Any]:
    """The schedule settings of ``config``'s reference flight (ValueError, one line, when it
    completes fewer than two cycles: nothing to hold)."""
    from soaring_sim.core.loop import fly_point_mass
    from soaring_sim.soar.record import from_trajectory

    reference = dataclasses.replace(config, a1=0.0, a2=0.0, roll_a1=0.0, roll_a2=0.0,
                                    schedule_period_s=0.0,
                                    t_max_s=min(config.t_max_s, REFERENCE_S),
                                    dt_s=max(config.dt_s, REFERENCE_DT_S))
    flight = from_trajectory(fly_point_mass(reference))
    complete = [r for r in flight.rows() if r['complete']][1:]
    if not complete:
        raise ValueError('the reference flight of the held schedule completed fewer than two '
                         f'cycles ({flight.end_reason} at {flight.columns["t"][-1]:.1f} s): '
                         'no schedule to hold')
    period = float(np.mean([r['duration_s'] for r in complete]))
    return fit_schedule(flight.columns['t'], flight.columns['phi'], period)

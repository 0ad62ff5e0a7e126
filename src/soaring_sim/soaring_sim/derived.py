"""Quantities published beside the state: energies, rates, load factor, ground speed, wind."""

from __future__ import annotations

import numpy as np

from .model import (
    Airframe,
    FloatArray,
    LogWind,
    STATE_NAMES,
    Z,
    energy_rate_mps,
    ground_speed_mps,
    load_factor,
    total_energy_J,
    wind_rate_mps2,
)

DERIVED_NAMES: tuple[str, ...] = ('E', 'edot', 'Wdot', 'n', 'V_g', 'W')
"""E in J, edot in m/s, Wdot in m/s^2, n dimensionless, V_g and W in m/s."""
PUBLISHED_NAMES: tuple[str, ...] = STATE_NAMES + DERIVED_NAMES
"""The ``name`` list of /bird/state, in order."""


def derived_quantities(x: FloatArray, airframe: Airframe, wind: LogWind) -> FloatArray:
    """Rows in DERIVED_NAMES order, for one state (shape (6,)) or a batch (6, N)."""
    return np.stack(
        [
            total_energy_J(x, airframe),
            energy_rate_mps(x, airframe, wind),
            wind_rate_mps2(x, wind),
            load_factor(x, airframe),
            ground_speed_mps(x, wind),
            wind.speed_mps(x[Z]),
        ]
    )

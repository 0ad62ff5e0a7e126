"""Quantities published beside the state: energies, rates, load factor, ground speed, wind."""

from __future__ import annotations

import numpy as np

from soaring_sim.core.model import (
    NUMPY_MATH,
    STATE_NAMES,
    Airframe,
    FloatArray,
    LogWind,
    MathNamespace,
    Z,
    energy_rate_mps,
    ground_speed_mps,
    load_factor,
    on_one_state,
    total_energy_J,
    wind_rate_mps2,
)

DERIVED_NAMES: tuple[str, ...] = ('E', 'edot', 'Wdot', 'n', 'V_g', 'W')
"""E in J, edot in m/s, Wdot in m/s^2, n dimensionless, V_g and W in m/s."""
PUBLISHED_NAMES: tuple[str, ...] = STATE_NAMES + DERIVED_NAMES
"""The ``name`` list of /bird/state, in order."""


def derived_rows(x: FloatArray, airframe: Airframe, wind: LogWind,
                 xp: MathNamespace = NUMPY_MATH) -> tuple[FloatArray, ...]:
    """The quantities in DERIVED_NAMES order, in the math namespace ``xp`` (a tuple: the
    compiled engine types it)."""
    return (
        total_energy_J(x, airframe),
        energy_rate_mps(x, airframe, wind, xp=xp),
        wind_rate_mps2(x, wind, xp),
        load_factor(x, airframe),
        ground_speed_mps(x, wind, xp),
        wind.speed_mps(x[Z], xp),
    )


def derived_quantities(x: FloatArray, airframe: Airframe, wind: LogWind) -> FloatArray:
    """Rows in DERIVED_NAMES order, for one state (shape (6,)) or a batch (6, N).

    One state is worked out on Python floats (same arithmetic, several times faster); a state
    outside math's domain gives NaN rows, as numpy would give NaN or inf."""
    if np.ndim(x) == 1:
        return on_one_state(derived_rows, x, len(DERIVED_NAMES), airframe, wind)
    return np.stack(derived_rows(x, airframe, wind))

"""The Fig. 2 misfit of a set-up, and sensitivity sweeps of the energy gain against each gain.

The misfit is the largest of the Fig. 2 targets' errors, each divided by its tolerance (so a value
below 1 meets every target), plus a tenth of their mean to break ties (``fig2.fig2_errors``).
The search that chose the set-up is ``soaring_sim.studies.calibration.search``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from typing import Any

from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.paper_reading import TABLE2_PENNYCUICK_STATES
from soaring_sim.studies.fig2.study import (
    PHI_DEG,
    SPECIES,
    fig2_errors,
    fig2_misfit,
    fly_in_process,
    plan,
)

__all__ = ['fig2_errors', 'fig2_misfit', 'fig2_rows', 'sensitivity', 'table2_states']


def fig2_rows(base: ClimbConfig, *, phi_deg: Sequence[float] = PHI_DEG,
              states: Mapping[str, Mapping[str, float]] | None = None) -> list[dict[str, Any]]:
    """The Fig. 2 table rows of ``base`` (in-process), each species from its own initial
    state where ``states`` gives one."""
    return [fly_in_process(config).row()
            for config in plan(base, phi_deg=phi_deg, states=states)]


def sensitivity(base: ClimbConfig, name: str, values: Sequence[float], *,
                species: Sequence[str] = SPECIES, phi_deg: float = 10.0,
                states: Mapping[str, Mapping[str, float]] | None = None,
                ) -> dict[tuple[str, str], list[float]]:
    """delta_E of each (species, objective) at ``phi_deg`` as setting ``name`` takes ``values``."""
    gains: dict[tuple[str, str], list[float]] = {}
    for value in values:
        config = dataclasses.replace(base, **{name: float(value)})
        for run_config in plan(config, species=species, phi_deg=[phi_deg], states=states):
            row = fly_in_process(run_config).row()
            gains.setdefault((row['species'], row['objective']), []).append(row['delta_E_J'])
    return gains


def table2_states(quick: bool = False) -> dict[str, Sequence[float]]:
    """The Table 2 grid of initial states (``quick``: every 4th height z0_m)."""
    if not quick:
        return TABLE2_PENNYCUICK_STATES
    return {k: v[::4] if k == 'z0_m' else v for k, v in TABLE2_PENNYCUICK_STATES.items()}

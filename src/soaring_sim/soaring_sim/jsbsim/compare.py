"""The same windward climb, the same ESC: the point-mass model against a JSBSim aircraft.

``compare`` flies one config twice, ``vehicle`` point_mass and jsbsim:<aircraft> (the point
mass with the aircraft's airframe, soaring_sim.core.species.AIRCRAFT), and ``summary_row`` makes
a table row of each: energy gained, duration, height, load factor, C_L target against flown,
angle of attack, elevator, end of the path.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from soaring_sim.core.climb import Trajectory, fly_climb
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.model import CL

TABLE_COLUMNS = ('vehicle', 'end_reason', 't_f_s', 'delta_E_J', 'z_max_m', 'n_max',
                 'CL_target_min', 'CL_target_max', 'CL_track_rms', 'alpha_min_deg', 'alpha_max_deg',
                 'elevator_min_deg', 'elevator_max_deg', 'x_f_m', 'y_f_m')


def inner_loop_of(trajectory: Trajectory) -> dict[str, np.ndarray]:
    """The inner loops flown; for the point mass, its C_L is both target and flown."""
    if trajectory.inner_loop:
        return trajectory.inner_loop
    CL_flown = trajectory.x[:, CL]
    return {'C_L_target': CL_flown, 'C_L_flown': CL_flown}


def summary_row(trajectory: Trajectory, vehicle: str) -> dict[str, object]:
    """One table row of a flown climb."""
    tr, inner = trajectory, inner_loop_of(trajectory)
    E = tr.column('E')
    target, flown = inner['C_L_target'], inner['C_L_flown']
    nan = float('nan')

    def deg(key: str, reduce: object) -> float:
        return float(np.degrees(reduce(inner[key]))) if key in inner else nan  # type: ignore

    return {
        'vehicle': vehicle, 'end_reason': tr.end_reason, 't_f_s': float(tr.t_s[-1]),
        'delta_E_J': float(E[-1] - E[0]), 'z_max_m': float(tr.x[:, 2].max()),
        'n_max': float(tr.column('n').max()),
        'CL_target_min': float(target.min()), 'CL_target_max': float(target.max()),
        'CL_track_rms': float(np.sqrt(np.mean((flown - target) ** 2))),
        'alpha_min_deg': deg('alpha_rad', np.min), 'alpha_max_deg': deg('alpha_rad', np.max),
        'elevator_min_deg': deg('elevator_rad', np.min),
        'elevator_max_deg': deg('elevator_rad', np.max),
        'x_f_m': float(tr.x[-1, 0]), 'y_f_m': float(tr.x[-1, 1]),
    }


def compare(config: ClimbConfig) -> dict[str, Trajectory]:
    """Fly ``config`` (vehicle jsbsim:<aircraft>) with both vehicles under the same ESC."""
    if config.vehicle == 'point_mass':
        raise ValueError('compare needs a JSBSim vehicle (vehicle=jsbsim:<aircraft>)')
    point = dataclasses.replace(config, vehicle='point_mass')
    return {'point_mass': fly_climb(point), config.vehicle: fly_climb(config)}

"""The same windward climb, the same ESC: the point-mass model against a JSBSim aircraft, each
flown three ways.

``compare`` flies one config with ``vehicle`` point_mass and jsbsim:<aircraft> (the point mass
with the aircraft's airframe, soaring_sim.core.species.AIRCRAFT), each with the ESC, with its
dither alone (a1 = 0) and with constant C_L (a1 = a2 = 0; ``core.ablation.with_part``: the
JSBSim aircraft's inner loop then holds its C_L target at C_L0). ``summary_row`` makes a table
row of each flight: energy gained, duration, height, load factor, C_L target against flown,
angle of attack, elevator, end of the path; ``comparison_rows`` adds per vehicle the feedback
share (on the ESC row) and each flight's gain over constant C_L.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from soaring_sim.core.ablation import ESC_PARTS, PART_LABELS, Ablation, with_part
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.loop import Trajectory
from soaring_sim.core.model import CL
from soaring_sim.vehicles import fly_climb

TABLE_COLUMNS = ('vehicle', 'part', 'end_reason', 't_f_s', 'delta_E_J', 'feedback_share',
                 'gain_over_constant_J', 'z_max_m', 'n_max', 'CL_target_min', 'CL_target_max',
                 'CL_track_rms', 'alpha_min_deg', 'alpha_max_deg', 'elevator_min_deg',
                 'elevator_max_deg', 'x_f_m', 'y_f_m')
"""part: ESC, dither alone or constant C_L; feedback_share: (dE_ESC - dE_dither) / |dE_dither|
of the vehicle, on its ESC row only; gain_over_constant_J: the row's delta_E less the vehicle's
constant-C_L delta_E (J)."""
Flights = dict[str, dict[str, Trajectory]]
"""vehicle -> part of ESC_PARTS -> the climb flown."""


def inner_loop_of(trajectory: Trajectory) -> dict[str, np.ndarray]:
    """The inner loops flown; for the point mass, its C_L is both target and flown."""
    if trajectory.inner_loop:
        return trajectory.inner_loop
    CL_flown = trajectory.x[:, CL]
    return {'C_L_target': CL_flown, 'C_L_flown': CL_flown}


def gain_J(trajectory: Trajectory) -> float:
    """The energy gained over the climb (J)."""
    E = trajectory.column('E')
    return float(E[-1] - E[0])


def summary_row(trajectory: Trajectory, vehicle: str, part: str = 'esc') -> dict[str, object]:
    """One table row of a flown climb (``part`` of ESC_PARTS; feedback_share and
    gain_over_constant_J are ``comparison_rows``')."""
    tr, inner = trajectory, inner_loop_of(trajectory)
    target, flown = inner['C_L_target'], inner['C_L_flown']
    nan = float('nan')

    def deg(key: str, reduce: object) -> float:
        return float(np.degrees(reduce(inner[key]))) if key in inner else nan  # type: ignore

    return {
        'vehicle': vehicle, 'part': PART_LABELS[part], 'end_reason': tr.end_reason,
        't_f_s': float(tr.t_s[-1]), 'delta_E_J': gain_J(tr), 'z_max_m': float(tr.x[:, 2].max()),
        'n_max': float(tr.column('n').max()),
        'CL_target_min': float(target.min()), 'CL_target_max': float(target.max()),
        'CL_track_rms': float(np.sqrt(np.mean((flown - target) ** 2))),
        'alpha_min_deg': deg('alpha_rad', np.min), 'alpha_max_deg': deg('alpha_rad', np.max),
        'elevator_min_deg': deg('elevator_rad', np.min),
        'elevator_max_deg': deg('elevator_rad', np.max),
        'x_f_m': float(tr.x[-1, 0]), 'y_f_m': float(tr.x[-1, 1]),
    }


def ablation_of(parts: dict[str, Trajectory]) -> Ablation:
    """The energy gains (J) of one vehicle's three flights."""
    return Ablation(esc_J=gain_J(parts['esc']), dither_J=gain_J(parts['dither']),
                    constant_J=gain_J(parts['constant']))


def comparison_rows(flights: Flights) -> list[dict[str, object]]:
    """One row per vehicle and part (TABLE_COLUMNS): the feedback share on the ESC row, blank
    on the others, and every row's gain over the vehicle's constant C_L (J)."""
    rows = []
    for vehicle, parts in flights.items():
        ablation = ablation_of(parts)
        for part, trajectory in parts.items():
            row = summary_row(trajectory, vehicle, part)
            rows.append(row | {
                'feedback_share': ablation.share if part == 'esc' else '',
                'gain_over_constant_J': gain_J(trajectory) - ablation.constant_J})
    return rows


def compare(config: ClimbConfig) -> Flights:
    """Fly ``config`` (vehicle jsbsim:<aircraft>) with both vehicles, each with the ESC, its
    dither alone and constant C_L (ESC_PARTS), in this process."""
    if config.vehicle == 'point_mass':
        raise ValueError('compare needs a JSBSim vehicle (vehicle=jsbsim:<aircraft>)')
    point = dataclasses.replace(config, vehicle='point_mass')
    return {each.vehicle: {part: fly_climb(with_part(each, part)) for part in ESC_PARTS}
            for each in (point, config)}

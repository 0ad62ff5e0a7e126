"""A flown flight of cycles as one record, whichever way it was flown: in process
(core.loop.Trajectory) or through the graph (its bag, soaring_sim.bags.run_bag.RunRecord).

Its /bird/state columns by name, and at each state the guidance's answer to it: the cycles
completed (what the per-cycle table groups by), the phase, the bank target and the roll-rate
command. The bag's guidance stream is joined to the states by stamp (the guidance answers each
state with its stamp), so a bag cut short by Ctrl-C yields the states it holds an answer for.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from soaring_common.topics import GUIDANCE_TOPIC, STATE_TOPIC
from soaring_sim.core.cycles import trajectory_rows
from soaring_sim.core.loop import Trajectory
from soaring_sim.core.model import FloatArray


@dataclass(kw_only=True)
class FlownFlight:
    """One flight: ``columns`` by /bird/state name plus ``t`` (s); per state the guidance's
    ``cycle``, ``phase``, ``phi_target`` (rad) and ``u_phi`` (rad/s); how it ended."""

    columns: dict[str, FloatArray]
    cycle: FloatArray
    phase: FloatArray
    phi_target: FloatArray
    u_phi: FloatArray
    end_reason: str

    def __len__(self) -> int:
        return len(self.cycle)

    def rows(self) -> list[dict[str, Any]]:
        """The per-cycle table (core.cycles.trajectory_rows)."""
        return trajectory_rows(self.columns, self.cycle)


def from_trajectory(trajectory: Trajectory) -> FlownFlight:
    """The record of an in-process flight of cycles."""
    g = trajectory.guidance
    if not g:
        raise ValueError('the trajectory is a climb, not a flight of cycles (no guidance)')
    return FlownFlight(columns=trajectory.columns(), cycle=g['cycle'], phase=g['phase'],
                       phi_target=g['phi_target'], u_phi=trajectory.u_phi_radps,
                       end_reason=trajectory.end_reason)


def from_bag_record(record: Any) -> FlownFlight:
    """The record of a flight read from its bag (a RunRecord): the states the guidance
    answered, in stamp order (ValueError, one line, when the bag has no guidance stream)."""
    states = record.streams.get(STATE_TOPIC)
    guidance = record.streams.get(GUIDANCE_TOPIC)
    if states is None or guidance is None:
        raise ValueError(f'the bag holds no {GUIDANCE_TOPIC if states else STATE_TOPIC} stream: '
                         'not a flight of cycles')
    s_order = np.argsort(states.stamp_ns, kind='stable')
    g_order = np.argsort(guidance.stamp_ns, kind='stable')
    s_stamps, g_stamps = states.stamp_ns[s_order], guidance.stamp_ns[g_order]
    common, s_at, g_at = np.intersect1d(s_stamps, g_stamps, assume_unique=False,
                                        return_indices=True)
    columns = {name: values[s_order][s_at] for name, values in states.columns().items()}
    pick = g_order[g_at]
    return FlownFlight(columns=columns, cycle=guidance.position_of('cycle')[pick],
                       phase=guidance.position_of('phase')[pick],
                       phi_target=guidance.position_of('phi')[pick],
                       u_phi=guidance.velocity[pick, 0], end_reason=record.end_reason)

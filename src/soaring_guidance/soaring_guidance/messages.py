"""/bird/state in, /guidance/command out."""

from __future__ import annotations

import math
from collections.abc import Sequence

from sensor_msgs.msg import JointState

from soaring_common.contract import (
    GUIDANCE_NAMES,
    SEEKING_GUIDANCE_NAMES,
    WORLD_FRAME,
    stamp_ns_of,
    time_msg,
)
from soaring_common.hop import InputMessage
from soaring_common.simtime import stamp_seconds
from soaring_common.wire import FramedTemplates

SENSED = ('psi', 'phi', 'z', 'V_a', 'gamma', 'n')
"""What the guidance reads of /bird/state, by name (its heading against the wind, bank,
height, airspeed, flight path angle and load factor)."""


def sensed_values(msg: InputMessage) -> tuple[float, ...]:
    """SENSED of a /bird/state message, by name (NaN where one is missing)."""
    names = list(msg.name)
    out = []
    for quantity in SENSED:
        try:
            out.append(float(msg.position[names.index(quantity)]))
        except (ValueError, IndexError):
            out.append(math.nan)
    return tuple(out)


def sensed_CL(msg: InputMessage) -> float:
    """The lift coefficient of a /bird/state message (``C_L``; NaN where missing)."""
    try:
        return float(msg.position[list(msg.name).index('C_L')])
    except (ValueError, IndexError):
        return math.nan


def state_time_s(msg: InputMessage) -> float:
    """The state's stamp in s, converted as the vehicle converts it."""
    return stamp_seconds(stamp_ns_of(msg.header.stamp))


def guidance_msg(stamp_ns: int, frame_id: str, values: Sequence[float]) -> JointState:
    """The roll-rate command (velocity of ``phi``) with the bank target, the phase and the
    cycles completed (positions), stamped with the state's time."""
    u_phi, target, phase, cycle = values
    msg = JointState()
    msg.header.stamp = time_msg(stamp_ns)
    msg.header.frame_id = frame_id
    msg.name = list(GUIDANCE_NAMES)
    msg.position = [float(target), float(phase), float(cycle)]
    msg.velocity = [float(u_phi), 0.0, 0.0]
    return msg


def seeking_guidance_msg(stamp_ns: int, frame_id: str, values: Sequence[float]) -> JointState:
    """guidance_msg with the cycle ESC's C_L rate command (velocity of ``C_L``), and the held
    C_L and top bank (rad) the cycle flies (positions of ``C_L`` and ``top_bank``)."""
    u_phi, target, phase, cycle, u_CL, CL_set, bank_set = values
    msg = guidance_msg(stamp_ns, frame_id, (u_phi, target, phase, cycle))
    msg.name = list(SEEKING_GUIDANCE_NAMES)
    msg.position = [*msg.position, float(CL_set), float(bank_set)]
    msg.velocity = [*msg.velocity, float(u_CL), 0.0]
    return msg


class GuidanceWire:
    """/guidance/command serialized for publishing (soaring_common.wire), with the header of
    the state answered (``seeking``: with the cycle ESC's fields)."""

    def __init__(self, seeking: bool = False) -> None:
        self.seeking = seeking
        self.templates = (FramedTemplates(seeking_guidance_msg, 7) if seeking
                          else FramedTemplates(guidance_msg, 4))
        self.templates.prepare(WORLD_FRAME)

    def command_bytes(self, state: InputMessage, u_phi: float, target: float, phase: int,
                      cycle: int, seeker: Sequence[float] = ()) -> bytes:
        """The command; ``seeker`` (u_CL, CL_set, top_bank_set) when seeking."""
        values = (u_phi, target, float(phase), float(cycle))
        if self.seeking:
            values = (*values, *seeker)
        return self.templates.serialize(stamp_ns_of(state.header.stamp), state.header.frame_id,
                                        values)

"""/sensor/measurement in, /esc/command out."""

from __future__ import annotations

import math

from sensor_msgs.msg import JointState

from soaring_common.contract import COMMAND_NAME, ROLL_NAME, WORLD_FRAME, stamp_ns_of, time_msg
from soaring_common.hop import InputMessage
from soaring_common.simtime import stamp_seconds
from soaring_common.wire import FramedTemplates


def measured_value(msg: InputMessage) -> float:
    """The single measured value of a /sensor/measurement message (NaN when absent)."""
    return float(msg.position[0]) if len(msg.position) else math.nan


def measurement_time_s(msg: InputMessage) -> float:
    """Header stamp in s, converted as the vehicle converts it."""
    return stamp_seconds(stamp_ns_of(msg.header.stamp))


def command_msg(stamp_ns: int, frame_id: str, u_CL_per_s: float,
                u_phi_radps: float | None = None) -> JointState:
    """dC_L/dt in ``velocity`` under the name C_L (and the roll ESC's roll rate under phi,
    when it flies), stamped with the measured state's time."""
    msg = JointState()
    msg.header.stamp = time_msg(stamp_ns)
    msg.header.frame_id = frame_id
    msg.name = [COMMAND_NAME] if u_phi_radps is None else [COMMAND_NAME, ROLL_NAME]
    msg.velocity = [u_CL_per_s] if u_phi_radps is None else [u_CL_per_s, u_phi_radps]
    return msg


class CommandWire:
    """/esc/command serialized for publishing (soaring_common.wire), with the header of the
    measurement answered: the lift rate, and with ``roll`` the roll ESC's roll rate too."""

    def __init__(self, roll: bool = False) -> None:
        self.templates = FramedTemplates(lambda stamp_ns, frame_id, values: command_msg(
            stamp_ns, frame_id, *values), 2 if roll else 1)
        self.templates.prepare(WORLD_FRAME)

    def command_bytes(self, measurement: InputMessage, u_CL_per_s: float,
                      u_phi_radps: float | None = None) -> bytes:
        values = (u_CL_per_s,) if u_phi_radps is None else (u_CL_per_s, u_phi_radps)
        return self.templates.serialize(stamp_ns_of(measurement.header.stamp),
                                        measurement.header.frame_id, values)

"""/sensor/measurement in, /esc/command out."""

from __future__ import annotations

import math

from sensor_msgs.msg import JointState

from soaring_common.contract import COMMAND_NAME, stamp_ns_of
from soaring_common.simtime import stamp_seconds


def measured_value(msg: JointState) -> float:
    """The single measured value of a /sensor/measurement message (NaN when absent)."""
    return float(msg.position[0]) if len(msg.position) else math.nan


def measurement_time_s(msg: JointState) -> float:
    """Header stamp in s, converted as the vehicle converts it."""
    return stamp_seconds(stamp_ns_of(msg.header.stamp))


def command_msg(measurement: JointState, u_CL_per_s: float) -> JointState:
    """dC_L/dt in ``velocity`` under the name C_L, stamped with the measured state's time."""
    msg = JointState()
    msg.header = measurement.header
    msg.name = [COMMAND_NAME]
    msg.velocity = [u_CL_per_s]
    return msg

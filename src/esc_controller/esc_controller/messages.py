"""/sensor/measurement in, /esc/command out."""

from __future__ import annotations

import math

from sensor_msgs.msg import JointState

COMMAND_NAME = 'C_L'


def measured_value(msg: JointState) -> float:
    """The single measured value of a /sensor/measurement message (NaN when absent)."""
    return float(msg.position[0]) if len(msg.position) else math.nan


def stamp_seconds(msg: JointState) -> float:
    """Header stamp in s, computed as the vehicle computes it (integer ns / 1e9)."""
    return (msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec) / 1_000_000_000


def command_msg(measurement: JointState, u_CL_per_s: float) -> JointState:
    """dC_L/dt in ``velocity`` under the name C_L, stamped with the measured state's time."""
    msg = JointState()
    msg.header = measurement.header
    msg.name = [COMMAND_NAME]
    msg.velocity = [u_CL_per_s]
    return msg

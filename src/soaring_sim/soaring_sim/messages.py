"""Conversion between the vehicle's arrays and its messages: /bird/state, /bird/odom, /clock."""

from __future__ import annotations

import math

import numpy as np
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from soaring_common.contract import COMMAND_NAME, time_msg

from .derived import PUBLISHED_NAMES
from .model import FloatArray, GAMMA, PHI, PSI, X, Y, Z

WORLD_FRAME = 'world'
BODY_FRAME = 'bird'


def clock_msg(stamp_ns: int) -> Clock:
    """/clock message for a simulation time."""
    return Clock(clock=time_msg(stamp_ns))


def state_msg(stamp_ns: int, x: FloatArray, derived: FloatArray) -> JointState:
    """/bird/state: state then derived values in PUBLISHED_NAMES order, in ``position``."""
    msg = JointState()
    msg.header.stamp = time_msg(stamp_ns)
    msg.header.frame_id = WORLD_FRAME
    msg.name = list(PUBLISHED_NAMES)
    msg.position = np.concatenate([x, derived]).tolist()
    return msg


def odom_msg(stamp_ns: int, x: FloatArray, ground_velocity_mps: FloatArray) -> Odometry:
    """/bird/odom: position, attitude (yaw psi, pitch -gamma, roll phi) and inertial velocity.

    The twist is the inertial velocity expressed in the world frame (not the body frame) so that
    a 3D view can draw it without the attitude.
    """
    msg = Odometry()
    msg.header.stamp = time_msg(stamp_ns)
    msg.header.frame_id = WORLD_FRAME
    msg.child_frame_id = BODY_FRAME
    msg.pose.pose.position.x, msg.pose.pose.position.y, msg.pose.pose.position.z = (
        float(x[X]), float(x[Y]), float(x[Z]))
    qx, qy, qz, qw = quaternion_from_euler(float(x[PHI]), -float(x[GAMMA]), float(x[PSI]))
    q = msg.pose.pose.orientation
    q.x, q.y, q.z, q.w = qx, qy, qz, qw
    v = msg.twist.twist.linear
    v.x, v.y, v.z = (float(c) for c in ground_velocity_mps)
    return msg


def quaternion_from_euler(roll: float, pitch: float,
                          yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of the ZYX (yaw, pitch, roll) rotation, angles in rad."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    )


def command_from_msg(msg: JointState) -> float:
    """dC_L/dt from an /esc/command message (name C_L, velocity); NaN if absent."""
    try:
        return float(msg.velocity[list(msg.name).index(COMMAND_NAME)])
    except (ValueError, IndexError):
        return math.nan

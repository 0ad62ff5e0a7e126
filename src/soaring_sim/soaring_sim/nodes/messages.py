"""Conversion between the vehicle's arrays and its messages: /bird/state, /bird/odom, /clock.

Frames (REP 103 / REP 105; ``soaring_common.topics``): ``world`` is ENU (x east, y north, z up;
the wind blows toward -y, psi = 90 deg flies upwind along +y) and ``bird`` is the body frame,
FLU (x forward, y left, z up), whose attitude in ``world`` is the ZYX rotation yaw psi, pitch
-gamma (nose up is a negative pitch about the left-pointing y axis), roll phi. /bird/odom's pose
is ``bird`` in ``world``; its twist is expressed in ``bird`` (its child_frame_id), as
nav_msgs/Odometry documents.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from soaring_common.contract import BODY_FRAME, COMMAND_NAME, ROLL_NAME, WORLD_FRAME, time_msg
from soaring_common.hop import InputMessage
from soaring_common.wire import CdrTemplate
from soaring_sim.core.derived import PUBLISHED_NAMES
from soaring_sim.core.model import GAMMA, N_STATES, PHI, PSI, FloatArray, X, Y, Z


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


ODOM_VALUE_COUNT = 10
"""Numbers of /bird/odom: position (3), orientation quaternion x, y, z, w (4), velocity (3)."""


def odom_values(x: FloatArray, ground_velocity_mps: Sequence[float]) -> list[float]:
    """Position in ``world``, attitude (yaw psi, pitch -gamma, roll phi) as a quaternion, and
    the inertial (ground) velocity expressed in the body frame ``bird`` (FLU)."""
    roll, pitch, yaw = float(x[PHI]), -float(x[GAMMA]), float(x[PSI])
    q = quaternion_from_euler(roll, pitch, yaw)
    v_body = world_to_body(roll, pitch, yaw, [float(c) for c in ground_velocity_mps])
    return [float(x[X]), float(x[Y]), float(x[Z]), *q, *v_body]


def world_to_body(roll: float, pitch: float, yaw: float,
                  v: Sequence[float]) -> tuple[float, float, float]:
    """``v`` (world components) in the body frame: R^T v, R = Rz(yaw) Ry(pitch) Rx(roll), the
    rotation of ``quaternion_from_euler``; angles in rad."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    vx, vy, vz = v
    hx = cy * vx + sy * vy  # undo the yaw
    hy = -sy * vx + cy * vy
    fx = cp * hx - sp * vz  # undo the pitch
    fz = sp * hx + cp * vz
    return fx, cr * hy + sr * fz, -sr * hy + cr * fz  # undo the roll


def odom_from_values(stamp_ns: int, values: Sequence[float]) -> Odometry:
    """/bird/odom from the ODOM_VALUE_COUNT numbers of ``odom_values``."""
    msg = Odometry()
    msg.header.stamp = time_msg(stamp_ns)
    msg.header.frame_id = WORLD_FRAME
    msg.child_frame_id = BODY_FRAME
    p, q, v = msg.pose.pose.position, msg.pose.pose.orientation, msg.twist.twist.linear
    p.x, p.y, p.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z = (float(c) for c in values)
    return msg


def odom_msg(stamp_ns: int, x: FloatArray, ground_velocity_mps: FloatArray) -> Odometry:
    """/bird/odom of a state."""
    return odom_from_values(stamp_ns, odom_values(x, ground_velocity_mps))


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


class VehicleWire:
    """/bird/state, /clock and /bird/odom serialized for publishing (soaring_common.wire): the
    messages above, with the numbers written into a template."""

    def __init__(self) -> None:
        self.state = CdrTemplate(
            lambda stamp_ns, v: state_msg(stamp_ns, np.asarray(v[:N_STATES]),
                                          np.asarray(v[N_STATES:])), len(PUBLISHED_NAMES))
        self.clock = CdrTemplate(lambda stamp_ns, _: clock_msg(stamp_ns), 0)
        self.odom = CdrTemplate(odom_from_values, ODOM_VALUE_COUNT)

    def state_bytes(self, stamp_ns: int, x: FloatArray, derived: FloatArray) -> bytes:
        return self.state.serialize(stamp_ns, [*x.tolist(), *derived.tolist()])

    def clock_bytes(self, stamp_ns: int) -> bytes:
        return self.clock.serialize(stamp_ns, ())

    def odom_bytes(self, stamp_ns: int, x: FloatArray, ground_velocity_mps: FloatArray) -> bytes:
        return self.odom.serialize(stamp_ns, odom_values(x, ground_velocity_mps))


def values_msg(stamp_ns: int, names: Sequence[str], values: Sequence[float]) -> JointState:
    """Named values in ``position`` (/bird/inner_loop), stamped with the state's time."""
    msg = JointState()
    msg.header.stamp = time_msg(stamp_ns)
    msg.header.frame_id = WORLD_FRAME
    msg.name = list(names)
    msg.position = [float(v) for v in values]
    return msg


class ValuesWire:
    """``values_msg`` of fixed names, serialized from a template."""

    def __init__(self, names: Sequence[str]) -> None:
        self.names = tuple(names)
        self.template = CdrTemplate(lambda stamp_ns, v: values_msg(stamp_ns, self.names, v),
                                    len(self.names))

    def values_bytes(self, stamp_ns: int, values: Sequence[float]) -> bytes:
        return self.template.serialize(stamp_ns, [float(v) for v in values])


class Command(NamedTuple):
    """A command to the vehicle, or a node's part of it: the lift rate (1/s) and the roll rate
    (rad/s)."""

    u_CL_per_s: float
    u_phi_radps: float


def command_from_msg(msg: InputMessage) -> float:
    """dC_L/dt from an /esc/command message (name C_L, velocity); NaN if absent."""
    return _velocity(msg, COMMAND_NAME)


def command_part(msg: InputMessage) -> Command:
    """What one command message (/esc/command, /guidance/command) gives the vehicle: its C_L
    and phi velocities, 0 for a channel it does not name (NaN where named but unreadable)."""
    names = list(msg.name)
    return Command(_velocity(msg, COMMAND_NAME) if COMMAND_NAME in names else 0.0,
                   _velocity(msg, ROLL_NAME) if ROLL_NAME in names else 0.0)


def _velocity(msg: InputMessage, name: str) -> float:
    try:
        return float(msg.velocity[list(msg.name).index(name)])
    except (ValueError, IndexError):
        return math.nan

"""The vehicle's serialized messages equal the messages built field by field."""

from __future__ import annotations

import numpy as np
import pytest
from nav_msgs.msg import Odometry
from rclpy.serialization import deserialize_message

from soaring_common.wire import TYPESTORE, cdr_bytes
from soaring_sim.core.climb import Plant, initial_state, step_vehicle
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import derived_quantities
from soaring_sim.core.model import ground_velocity_mps
from soaring_sim.nodes.messages import VehicleWire, clock_msg, odom_msg, state_msg


def test_vehicle_wire_matches_the_message_builders_along_a_climb() -> None:
    config = ClimbConfig(phi_deg=20.0)
    plant = Plant.from_config(config)
    wire = VehicleWire()
    x = initial_state(config)
    for k in range(0, 400):
        stamp_ns = k * 2_500_000
        if k % 37 == 0:
            derived = derived_quantities(x, plant.airframe, plant.wind)
            v = ground_velocity_mps(x, plant.wind)
            assert wire.state_bytes(stamp_ns, x, derived) == cdr_bytes(
                state_msg(stamp_ns, x, derived))
            assert wire.clock_bytes(stamp_ns) == cdr_bytes(clock_msg(stamp_ns))
            odom = wire.odom_bytes(stamp_ns, x, v)
            assert odom == cdr_bytes(odom_msg(stamp_ns, x, v))
            back = deserialize_message(odom, Odometry)
            assert back.pose.pose.position.z == x[2] and back.child_frame_id == 'bird'
            TYPESTORE.deserialize_cdr(odom, 'nav_msgs/msg/Odometry')
        x, reason = step_vehicle(x, 0.3 * np.sin(k / 10), k, plant)
        assert reason is None


def _rotate_by_quaternion(q, v) -> np.ndarray:
    """v rotated by the unit quaternion q = (x, y, z, w): q v q*, written out by hand."""
    x, y, z, w = q
    u = np.array([x, y, z])
    v = np.asarray(v, dtype=float)
    return 2 * np.dot(u, v) * u + (w * w - np.dot(u, u)) * v + 2 * w * np.cross(u, v)


def _odom_of(x: np.ndarray, v_world) -> Odometry:
    return deserialize_message(VehicleWire().odom_bytes(5_000_000, x, np.asarray(v_world)),
                               Odometry)


def _state(psi_deg: float, gamma_deg: float, phi_deg: float) -> np.ndarray:
    x = np.zeros(8)
    x[2], x[3] = 5.0, 15.0
    x[4], x[5], x[6] = np.radians([gamma_deg, psi_deg, phi_deg])
    return x


@pytest.mark.parametrize('psi_deg, gamma_deg, phi_deg, v_world, v_body', [
    (0, 0, 0, (5, 0, 0), (5, 0, 0)),             # heading east (ENU x): forward is x
    (90, 0, 0, (0, 10, 0), (10, 0, 0)),          # heading north (+y, upwind): still forward
    (90, 0, 0, (-3, 0, 0), (0, 3, 0)),           # heading north, moving west: to the left (FLU)
    (90, 30, 0, (0, 10 * np.cos(np.radians(30)), 5), (10, 0, 0)),  # climbing along the nose
    (0, 0, 90, (0, 0, 2), (0, 2, 0)),            # rolled 90 deg right: world up is body left
    (0, 0, 0, (0, 0, -1), (0, 0, -1)),           # sinking: body -z (FLU z is up)
])
def test_odometry_twist_is_the_ground_velocity_in_the_body_frame(
        psi_deg: float, gamma_deg: float, phi_deg: float, v_world, v_body) -> None:
    """nav_msgs/Odometry: twist in child_frame_id (``bird``, FLU); pose in ``world`` (ENU)."""
    odom = _odom_of(_state(psi_deg, gamma_deg, phi_deg), v_world)
    assert odom.header.frame_id == 'world' and odom.child_frame_id == 'bird'
    t = odom.twist.twist.linear
    np.testing.assert_allclose([t.x, t.y, t.z], v_body, atol=1e-12)


def test_odometry_twist_at_the_start_of_the_issue_climb() -> None:
    """The climb the issue measured (WAN, phi = 10 deg, the earlier defaults V0 17.4 m/s,
    gamma0 10.92 deg, z0 0.8824 m, VW_ref 8.266 m/s), t = 0: ground velocity (0, 11.67, 3.30)
    m/s in ENU; hand-rotated into the body frame (yaw 90 deg, pitch -10.92 deg, roll 10 deg) it
    is (12.09, 0.18, 1.01) m/s, and the message's own orientation takes it back."""
    config = ClimbConfig(V0_mps=17.4, gamma0_deg=10.92, z0_m=0.8824, VW_ref_mps=8.266, CL0=0.7578)
    plant = Plant.from_config(config)
    x = initial_state(config)
    v_world = ground_velocity_mps(x, plant.wind)
    np.testing.assert_allclose(v_world, [0.0, 11.67, 3.30], atol=0.005)
    odom = _odom_of(x, v_world)
    t, q = odom.twist.twist.linear, odom.pose.pose.orientation
    np.testing.assert_allclose([t.x, t.y, t.z], [12.09, 0.18, 1.01], atol=0.005)
    back = _rotate_by_quaternion((q.x, q.y, q.z, q.w), [t.x, t.y, t.z])
    np.testing.assert_allclose(back, v_world, atol=1e-12)


def test_body_velocity_along_a_climb_rotates_back_to_the_world_velocity() -> None:
    config = ClimbConfig(phi_deg=25.0)
    plant = Plant.from_config(config)
    x = initial_state(config)
    for k in range(300):
        if k % 50 == 0:
            v_world = ground_velocity_mps(x, plant.wind)
            odom = _odom_of(x, v_world)
            t, q = odom.twist.twist.linear, odom.pose.pose.orientation
            back = _rotate_by_quaternion((q.x, q.y, q.z, q.w), [t.x, t.y, t.z])
            np.testing.assert_allclose(back, v_world, atol=1e-9)
        x, _ = step_vehicle(x, 0.0, k, plant)

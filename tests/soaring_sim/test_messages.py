"""The vehicle's serialized messages equal the messages built field by field."""

from __future__ import annotations

import numpy as np
from nav_msgs.msg import Odometry
from rclpy.serialization import deserialize_message

from soaring_common.wire import TYPESTORE, cdr_bytes
from soaring_sim.climb import Plant, initial_state, step_vehicle
from soaring_sim.config import ClimbConfig
from soaring_sim.derived import derived_quantities
from soaring_sim.messages import VehicleWire, clock_msg, odom_msg, state_msg
from soaring_sim.model import ground_velocity_mps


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

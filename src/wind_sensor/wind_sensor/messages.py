"""/bird/state in, /sensor/measurement out."""

from __future__ import annotations

import math

from sensor_msgs.msg import JointState


def quantity_from_state(msg: JointState, quantity: str) -> float:
    """The value named ``quantity`` in a /bird/state message (NaN when it is missing)."""
    try:
        return float(msg.position[list(msg.name).index(quantity)])
    except (ValueError, IndexError):
        return math.nan


def measurement_msg(state: JointState, name: str, value: float) -> JointState:
    """One named value, stamped with the time of the state it measures."""
    msg = JointState()
    msg.header = state.header
    msg.name = [name]
    msg.position = [value]
    return msg

"""/bird/state in, /sensor/measurement out."""

from __future__ import annotations

import math
from collections.abc import Sequence

from sensor_msgs.msg import JointState

from soaring_common.contract import WORLD_FRAME, stamp_ns_of, time_msg
from soaring_common.hop import InputMessage
from soaring_common.wire import FramedTemplates


def quantity_from_state(msg: InputMessage, quantity: str) -> float:
    """The value named ``quantity`` in a /bird/state message (NaN when it is missing)."""
    try:
        return float(msg.position[list(msg.name).index(quantity)])
    except (ValueError, IndexError):
        return math.nan


def measurement_msg(stamp_ns: int, frame_id: str, name: str, value: float) -> JointState:
    """One named value, stamped with the time of the state it measures."""
    msg = JointState()
    msg.header.stamp = time_msg(stamp_ns)
    msg.header.frame_id = frame_id
    msg.name = [name]
    msg.position = [value]
    return msg


class MeasurementWire:
    """/sensor/measurement serialized for publishing (soaring_common.wire), with the header of
    the state measured."""

    def __init__(self, name: str) -> None:
        def build(stamp_ns: int, frame_id: str, values: Sequence[float]) -> JointState:
            return measurement_msg(stamp_ns, frame_id, name, values[0])
        self.templates = FramedTemplates(build, 1)
        self.templates.prepare(WORLD_FRAME)

    def measurement_bytes(self, state: InputMessage, value: float) -> bytes:
        return self.templates.serialize(stamp_ns_of(state.header.stamp), state.header.frame_id,
                                        (value,))

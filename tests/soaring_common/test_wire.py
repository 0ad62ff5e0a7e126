"""Serialized-message templates: patched bytes equal a fresh serialization, for any numbers;
the JointState reader reads what rclpy deserializes."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState

from soaring_common.contract import stamp_ns_of, time_msg
from soaring_common.wire import (
    TYPESTORE,
    CdrTemplate,
    FramedTemplates,
    JointStateReader,
    cdr_bytes,
)


def _joint_state(stamp_ns: int, frame_id: str, names: list[str], values) -> JointState:
    msg = JointState()
    msg.header.stamp = time_msg(stamp_ns)
    msg.header.frame_id = frame_id
    msg.name = names
    msg.position = [float(v) for v in values]
    return msg


NAMES = ['x', 'y', 'z', 'V_a', 'edot']


def _build(stamp_ns: int, values) -> JointState:
    return _joint_state(stamp_ns, 'world', NAMES, values)


def test_patched_bytes_equal_a_fresh_serialization() -> None:
    template = CdrTemplate(_build, len(NAMES))
    rng = np.random.default_rng(1)
    for stamp_ns in (0, 2_500_000, 3_000_000_001, 86_400 * 10**9 + 7):
        values = rng.normal(0.0, 100.0, len(NAMES)).tolist()
        data = template.serialize(stamp_ns, values)
        assert data == cdr_bytes(_build(stamp_ns, values))
        msg = deserialize_message(data, JointState)
        assert stamp_ns_of(msg.header.stamp) == stamp_ns
        assert list(msg.name) == NAMES and list(msg.position) == values
        TYPESTORE.deserialize_cdr(data, 'sensor_msgs/msg/JointState')  # strict reader accepts


def test_non_finite_values_come_through() -> None:
    template = CdrTemplate(_build, len(NAMES))
    msg = deserialize_message(template.serialize(5, [math.nan, math.inf, -math.inf, 0.0, -0.0]),
                              JointState)
    assert math.isnan(msg.position[0]) and msg.position[1] == math.inf
    assert msg.position[2] == -math.inf and math.copysign(1.0, msg.position[4]) == -1.0


def test_a_layout_that_depends_on_the_values_is_refused() -> None:
    def build(stamp_ns: int, values) -> JointState:  # the frame names the value
        return _joint_state(stamp_ns, f'at {values[0]:.0f}', ['v'], values)
    with pytest.raises(ValueError, match='layout'):
        CdrTemplate(build, 1)


def test_framed_templates_keep_each_frame_and_fall_back_beyond_the_cap() -> None:
    templates = FramedTemplates(lambda s, frame, v: _joint_state(s, frame, ['J'], v), 1)
    frames = [f'frame_{i}' for i in range(FramedTemplates.MAX_FRAMES + 3)] + ['', 'world']
    for i, frame in enumerate(frames):
        data = templates.serialize(1000 + i, frame, (0.25 * i,))
        msg = deserialize_message(data, JointState)
        assert msg.header.frame_id == frame and msg.position[0] == 0.25 * i
        assert stamp_ns_of(msg.header.stamp) == 1000 + i
        assert data == cdr_bytes(_joint_state(1000 + i, frame, ['J'], (0.25 * i,)))
    assert len(templates.templates) == FramedTemplates.MAX_FRAMES


def _random_joint_state(rng: random.Random) -> JointState:
    msg = JointState()
    msg.header.stamp.sec = rng.randrange(-2**31, 2**31)
    msg.header.stamp.nanosec = rng.randrange(0, 10**9)
    msg.header.frame_id = ''.join(rng.choice('ab_/é') for _ in range(rng.randrange(0, 9)))
    msg.name = [''.join(rng.choice('xyzµ') for _ in range(rng.randrange(0, 7)))
                for _ in range(rng.randrange(0, 5))]
    msg.position = [rng.uniform(-1e9, 1e9) for _ in range(rng.randrange(0, 4))]
    msg.velocity = [rng.uniform(-1, 1) for _ in range(rng.randrange(0, 4))]
    msg.effort = [rng.uniform(-1, 1) for _ in range(rng.randrange(0, 4))]
    return msg


def test_joint_state_reader_reads_what_rclpy_deserializes() -> None:
    """Random layouts (odd string lengths, empty arrays: every alignment case), each read twice
    so that the kept names are used too, against rclpy's own deserializer."""
    reader = JointStateReader()
    rng = random.Random(7)
    for _ in range(500):
        data = serialize_message(_random_joint_state(rng))
        expected = deserialize_message(data, JointState)
        for _ in range(2):
            view = reader.read(data)
            assert view is not None
            assert (view.header.stamp.sec, view.header.stamp.nanosec, view.header.frame_id) == (
                expected.header.stamp.sec, expected.header.stamp.nanosec,
                expected.header.frame_id)
            assert view.name == tuple(expected.name)
            assert view.position == tuple(expected.position)
            assert view.velocity == tuple(expected.velocity)
            assert view.effort == tuple(expected.effort)


def test_joint_state_reader_refuses_what_is_not_a_joint_state() -> None:
    reader = JointStateReader()
    data = serialize_message(_random_joint_state(random.Random(1)))
    assert reader.read(b'') is None
    assert reader.read(b'\x00\x00' + data[2:]) is None  # big-endian CDR: not read here
    assert reader.read(data[:20]) is None  # cut inside the names
    assert reader.read(b'\x00\x01\x00\x00' + b'\xff' * 40) is None

"""Messages serialized once and re-sent with new numbers: the publishers on the lockstep loop.

rclpy converts a Python message to C on every ``publish`` (for /bird/state, a JointState of 14
names, that is most of the publish cost). The graph's own messages keep their layout from one
message to the next (same names, frames and lengths), so each is serialized once, with rosbags'
CDR serializer, and later messages are that template with the stamp and the float64 values
written in place; ``Publisher.publish`` sends the bytes as they are.

A template is found by building the message twice with distinct sentinel numbers (through the
node's own rclpy message builder, so there is one definition of each message) and checked at
once: a patched copy must equal the bytes rosbags serializes for the same numbers.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from rosbags.typesys import Stores, get_typestore

from .simtime import split_stamp

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
MessageBuilder = Callable[[int, Sequence[float]], Any]
"""(stamp_ns, values) -> an rclpy message."""

_SENTINEL_STAMP_NS = (0x1234_5678 * 1_000_000_000, 0x3A2B_3C4D)
_STAMP = struct.Struct('<iI')


def type_name(msg: Any) -> str:
    """'pkg/msg/Name' of an rclpy message."""
    return f'{type(msg).__module__.split(".")[0]}/msg/{type(msg).__name__}'


def to_rosbags(msg: Any) -> Any:
    """The rosbags message equal to an rclpy message (nested messages and arrays included)."""
    cls = TYPESTORE.types[type_name(msg)]
    fields = {}
    for name, field_type in msg.get_fields_and_field_types().items():
        value = getattr(msg, name)
        if hasattr(value, 'get_fields_and_field_types'):
            fields[name] = to_rosbags(value)
        elif isinstance(value, (list, tuple)) and value and hasattr(value[0],
                                                                    'get_fields_and_field_types'):
            fields[name] = [to_rosbags(v) for v in value]
        elif field_type.startswith('sequence<') or field_type.endswith(']'):
            if field_type in ('sequence<string>',) or field_type.startswith('string['):
                fields[name] = list(value)
            else:
                fields[name] = np.asarray(value, dtype=_numpy_dtype(field_type))
        else:
            fields[name] = value
    return cls(**fields)


def _numpy_dtype(field_type: str) -> str:
    element = field_type.removeprefix('sequence<').split('>')[0].split('[')[0]
    return {'double': 'float64', 'float': 'float32', 'int8': 'int8', 'uint8': 'uint8',
            'octet': 'uint8', 'int16': 'int16', 'uint16': 'uint16', 'int32': 'int32',
            'uint32': 'uint32', 'int64': 'int64', 'uint64': 'uint64', 'boolean': 'bool'}[element]


def cdr_bytes(msg: Any) -> bytes:
    """The CDR serialization of an rclpy or a rosbags message, as it crosses DDS (rclpy's own
    serialize_message may leave trailing bytes that strict readers such as rosbags refuse)."""
    if hasattr(msg, '__msgtype__'):  # a rosbags message already
        return bytes(TYPESTORE.serialize_cdr(msg, msg.__msgtype__))
    return bytes(TYPESTORE.serialize_cdr(to_rosbags(msg), type_name(msg)))


class CdrTemplate:
    """Serialized messages of one fixed layout: ``serialize(stamp_ns, values)`` -> bytes, and
    many at once as rows of a uint8 array (``serialize_rows``, ``values_of_rows``)."""

    def __init__(self, build: MessageBuilder, n_values: int) -> None:
        rng = np.random.default_rng(20260214)
        sentinels = rng.uniform(1e3, 1e6, n_values)
        template = cdr_bytes(build(_SENTINEL_STAMP_NS[0] + _SENTINEL_STAMP_NS[1], sentinels))
        self.template = bytearray(template)
        self.stamp_offset = _unique_offset(template, _STAMP.pack(*split_stamp(
            _SENTINEL_STAMP_NS[0] + _SENTINEL_STAMP_NS[1])), 'stamp')
        offsets = [_unique_offset(template, struct.pack('<d', v), f'value {i}')
                   for i, v in enumerate(sentinels)]
        self.runs = _contiguous_runs(offsets)
        check_values = rng.uniform(-1e3, 1e3, n_values)
        expected = cdr_bytes(build(123_456_789_012, check_values))
        if self.serialize(123_456_789_012, check_values) != expected:
            raise ValueError('message layout depends on its values; it cannot be templated')

    def serialize(self, stamp_ns: int, values: Sequence[float]) -> bytes:
        """The message with this stamp and these values, serialized."""
        buf = self.template.copy()
        _STAMP.pack_into(buf, self.stamp_offset, *split_stamp(stamp_ns))
        for offset, first, packer in self.runs:
            packer.pack_into(buf, offset, *values[first:first + packer.size // 8])
        return bytes(buf)


    def serialize_rows(self, stamps_ns: np.ndarray, values: np.ndarray) -> np.ndarray:
        """One serialized message per stamp and row of ``values``: shape (n, message bytes)."""
        stamps = np.asarray(stamps_ns, dtype=np.int64)
        rows = np.tile(np.frombuffer(bytes(self.template), dtype=np.uint8), (len(stamps), 1))
        at = self.stamp_offset
        rows[:, at:at + 4].view('<i4')[:, 0] = stamps // 1_000_000_000
        rows[:, at + 4:at + 8].view('<u4')[:, 0] = stamps % 1_000_000_000
        values = np.asarray(values, dtype=np.float64)
        for offset, first, packer in self.runs:
            count = packer.size // 8
            rows[:, offset:offset + 8 * count].view('<f8')[:] = values[:, first:first + count]
        return rows

    def values_of_rows(self, rows: np.ndarray) -> np.ndarray | None:
        """The values of messages given as rows of bytes, shape (n, values); None unless every
        row has this layout (all bytes but the stamp and the values equal the template's)."""
        template = np.frombuffer(bytes(self.template), dtype=np.uint8)
        if rows.ndim != 2 or rows.shape[1] != len(template):
            return None
        fixed = np.ones(len(template), dtype=bool)
        fixed[self.stamp_offset:self.stamp_offset + 8] = False
        for offset, _, packer in self.runs:
            fixed[offset:offset + packer.size] = False
        if not np.array_equal(rows[:, fixed], np.broadcast_to(template[fixed],
                                                               (len(rows), fixed.sum()))):
            return None
        return np.hstack([np.ascontiguousarray(rows[:, offset:offset + packer.size]).view('<f8')
                          for offset, _, packer in self.runs]).reshape(len(rows), -1)


def _unique_offset(data: bytes, pattern: bytes, what: str) -> int:
    offset = data.find(pattern)
    if offset < 0 or data.find(pattern, offset + 1) >= 0:
        raise ValueError(f'{what} not found once in the serialized template')
    return offset


def _contiguous_runs(offsets: list[int]) -> list[tuple[int, int, struct.Struct]]:
    """(byte offset, first value index, packer) for each run of adjacent float64 values."""
    runs: list[tuple[int, int, struct.Struct]] = []
    start = 0
    for i in range(1, len(offsets) + 1):
        if i == len(offsets) or offsets[i] != offsets[i - 1] + 8:
            runs.append((offsets[start], start, struct.Struct(f'<{i - start}d')))
            start = i
    return runs


FramedBuilder = Callable[[int, str, Sequence[float]], Any]
"""(stamp_ns, frame_id, values) -> an rclpy message."""


class FramedTemplates:
    """Templates of one message per header frame_id, for a node that copies its input's header
    (the sensor, the ESC): a frame_id is one more part of the layout."""

    MAX_FRAMES = 16
    """Beyond this many frame ids (a strange upstream), messages are serialized one by one."""

    def __init__(self, build: FramedBuilder, n_values: int) -> None:
        self.build = build
        self.n_values = n_values
        self.templates: dict[str, CdrTemplate | None] = {}

    def prepare(self, frame_id: str) -> None:
        """Build the template of ``frame_id`` now rather than at its first message."""
        if frame_id not in self.templates and len(self.templates) < self.MAX_FRAMES:
            try:
                self.templates[frame_id] = CdrTemplate(
                    lambda s, v: self.build(s, frame_id, v), self.n_values)
            except ValueError:  # e.g. a frame_id that happens to hold a sentinel's bytes
                self.templates[frame_id] = None

    def serialize(self, stamp_ns: int, frame_id: str, values: Sequence[float]) -> bytes:
        """The message with this stamp, frame and values, serialized."""
        self.prepare(frame_id)
        template = self.templates.get(frame_id)
        if template is None:
            return cdr_bytes(self.build(stamp_ns, frame_id, values))
        return template.serialize(stamp_ns, values)


class Stamp:
    """builtin_interfaces/Time as plain ints."""

    __slots__ = ('sec', 'nanosec')

    def __init__(self, sec: int, nanosec: int) -> None:
        self.sec, self.nanosec = sec, nanosec


class Header:
    """std_msgs/Header as plain values."""

    __slots__ = ('stamp', 'frame_id')

    def __init__(self, stamp: Stamp, frame_id: str) -> None:
        self.stamp, self.frame_id = stamp, frame_id


class JointStateView:
    """The fields of a sensor_msgs/JointState as plain Python values (tuples for the arrays),
    read by the same attribute names as the rclpy message."""

    __slots__ = ('header', 'name', 'position', 'velocity', 'effort')

    def __init__(self, header: Header, name: tuple[str, ...], position: tuple[float, ...],
                 velocity: tuple[float, ...], effort: tuple[float, ...]) -> None:
        self.header, self.name = header, name
        self.position, self.velocity, self.effort = position, velocity, effort


_U32 = struct.Struct('<I')
_CDR_LE = (b'\x00\x01', b'\x00\x03')
"""Encapsulation ids of little-endian plain CDR and PL_CDR (what rmw_fastrtps writes)."""


def _aligned(pos: int, size: int) -> int:
    """``pos`` rounded up to a multiple of ``size`` counted after the 4-byte encapsulation."""
    return 4 + (pos - 4 + size - 1) // size * size


def _cdr_string(data: bytes, pos: int) -> tuple[str, int]:
    pos = _aligned(pos, 4)
    (length,) = _U32.unpack_from(data, pos)
    end = pos + 4 + length
    if length < 1 or end > len(data) or data[end - 1] != 0:
        raise ValueError('not a CDR string')
    return data[pos + 4:end - 1].decode(), end


def _cdr_doubles(data: bytes, pos: int) -> tuple[tuple[float, ...], int]:
    pos = _aligned(pos, 4)
    (count,) = _U32.unpack_from(data, pos)
    pos += 4
    if not count:
        return (), pos
    pos = _aligned(pos, 8)
    if pos + 8 * count > len(data):
        raise ValueError('sequence runs past the message')
    return struct.unpack_from(f'<{count}d', data, pos), pos + 8 * count


class JointStateReader:
    """sensor_msgs/JointState read from its serialized (CDR) bytes, for a node that takes its
    input raw: several times cheaper than rclpy's conversion into a message object, which runs
    the generated Python setters of every field. The names of the last message are kept, so a
    stream of one layout decodes them once. ``read`` gives None for bytes that are not a
    little-endian CDR JointState; the caller then deserializes them with rclpy."""

    def __init__(self) -> None:
        self._names: tuple[bytes, tuple[str, ...]] | None = None

    def read(self, data: bytes) -> JointStateView | None:
        """The message in ``data``, or None."""
        try:
            if data[:2] not in _CDR_LE:
                return None
            sec, nanosec = _STAMP.unpack_from(data, 4)
            frame_id, pos = _cdr_string(data, 12)
            pos = _aligned(pos, 4)
            known = self._names
            if known is not None and data.startswith(known[0], pos):
                names, pos = known[1], pos + len(known[0])
            else:
                start = pos
                (count,) = _U32.unpack_from(data, pos)
                pos += 4
                if count > len(data):
                    raise ValueError('sequence runs past the message')
                decoded = []
                for _ in range(count):
                    name, pos = _cdr_string(data, pos)
                    decoded.append(name)
                names = tuple(decoded)
                self._names = (bytes(data[start:pos]), names)
            position, pos = _cdr_doubles(data, pos)
            velocity, pos = _cdr_doubles(data, pos)
            effort, pos = _cdr_doubles(data, pos)
        except (struct.error, UnicodeDecodeError, ValueError):
            return None
        return JointStateView(Header(Stamp(sec, nanosec), frame_id), names, position,
                              velocity, effort)


@dataclass(frozen=True, kw_only=True)
class JointStateColumns:
    """A stream of JointState messages of one layout as arrays: stamps (ns), the names, and
    the position and velocity rows."""

    stamp_ns: np.ndarray
    names: tuple[str, ...]
    position: np.ndarray
    velocity: np.ndarray


def joint_state_columns(messages: Sequence[bytes]) -> JointStateColumns | None:
    """The serialized JointStates ``messages`` as arrays, read at once where every message has
    the first one's layout (its length, frame, names and array sizes: a stream a node wrote),
    None otherwise (the caller reads them one by one). A stream of a million messages reads in
    a fraction of a second this way."""
    if not messages:
        return None
    first = JointStateReader().read(messages[0])
    if first is None:
        return None
    length = len(messages[0])
    if any(len(m) != length for m in messages):
        return None
    layout = _layout(messages[0], len(first.position), len(first.velocity))
    if layout is None:
        return None
    position_at, velocity_at = layout
    block = np.frombuffer(b''.join(messages), dtype=np.uint8).reshape(len(messages), length)
    # everything between the stamp and the first position is the layout: it must not vary
    if not (block[:, 12:position_at] == block[0, 12:position_at]).all():
        return None
    stamps = np.ascontiguousarray(block[:, 4:12]).view('<i4').reshape(-1, 2)
    stamp_ns = stamps[:, 0].astype(np.int64) * 1_000_000_000 + stamps[:, 1].view('<u4')

    def doubles(at: int, count: int) -> np.ndarray:
        if not count:
            return np.zeros((len(messages), 0))
        return np.ascontiguousarray(block[:, at:at + 8 * count]).view('<f8').reshape(-1, count)
    return JointStateColumns(stamp_ns=stamp_ns, names=first.name,
                             position=doubles(position_at, len(first.position)),
                             velocity=doubles(velocity_at, len(first.velocity)))


def _layout(data: bytes, n_position: int, n_velocity: int) -> tuple[int, int] | None:
    """(where the positions and the velocities start) in a JointState's CDR bytes."""
    try:
        _, pos = _cdr_string(data, 12)
        pos = _aligned(pos, 4)
        (count,) = _U32.unpack_from(data, pos)
        pos += 4
        for _ in range(count):
            _, pos = _cdr_string(data, pos)
        starts = []
        for size in (n_position, n_velocity):
            pos = _aligned(pos, 4) + 4
            if size:
                pos = _aligned(pos, 8)
            starts.append(pos)
            pos += 8 * size
        return starts[0], starts[1]
    except (struct.error, UnicodeDecodeError, ValueError):
        return None

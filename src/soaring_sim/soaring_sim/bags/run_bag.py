"""rosbag2 bags of a run: writing serialized messages as they crossed DDS, and reading them back.

Bags are rosbag2 directories (metadata.yaml version 9, MCAP storage) written with rosbags. The
run's settings sit in ``custom_data['soaring.run']`` as JSON. Chunks are zstd-compressed by
default (MCAP chunk compression, what ``ros2 bag record --storage-preset-profile zstd_fast``
writes; metadata.yaml then names no bag-level compression), and a bag can be split into several
MCAP files by size or by log-time span, as ``ros2 bag record --max-bag-size`` and
``--max-bag-duration`` split theirs.
"""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from rosbags.highlevel import AnyReader
from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.enums import CompressionFormat, CompressionMode
from rosbags.typesys import Stores, get_typestore

from soaring_common.run_settings import SETTINGS_MSGTYPE, parse_report
from soaring_common.simtime import NS_PER_S, stamp_ns_of
from soaring_common.topics import END_TOPIC, SETTINGS_TOPIC
from soaring_common.wire import joint_state_columns
from soaring_sim.bags.errors import BagError, error_line, one_line  # noqa: F401 (re-exported)
from soaring_sim.bags.rosbags_private import (
    McapFileWriter,
    custom_data,
    flush_chunk,
    require_writer_attributes,
    written_bytes,
)
from soaring_sim.core.model import FloatArray

RUN_KEY = 'soaring.run'
RUN_SIDECAR = 'soaring_run.json'
"""The run settings are also written beside the MCAP file when the bag opens: metadata.yaml only
appears at close, and ``soaring bag recover`` restores them from here after a crash."""
TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
STAMPED_TYPES = frozenset(
    {'sensor_msgs/msg/JointState', 'nav_msgs/msg/Odometry', 'rosgraph_msgs/msg/Clock'}
)
"""Types whose CDR payload starts with a builtin_interfaces/Time (header stamp or clock)."""


def cdr_leading_stamp_ns(data: bytes | memoryview) -> int:
    """The Time that opens a little-endian CDR payload (after the 4-byte encapsulation), in ns."""
    sec, nanosec = struct.unpack_from('<iI', data, 4)
    return sec * NS_PER_S + nanosec


def reliable_qos(*, depth: int, transient_local: bool) -> Qos:
    """The QoS the project's publishers offer, in rosbags' form for metadata.yaml."""
    infinite = QosTime(sec=0x7FFFFFFF, nsec=0xFFFFFFFF)
    return Qos(
        history=QosHistory.KEEP_LAST,
        depth=depth,
        reliability=QosReliability.RELIABLE,
        durability=QosDurability.TRANSIENT_LOCAL if transient_local else QosDurability.VOLATILE,
        deadline=infinite,
        lifespan=infinite,
        liveliness=QosLiveliness.AUTOMATIC,
        liveliness_lease_duration=infinite,
        avoid_ros_namespace_conventions=False,
    )


class _McapFile(McapFileWriter):
    """rosbags' MCAP storage writer on a named file, remembering the schemas and channels it
    was given so that the next file of a split bag can start with them."""

    def __init__(self, file: Path, compression: CompressionMode) -> None:
        super().__init__(file, compression)
        self.added: list[tuple[Any, str | None]] = []
        self.start_ns, self.end_ns, self.count = 0, 0, 0

    def add_msgtype(self, connection: Any) -> None:
        super().add_msgtype(connection)
        self.added.append((connection, None))

    def add_connection(self, connection: Any, offered_qos_profiles: str) -> None:
        super().add_connection(connection, offered_qos_profiles)
        self.added.append((connection, offered_qos_profiles))

    def replay(self, added: list[tuple[Any, str | None]]) -> None:
        for connection, qos in added:
            if qos is None:
                self.add_msgtype(connection)
            else:
                self.add_connection(connection, qos)

    def note(self, timestamp_ns: int) -> None:
        if not self.count:
            self.start_ns = self.end_ns = timestamp_ns
        self.start_ns, self.end_ns = min(self.start_ns, timestamp_ns), max(self.end_ns,
                                                                           timestamp_ns)
        self.count += 1

    def size_bytes(self) -> int:
        """Bytes written so far, the pending chunk counted uncompressed."""
        return written_bytes(self)


class SplitWriter(Writer):
    """rosbags' Writer writing ``<bag>_0.mcap``, ``<bag>_1.mcap``, ...: a new file starts when
    the current one has reached ``max_bag_size_bytes`` (the pending chunk counted uncompressed)
    or spans ``max_bag_duration_ns`` of log time (0: no limit). Each file is a complete MCAP
    file with its own schemas, channels, index and statistics; metadata.yaml lists them all."""

    def __init__(self, path: Path, *, max_bag_size_bytes: int = 0,
                 max_bag_duration_ns: int = 0) -> None:
        super().__init__(path, version=9, storage_plugin=StoragePlugin.MCAP)
        self.max_bag_size_bytes = max_bag_size_bytes
        self.max_bag_duration_ns = max_bag_duration_ns
        self.closed_files: list[_McapFile] = []
        require_writer_attributes(self)

    def open(self) -> None:
        try:
            self.path.mkdir(mode=0o755, parents=True)
        except FileExistsError:
            raise BagError(f'bag {self.path} already exists') from None
        self.storage = self._new_file()

    def _new_file(self) -> _McapFile:
        index = len(self.closed_files)
        return _McapFile(self.path / f'{self.path.name}_{index}.mcap', self.compression_mode)

    def write(self, connection: Any, timestamp: int, data: bytes | memoryview) -> None:
        current = self.storage
        assert isinstance(current, _McapFile)
        if current.count and (
                (self.max_bag_size_bytes and current.size_bytes() >= self.max_bag_size_bytes)
                or (self.max_bag_duration_ns
                    and timestamp - current.start_ns >= self.max_bag_duration_ns)):
            current.close(self.version, _file_metadata(current))
            self.closed_files.append(current)
            self.storage = self._new_file()
            self.storage.replay(current.added)
        super().write(connection, timestamp, data)
        self.storage.note(timestamp)  # type: ignore[union-attr]

    def close(self) -> None:
        last = self.storage
        assert isinstance(last, _McapFile)
        super().close()
        files = [*self.closed_files, last]
        if len(files) == 1:
            return
        doc = yaml.safe_load(self.metapath.read_text())
        info = doc['rosbag2_bagfile_information']
        info['relative_file_paths'] = [f.path.name for f in files]
        info['files'] = [_file_entry(f) for f in files]
        tmp = self.metapath.with_suffix('.yaml.tmp')
        tmp.write_text(yaml.safe_dump(doc, sort_keys=False))
        tmp.replace(self.metapath)


def _file_entry(f: _McapFile) -> dict[str, Any]:
    return {'path': f.path.name, 'starting_time': {'nanoseconds_since_epoch': f.start_ns},
            'duration': {'nanoseconds': f.end_ns - f.start_ns}, 'message_count': f.count}


def _file_metadata(f: _McapFile) -> str:
    """The rosbag2 metadata record stored inside a closed file of a split bag (its own span)."""
    return yaml.safe_dump({'version': 9, 'storage_identifier': 'mcap',
                           'relative_file_paths': [f.path.name], 'files': [_file_entry(f)],
                           'message_count': f.count}, sort_keys=False).strip()


class BagRecorder:
    """Append serialized messages to a new MCAP rosbag2 bag; close() writes metadata.yaml.

    ``compress``: zstd chunk compression (the default). ``max_bag_size_bytes`` /
    ``max_bag_duration_ns`` > 0: split into several MCAP files (``SplitWriter``).
    """

    def __init__(self, path: Path, custom_data: dict[str, str], *, compress: bool = True,
                 max_bag_size_bytes: int = 0, max_bag_duration_ns: int = 0) -> None:
        if path.exists():
            raise BagError(f'bag {path} already exists')
        self._path = path
        if max_bag_size_bytes or max_bag_duration_ns:
            self._writer: Writer = SplitWriter(path, max_bag_size_bytes=max_bag_size_bytes,
                                               max_bag_duration_ns=max_bag_duration_ns)
        else:
            self._writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
        if compress:
            self._writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        for key, value in custom_data.items():
            self._writer.set_custom_data(key, value)
        self._writer.open()
        if RUN_KEY in custom_data:
            (path / RUN_SIDECAR).write_text(custom_data[RUN_KEY])
        self._connections: dict[str, Any] = {}
        self.counts: dict[str, int] = {}

    def set_custom_data(self, key: str, value: str) -> None:
        """Set (or replace) one custom_data entry before close; the run's entry is also written
        to the sidecar at once, so that a killed recorder's bag keeps it."""
        self._writer.set_custom_data(key, value)
        if key == RUN_KEY:
            (self._path / RUN_SIDECAR).write_text(value)

    def add_topic(self, topic: str, msgtype: str, qos: Qos) -> None:
        """Register a topic once, before its first message."""
        self._connections[topic] = self._writer.add_connection(
            topic, msgtype, typestore=TYPESTORE, offered_qos_profiles=[qos]
        )
        self.counts[topic] = 0

    def write(self, topic: str, timestamp_ns: int, data: bytes | memoryview) -> None:
        """Store one serialized message as received."""
        self._writer.write(self._connections[topic], timestamp_ns, data)
        self.counts[topic] += 1

    def flush_chunk(self) -> None:
        """Close the pending MCAP chunk and push it to the OS, so that a killed process loses
        only what came after (rosbags closes a chunk only at 1 MiB on its own)."""
        if self._writer is not None:
            flush_chunk(self._writer)

    def close(self) -> None:
        """Finish the MCAP file and write metadata.yaml (safe to call twice)."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None  # type: ignore[assignment]


@dataclass(kw_only=True)
class JointStream:
    """One JointState topic as arrays: stamps, the name list, and position/velocity rows."""

    stamp_ns: np.ndarray
    names: list[str]
    position: FloatArray
    velocity: FloatArray

    def __len__(self) -> int:
        return len(self.stamp_ns)

    def position_of(self, name: str) -> FloatArray:
        """The position column of ``name``."""
        return self.position[:, self.names.index(name)]

    def columns(self) -> dict[str, FloatArray]:
        """Each named position column, plus ``t`` (stamps in s)."""
        named = {name: self.position[:, i] for i, name in enumerate(self.names)}
        return named | {'t': self.stamp_ns / NS_PER_S}


@dataclass(kw_only=True)
class RunRecord:
    """What a run bag holds: its settings, each JointState topic as arrays, the nodes'
    settings reports and the vehicle's end report (None when the bag has none: an interrupted
    run, or a bag of a graph that sends none, ``end_topic`` False)."""

    run: dict[str, Any]
    streams: dict[str, JointStream] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    reports: list[dict[str, Any]] = field(default_factory=list)
    end: dict[str, Any] | None = None
    end_topic: bool = False

    @property
    def end_reason(self) -> str:
        """How the run ended: the vehicle's reason; 'interrupted' when a bag that records
        /run/end has none (the vehicle never said); 'unknown' for a bag without the topic."""
        if self.end is not None:
            return str(self.end.get('reason', 'unknown'))
        return 'interrupted' if self.end_topic else 'unknown'

    @property
    def interrupted(self) -> bool | None:
        """Whether the run stopped before its climb ended (None: the bag cannot say)."""
        reason = self.end_reason
        return None if reason == 'unknown' else reason in ('interrupted', 'failed')


def read_custom_run(bag: Path) -> dict[str, Any]:
    """The JSON object under custom_data['soaring.run'] ({} when absent)."""
    with _open_reader(bag) as reader:
        return _run_from_reader(reader)


def read_run(bag: Path) -> RunRecord:
    """Read a run bag; JointState topics become JointStream arrays (a stream of one layout
    read at once from its bytes: soaring_common.wire.joint_state_columns; any other message by
    message)."""
    with _open_reader(bag) as reader:
        record = RunRecord(run=_run_from_reader(reader))
        rows: dict[str, list[Any]] = {}
        for connection in reader.connections:
            record.counts[connection.topic] = record.counts.get(connection.topic, 0)
        joint = [c for c in reader.connections if c.msgtype == 'sensor_msgs/msg/JointState']
        texts = {c.id: c.topic for c in reader.connections
                 if c.topic in (SETTINGS_TOPIC, END_TOPIC) and c.msgtype == SETTINGS_MSGTYPE}
        record.end_topic = END_TOPIC in texts.values()
        try:
            for connection, _, raw in reader.messages(connections=reader.connections):
                record.counts[connection.topic] += 1
                if connection in joint:
                    rows.setdefault(connection.topic, []).append(bytes(raw))
                elif connection.id in texts:
                    _take_report(record, connection.topic,
                                 reader.deserialize(raw, connection.msgtype).data)
        except Exception as exc:  # a damaged chunk or message, whatever rosbags calls it
            raise BagError(f'cannot read bag {bag}: {one_line(exc)}') from None
        for topic, raws in rows.items():
            record.streams[topic] = _joint_stream(reader, raws, bag)
        return record


def _joint_stream(reader: AnyReader, raws: list[bytes], bag: Path) -> JointStream:
    """One JointState topic's messages as arrays."""
    columns = joint_state_columns(raws)
    if columns is not None:
        return JointStream(stamp_ns=columns.stamp_ns, names=list(columns.names),
                           position=columns.position, velocity=columns.velocity)
    try:
        msgs = [reader.deserialize(raw, 'sensor_msgs/msg/JointState') for raw in raws]
    except Exception as exc:  # a damaged message, whatever rosbags calls it
        raise BagError(f'cannot read bag {bag}: {one_line(exc)}') from None
    return JointStream(
        stamp_ns=np.array([stamp_ns_of(m.header.stamp) for m in msgs], dtype=np.int64),
        names=list(msgs[0].name), position=_rows(m.position for m in msgs),
        velocity=_rows(m.velocity for m in msgs))


def _take_report(record: RunRecord, topic: str, text: str) -> None:
    """A /run/settings or /run/end message into ``record`` (a malformed one is left out)."""
    try:
        if topic == SETTINGS_TOPIC:
            record.reports.append(parse_report(text))
            return
        end = json.loads(text)
    except ValueError:
        return
    if isinstance(end, dict):
        record.end = end


def _rows(arrays: Any) -> FloatArray:
    rows = [np.asarray(a, dtype=np.float64) for a in arrays]
    width = max((len(r) for r in rows), default=0)
    out = np.full((len(rows), width), np.nan)
    for i, r in enumerate(rows):
        out[i, : len(r)] = r
    return out


def _run_from_reader(reader: AnyReader) -> dict[str, Any]:
    text = custom_data(reader).get(RUN_KEY)
    if not text:
        return {}
    try:
        value = json.loads(text)
    except json.JSONDecodeError as exc:
        raise BagError(f'custom_data {RUN_KEY!r} is not JSON: {exc}') from None
    return value if isinstance(value, dict) else {}


class _open_reader:
    """AnyReader as a context manager whose failures are one-line BagErrors, worded as
    ``soaring bag info`` and ``play`` word them (with the ``soaring bag recover`` hint where a
    recovery would help: a truncated file, or no metadata.yaml), rosbags' own words otherwise."""

    def __init__(self, bag: Path) -> None:
        self.bag = Path(bag)
        self.reader: AnyReader | None = None

    def __enter__(self) -> AnyReader:
        if not self.bag.exists():
            raise BagError(f'no such bag: {self.bag}')
        try:
            self.reader = AnyReader([self.bag], default_typestore=TYPESTORE)
            self.reader.open()
        except Exception as exc:  # rosbags raises several unrelated types for bad files
            from soaring_sim.bags.inspect import bag_problem  # (inspect imports this module)

            raise BagError(bag_problem(self.bag)
                           or f'cannot read bag {self.bag}: {one_line(exc)}') from None
        return self.reader

    def __exit__(self, *exc: object) -> None:
        if self.reader is not None:
            self.reader.close()

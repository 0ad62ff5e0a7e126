"""The bag of a sweep: one JointState per simulated climb and per kept climb's resample.

Topics (sensor_msgs/msg/JointState, ``name`` = the field names below, ``position`` = values;
indices are floats on the wire and integers once read back):

- ``/sweep/climb``: one message per simulated climb, fields CLIMB_FIELDS;
- ``/sweep/sample``: one message per data point (a kept climb's resample whose drawn instant
  passed the sample filter), fields SAMPLE_FIELDS: V_g and V_wf by the default definitions of
  soaring_sim.core.sample_quantities (horizontal ground speed, wind along the ground track), and the
  inertial velocity (xdot, ydot, zdot), the wind W at the bird's height, the flight path angle
  and heading from which any other definition is recomputed.

``species`` and ``objective`` are indices into the lists of ``custom_data['soaring.sweep']``
(JSON: the sweep config, the index tables, the code version, the counts); ``end_code`` is
1 + index into its ``end_reasons``. Stamps: climb id in microseconds, and the sample of
resample r of that climb r + 1 ns later, so both topics run in climb order. MCAP chunks are
zstd-compressed (rosbag2's storage compression).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.enums import CompressionFormat, CompressionMode

from soaring_common.wire import CdrTemplate
from soaring_sim.bags.rosbags_private import custom_data, write_messages
from soaring_sim.bags.run_bag import TYPESTORE, BagError, one_line, reliable_qos

SWEEP_KEY = 'soaring.sweep'
CLIMB_TOPIC = '/sweep/climb'
SAMPLE_TOPIC = '/sweep/sample'
JOINT_STATE = 'sensor_msgs/msg/JointState'
INITIAL_FIELDS = ('VW_ref_mps', 'z0_m', 'V0_mps', 'phi_deg', 'psi0_deg', 'CL0')
CLIMB_FIELDS = ('climb_id', 'species', 'objective', *INITIAL_FIELDS, 'delta_E_J', 'n_max',
                't_f_s', 'end_code', 'steps')
SAMPLE_FIELDS = ('climb_id', 'resample', 'species', 'objective', 'VW_ref_mps', 't_s', 'V_a',
                 'V_g', 'V_wf', 'z', 'psi_deg', 'gamma_deg', 'xdot', 'ydot', 'zdot', 'W')
"""Units: m/s for speeds and velocity components, s, m, deg."""
INTEGER_FIELDS = frozenset({'climb_id', 'resample', 'species', 'objective', 'end_code', 'steps'})
NS_PER_CLIMB = 1000
"""Stamp of climb i: i microseconds; its resample r: i us + (r + 1) ns."""


def climb_stamps_ns(ids: np.ndarray) -> np.ndarray:
    return np.asarray(ids, dtype=np.int64) * NS_PER_CLIMB


def sample_stamps_ns(ids: np.ndarray, resample: np.ndarray) -> np.ndarray:
    return climb_stamps_ns(ids) + np.asarray(resample, dtype=np.int64) + 1


def _layout(names: tuple[str, ...]) -> CdrTemplate:
    """The CDR template of a JointState with these names, an empty frame id and no velocity
    or effort: where the stamp and the position values sit in its payload."""
    return CdrTemplate(lambda stamp_ns, values: _joint_state(names, values, stamp_ns),
                       len(names))


def _joint_state(names: tuple[str, ...], values: np.ndarray, stamp_ns: int) -> Any:
    types = TYPESTORE.types
    stamp = types['builtin_interfaces/msg/Time'](sec=stamp_ns // 1_000_000_000,
                                                 nanosec=stamp_ns % 1_000_000_000)
    return types[JOINT_STATE](
        header=types['std_msgs/msg/Header'](stamp=stamp, frame_id=''), name=list(names),
        position=np.asarray(values, dtype=np.float64), velocity=np.zeros(0),
        effort=np.zeros(0))


class SweepBagWriter:
    """Write a sweep bag: rows of the two topics, then custom_data at close."""

    def __init__(self, path: Path) -> None:
        self._writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
        self._writer.open()
        qos = reliable_qos(depth=10, transient_local=False)
        self._topics = {
            topic: (self._writer.add_connection(topic, JOINT_STATE, typestore=TYPESTORE,
                                                offered_qos_profiles=[qos]), _layout(names))
            for topic, names in ((CLIMB_TOPIC, CLIMB_FIELDS), (SAMPLE_TOPIC, SAMPLE_FIELDS))}
        self.counts = dict.fromkeys(self._topics, 0)

    def write(self, rows: dict[str, tuple[np.ndarray, np.ndarray]]) -> None:
        """Write {topic: (stamps_ns (n,), values (n, fields))}, all topics merged by stamp
        (rosbags_private.write_messages: the file Writer.write would write, message by
        message, without a Python call per message)."""
        topics = []
        for topic, (topic_stamps, values) in rows.items():
            connection, layout = self._topics[topic]
            topics.append((connection, np.asarray(topic_stamps, dtype=np.int64),
                           layout.serialize_rows(topic_stamps, values)))
            self.counts[topic] += len(topic_stamps)
        write_messages(self._writer, topics)

    def close(self, custom: dict[str, Any]) -> None:
        self._writer.set_custom_data(SWEEP_KEY, json.dumps(custom))
        self._writer.close()

    def abort(self) -> None:
        """Close the file without its summary (the bag is to be thrown away)."""
        storage = getattr(self._writer, 'storage', None)
        if storage is not None:
            storage.abort()


@dataclass(kw_only=True)
class SweepRecord:
    """A sweep bag read back: ``climbs`` and ``samples`` as columns by field name (integer
    fields as int64), and ``meta`` (custom_data['soaring.sweep'])."""

    climbs: dict[str, np.ndarray] = field(default_factory=dict)
    samples: dict[str, np.ndarray] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)

    def species(self, table: str = 'climbs') -> np.ndarray:
        """Species names of a table's rows."""
        return np.asarray(self.meta['species'])[getattr(self, table)['species']]

    def objectives(self, table: str = 'climbs') -> np.ndarray:
        return np.asarray(self.meta['objectives'])[getattr(self, table)['objective']]


def read_sweep(bag: Path) -> SweepRecord:
    """Read a sweep bag into columns (BagError with one line if it is not one)."""
    bag = Path(bag)
    if not bag.exists():
        raise BagError(f'no such bag: {bag}')
    tables = {CLIMB_TOPIC: CLIMB_FIELDS, SAMPLE_TOPIC: SAMPLE_FIELDS}
    try:
        with AnyReader([bag], default_typestore=TYPESTORE) as reader:
            meta = _meta(reader)
            wanted = [c for c in reader.connections if c.topic in tables]
            blocks = {t: _Blocks(reader, names) for t, names in tables.items()}
            for connection, _, raw in reader.messages(connections=wanted):
                blocks[connection.topic].add(raw)
            columns = {t: blocks[t].columns() for t in tables}
    except BagError:
        raise
    except Exception as exc:  # rosbags raises several unrelated types for bad files
        raise BagError(f'cannot read sweep bag {bag}: {one_line(exc)}') from None
    return SweepRecord(climbs=columns[CLIMB_TOPIC], samples=columns[SAMPLE_TOPIC], meta=meta)


class _Blocks:
    """Payloads of one topic turned into value rows a block at a time (memory stays that of
    the values, not of the payloads)."""

    BLOCK = 1 << 16

    def __init__(self, reader: AnyReader, names: tuple[str, ...]) -> None:
        self.reader, self.names, self.layout = reader, names, _layout(names)
        self.pending: list[bytes] = []
        self.done: list[np.ndarray] = [np.zeros((0, len(names)))]

    def add(self, raw: bytes) -> None:
        self.pending.append(raw)
        if len(self.pending) >= self.BLOCK:
            self._flush()

    def _flush(self) -> None:
        raws, self.pending = self.pending, []
        values = None
        if raws and all(len(r) == len(self.layout.template) for r in raws):
            flat = np.frombuffer(b''.join(raws), dtype=np.uint8)
            values = self.layout.values_of_rows(flat.reshape(len(raws), -1))
        if values is None and raws:  # not the writer's layout: decode message by message
            values = _decode(self.reader, raws, self.names)
        if values is not None:
            self.done.append(values)

    def columns(self) -> dict[str, np.ndarray]:
        self._flush()
        values = np.concatenate(self.done)
        return {name: (values[:, i].astype(np.int64) if name in INTEGER_FIELDS
                       else values[:, i].copy()) for i, name in enumerate(self.names)}


def _meta(reader: AnyReader) -> dict[str, Any]:
    text = custom_data(reader).get(SWEEP_KEY)
    if not text:
        raise BagError(f'not a sweep bag: no custom_data {SWEEP_KEY!r}')
    return json.loads(text)


def _decode(reader: AnyReader, raws: list[bytes], names: tuple[str, ...]) -> np.ndarray:
    out = np.empty((len(raws), len(names)))
    for i, raw in enumerate(raws):
        msg = reader.deserialize(raw, JOINT_STATE)
        where = {n: j for j, n in enumerate(msg.name)}
        missing = [n for n in names if n not in where]
        if missing:
            raise BagError(f'a sweep message lacks the field(s) {", ".join(missing)}')
        out[i] = [msg.position[where[n]] for n in names]
    return out

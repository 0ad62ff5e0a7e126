"""Recover a bag whose writer was killed: every message of every complete chunk (compressed or
not) of every MCAP file, re-written as a new, closed rosbag2 MCAP bag with zstd chunks (the run
settings come back from the recorder's sidecar file)."""

from __future__ import annotations

import shutil
from dataclasses import dataclass, field
from pathlib import Path

from mcap.records import Channel, Message, Schema
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.enums import CompressionFormat, CompressionMode
from rosbags.rosbag2.metadata import parse_qos

from soaring_sim.bags.inspect import mcap_files, not_mcap
from soaring_sim.bags.messages import RecordScan
from soaring_sim.bags.run_bag import RUN_KEY, RUN_SIDECAR, TYPESTORE, BagError

UNKNOWN_HASH = 'RIHS01_' + '0' * 64


@dataclass(kw_only=True)
class Recovery:
    """What a recovery got back."""

    source: Path
    out: Path
    counts: dict[str, int] = field(default_factory=dict)
    stopped_by: str = ''
    """Why reading stopped early ('' when the file ended cleanly)."""

    @property
    def total(self) -> int:
        return sum(self.counts.values())


def recovered_path(bag: Path, out: Path | None = None) -> Path:
    """Where ``recover`` writes: ``out``, or BAG.recovered beside the bag."""
    return Path(out) if out is not None else Path(f'{Path(bag).as_posix().rstrip("/")}.recovered')


def recover(bag: Path, out: Path | None = None) -> Recovery:
    """Read ``bag``'s MCAP records in file order up to the first damaged one; write ``out``.
    BagError (and no ``out``) when no file holds a message that can be read."""
    files = mcap_files(bag)
    out = recovered_path(bag, out)
    if out.exists():
        raise BagError(f'{out} already exists; choose another --out')
    reasons = [f'{path} {reason}' for path in files if (reason := not_mcap(path))]
    if len(reasons) == len(files):
        raise BagError(f'nothing to recover: {"; ".join(reasons)}')
    writer = Writer(out, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    sidecar = Path(bag) / RUN_SIDECAR if Path(bag).is_dir() else None
    if sidecar is not None and sidecar.exists():
        writer.set_custom_data(RUN_KEY, sidecar.read_text())
    writer.open()
    result = Recovery(source=Path(bag), out=out)
    connections: dict[tuple[str, str, str], object] = {}
    """One connection per (topic, type, encoding) over all files: a split bag repeats its
    channels in every file, under ids of each file's own."""
    try:
        for path in files:
            result.stopped_by = (_copy_records(path, writer, result.counts, connections)
                                 or result.stopped_by)
    finally:
        writer.close()
    if not result.total and result.stopped_by:
        shutil.rmtree(out)  # made here, and nothing in it
        raise BagError(f'nothing to recover: {bag} holds no complete message (stopped at a '
                       f'damaged record: {result.stopped_by})')
    return result


def _copy_records(path: Path, writer: Writer, counts: dict[str, int],
                  connections: dict[tuple[str, str, str], object]) -> str:
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    scan = RecordScan(path)
    for record in scan:
        if isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, Message):
            channel = channels.get(record.channel_id)
            if channel is None:
                continue
            schema = schemas.get(channel.schema_id)
            key = (channel.topic, schema.name if schema else '', channel.message_encoding)
            if key not in connections:
                connections[key] = _connection(writer, channel, schemas)
            writer.write(connections[key], record.log_time, record.data)
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    return scan.stopped_by


def _connection(writer: Writer, channel: Channel, schemas: dict[int, Schema]):
    schema = schemas.get(channel.schema_id)
    if schema is None:
        raise BagError(f'channel {channel.topic} has no schema; cannot recover it')
    try:
        qos = parse_qos(channel.metadata.get('offered_qos_profiles', '') or [])
    except Exception:  # a profile rosbags cannot parse is dropped, not fatal
        qos = []
    try:
        digest = TYPESTORE.hash_rihs01(schema.name)
    except Exception:  # a type this environment does not know: no hash to give
        digest = UNKNOWN_HASH
    return writer.add_connection(channel.topic, schema.name, msgdef=schema.data.decode(),
                                 rihs01=digest, serialization_format=channel.message_encoding,
                                 offered_qos_profiles=qos)

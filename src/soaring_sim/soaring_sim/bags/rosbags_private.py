"""The rosbags internals the bags rely on, in one place, checked when this module is imported.

rosbags' public API writes a bag and reads it back; four promises need more:

- a chunk closed and pushed to the OS every 0.5 s, so that a SIGKILL loses at most 0.5 s
  (rosbags closes one only at 1 MiB): ``Writer.storage`` is the open ``McapWriter``, whose
  ``chunk`` (a ``PendingChunk`` with ``bio`` and ``msgs``) is the pending chunk,
  ``close_chunk()`` writes it to ``bio``, the open file;
- split bags (``run_bag.SplitWriter``): a ``Writer`` subclass replacing ``storage`` with one
  ``McapWriter`` per file; ``McapWriter(path, compression)`` writes ``path / f'{path.name}.mcap'``
  and ``close(version, metadata)`` ends a file; ``Writer.path``, ``metapath``, ``version`` and
  ``compression_mode`` are the bag's;
- the run settings read back from metadata.yaml's custom_data: a rosbag2 ``Reader``'s
  ``storage.metadata.custom`` (``AnyReader.readers`` are those readers);
- a sweep bag's hundreds of thousands of messages written at once (``write_messages``): the
  writer's ``counts``, ``min_timestamp`` and ``max_timestamp``, the storage's
  ``message_start_time``, ``message_end_time``, ``channel_stats``, ``chunks``, ``compressor``
  and ``compression``, and the pending chunk's times, ``bio`` and ``msgs``, as
  ``McapWriter.write`` and ``close_chunk`` keep them (the test compares whole files).

They are what ``rosbags==ROSBAGS_VERSION`` (pinned in requirements.lock) provides. A missing one
raises PrivateApiError (at import for classes, at first use for a writer or reader) rather than
a flush quietly doing nothing; tests/soaring_sim/bags/test_rosbags_private.py checks the behaviour
each use relies on and the pin, so that an upgrade breaks a test, not a promise. Run bags
(soaring_sim.bags.run_bag) and sweep bags (soaring_sim.sweep.bag) both read custom_data
through ``custom_data``.
"""

from __future__ import annotations

import dataclasses
from collections import defaultdict
from collections.abc import Sequence
from io import BytesIO
from pathlib import Path
from typing import Any

import numpy as np
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import Reader, Writer
from rosbags.rosbag2.enums import CompressionMode
from rosbags.rosbag2.storage_mcap import (
    McapWriter,
    PendingChunk,
    write_record,
    write_string,
    write_uint16,
    write_uint32,
    write_uint64,
)

ROSBAGS_DISTRIBUTION = 'rosbags'
ROSBAGS_VERSION = '0.11.9'
"""The rosbags release whose internals were checked (requirements.lock pins the same)."""
WRITER_ATTRIBUTES = ('path', 'metapath', 'version', 'compression_mode', 'storage')
"""Attributes of an open ``Writer`` that SplitWriter and flush_chunk use."""


class PrivateApiError(RuntimeError):
    """A rosbags internal the project relies on is missing (rosbags was upgraded)."""


def _missing(what: str) -> PrivateApiError:
    return PrivateApiError(
        f'rosbags has no {what}; soaring_sim relies on it (checked with '
        f'{ROSBAGS_DISTRIBUTION}=={ROSBAGS_VERSION}, see soaring_sim/bags/rosbags_private.py)')


def _require(owner: Any, owner_name: str, names: Sequence[str]) -> None:
    for name in names:
        if not hasattr(owner, name):
            raise _missing(f'{owner_name}.{name}')


_require(McapWriter, 'McapWriter', ('close_chunk', 'close', 'add_msgtype', 'add_connection',
                                    'write'))
_require(Writer, 'Writer', ('open', 'write', 'close'))
if not dataclasses.is_dataclass(PendingChunk) or not {'bio', 'msgs'} <= {
        f.name for f in dataclasses.fields(PendingChunk)}:
    raise _missing('PendingChunk with fields bio and msgs')


def _attribute(obj: Any, name: str, owner_name: str) -> Any:
    try:
        return getattr(obj, name)
    except AttributeError:
        raise _missing(f'{owner_name}.{name}') from None


def require_writer_attributes(writer: Writer) -> None:
    """Fail now, not at the first split or flush, if ``writer`` lacks what they use."""
    for name in WRITER_ATTRIBUTES:
        _attribute(writer, name, 'Writer')


def open_storage(writer: Writer) -> McapWriter:
    """The MCAP storage writer of an open ``writer``."""
    storage = _attribute(writer, 'storage', 'Writer')
    if not isinstance(storage, McapWriter):
        raise PrivateApiError(f'Writer.storage is {type(storage).__name__}, not an open '
                              'McapWriter (is the bag open, with MCAP storage?)')
    return storage


def pending_chunk_bytes(storage: McapWriter) -> int:
    """Bytes of the chunk not yet written (uncompressed)."""
    return _attribute(_attribute(storage, 'chunk', 'McapWriter'), 'bio', 'PendingChunk').tell()


def written_bytes(storage: McapWriter) -> int:
    """Bytes of the file written so far, the pending chunk counted uncompressed."""
    return _attribute(storage, 'bio', 'McapWriter').tell() + pending_chunk_bytes(storage)


MESSAGE_OPCODE = 0x05
MESSAGE_HEADER = 31
"""An MCAP Message record before its data: opcode (1), record length (8), channel id (2),
sequence (4), log time (8), publish time (8), all little-endian."""
CHUNK_BYTES = 1 << 20
"""McapWriter closes a chunk once it holds more than this (its write does the same)."""


def write_messages(writer: Writer, topics: Sequence[tuple[Any, np.ndarray, np.ndarray]]) -> None:
    """Write many messages at once into an open MCAP ``writer``, merged by stamp (stable, in
    ``topics``' order on ties): ``topics`` holds (connection, stamps_ns (n,), payloads (n, L)
    uint8: fixed-length messages). The file is the one ``Writer.write`` message by message
    would write, byte for byte (the same records, chunk indexes and counts; tested), without
    a Python call per message: the records are built as arrays and the pending chunk (its
    ``bio``, ``msgs`` and times, the storage's times and channel_stats, the writer's counts and
    min/max timestamps) filled a chunk at a time."""
    storage = open_storage(writer)
    topics = [t for t in topics if len(t[1])]
    if not topics:
        return
    stamps = np.concatenate([np.asarray(t[1], dtype=np.int64) for t in topics])
    which = np.concatenate([np.full(len(t[1]), k) for k, t in enumerate(topics)])
    order = np.argsort(stamps, kind='stable')
    stamps, which = stamps[order], which[order]
    lengths = np.array([MESSAGE_HEADER + t[2].shape[1] for t in topics], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(lengths[which])])
    stream = np.empty(int(starts[-1]), dtype=np.uint8)
    place = np.empty(len(order), dtype=np.int64)
    place[order] = np.arange(len(order))  # message j of the concatenation is stream message
    first_of_topic = np.concatenate([[0], np.cumsum([len(t[1]) for t in topics])])
    for k, (connection, topic_stamps, payloads) in enumerate(topics):
        rows = _message_records(connection.id, topic_stamps, payloads)
        at = starts[place[first_of_topic[k]:first_of_topic[k + 1]]]
        stream[at[:, None] + np.arange(rows.shape[1])] = rows
    ids = np.array([t[0].id for t in topics], dtype=np.int64)[which]
    counts = _attribute(writer, 'counts', 'Writer')
    stats = _attribute(storage, 'channel_stats', 'McapWriter')
    first = 0
    while first < len(order):
        chunk = _attribute(storage, 'chunk', 'McapWriter')
        bio = _attribute(chunk, 'bio', 'PendingChunk')
        room = CHUNK_BYTES - bio.tell()  # messages until the one that crosses 1 MiB, included
        last = int(np.searchsorted(starts, starts[first] + room, side='right'))
        last = min(max(last, first + 1), len(order))
        base = bio.tell() - starts[first]
        bio.write(stream[starts[first]:starts[last]].data)
        piece = slice(first, last)
        _, first_of = np.unique(ids[piece], return_index=True)
        for cid in ids[piece][np.sort(first_of)].tolist():  # as they first come: msgs' order
            mine = ids[piece] == cid
            chunk.msgs[cid].extend(zip(stamps[piece][mine].tolist(),
                                       (starts[piece][mine] + base).tolist(), strict=True))
            stats[cid] += int(mine.sum())
            counts[cid] += int(mine.sum())
        low, high = int(stamps[piece].min()), int(stamps[piece].max())
        chunk.message_start_time = min(chunk.message_start_time, low)
        chunk.message_end_time = max(chunk.message_end_time, high)
        storage.message_start_time = min(storage.message_start_time, low)
        storage.message_end_time = max(storage.message_end_time, high)
        writer.min_timestamp = min(_attribute(writer, 'min_timestamp', 'Writer'), low)
        writer.max_timestamp = max(_attribute(writer, 'max_timestamp', 'Writer'), high)
        if bio.tell() > CHUNK_BYTES:
            _close_chunk(storage)
        first = last


def _close_chunk(storage: McapWriter) -> None:
    """``McapWriter.close_chunk`` with its message indexes written as arrays rather than two
    Python calls per message: the same Chunk, MessageIndex and ChunkIndex records, byte for
    byte (the bulk-write test compares whole files)."""
    chunk = storage.chunk
    rec = BytesIO()
    write_uint64(rec, chunk.message_start_time)
    write_uint64(rec, chunk.message_end_time)
    write_uint64(rec, chunk.bio.tell())
    write_uint32(rec, 0)
    compressed = storage.compressor(chunk.bio.getvalue())
    write_string(rec, storage.compression)
    write_uint64(rec, len(compressed))
    rec.write(compressed)
    chunk_start = storage.bio.tell()
    write_record(storage.bio, 0x06, rec)
    chunk_end = storage.bio.tell()
    offsets: list[tuple[int, int]] = []
    for cid, msgs in chunk.msgs.items():
        offsets.append((cid, storage.bio.tell()))
        rec = BytesIO()
        write_uint16(rec, cid)
        write_uint32(rec, len(msgs) * 16)
        rec.write(np.asarray(msgs, dtype='<u8').tobytes())
        write_record(storage.bio, 0x07, rec)
    rec = BytesIO()
    write_uint64(rec, chunk.message_start_time)
    write_uint64(rec, chunk.message_end_time)
    write_uint64(rec, chunk_start)
    write_uint64(rec, chunk_end - chunk_start)
    write_uint32(rec, len(offsets) * 10)
    for cid, offset in offsets:
        write_uint16(rec, cid)
        write_uint64(rec, offset)
    write_uint64(rec, storage.bio.tell() - chunk_end)
    write_string(rec, storage.compression)
    write_uint64(rec, len(compressed))
    write_uint64(rec, chunk.bio.tell())
    storage.chunks.append(rec)
    storage.chunk = PendingChunk(2**63 - 1, 0, BytesIO(), defaultdict(list))


def _message_records(channel_id: int, stamps_ns: np.ndarray, payloads: np.ndarray) -> np.ndarray:
    """The MCAP Message records of fixed-length payloads on one channel, as rows of bytes."""
    count, length = payloads.shape
    rows = np.empty((count, MESSAGE_HEADER + length), dtype=np.uint8)
    rows[:, 0] = MESSAGE_OPCODE
    rows[:, 1:9] = np.frombuffer(np.uint64(MESSAGE_HEADER - 9 + length).tobytes(), np.uint8)
    rows[:, 9:11] = np.frombuffer(np.uint16(channel_id).tobytes(), np.uint8)
    rows[:, 11:15] = 0
    stamp_bytes = np.asarray(stamps_ns, dtype='<u8').view(np.uint8).reshape(count, 8)
    rows[:, 15:23] = stamp_bytes
    rows[:, 23:31] = stamp_bytes
    rows[:, MESSAGE_HEADER:] = payloads
    return rows


def flush_chunk(writer: Writer) -> bool:
    """Close the pending chunk of an open MCAP ``writer`` and push the file to the OS; False
    when no message was pending (nothing to do)."""
    storage = open_storage(writer)
    chunk = _attribute(storage, 'chunk', 'McapWriter')
    if not _attribute(chunk, 'msgs', 'PendingChunk'):
        return False
    storage.close_chunk()
    _attribute(storage, 'bio', 'McapWriter').flush()
    return True


class _FileName:
    """Stands in for the directory McapWriter names its one file after
    (``dir / f'{dir.name}.mcap'``), so that it writes the file given instead."""

    def __init__(self, file: Path) -> None:
        self.file, self.name = file, file.stem

    def __truediv__(self, _: str) -> Path:
        return self.file


class McapFileWriter(McapWriter):
    """rosbags' MCAP storage writer on the named ``file`` (McapWriter alone names it after its
    directory)."""

    def __init__(self, file: Path, compression: CompressionMode) -> None:
        super().__init__(_FileName(file), compression)  # type: ignore[arg-type]
        if _attribute(self, 'path', 'McapWriter') != file:
            raise _missing(f'McapWriter naming its file dir / f"{{dir.name}}.mcap" (wrote '
                           f'{self.path}, not {file})')


def custom_data(reader: AnyReader) -> dict[str, str]:
    """metadata.yaml's custom_data of the first bag of an open ``reader`` ({} when absent, and
    for a ROS 1 bag, which has none)."""
    readers = _attribute(reader, 'readers', 'AnyReader')
    if not isinstance(readers[0], Reader):
        return {}
    storage = _attribute(readers[0], 'storage', 'Reader')
    metadata = _attribute(storage, 'metadata', 'Reader.storage')
    custom = _attribute(metadata, 'custom', 'Reader.storage.metadata')
    return dict(custom) if isinstance(custom, dict) else {}

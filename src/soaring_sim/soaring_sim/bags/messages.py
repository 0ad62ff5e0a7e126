"""Serialized messages of a bag in recorded order, and the message classes to publish them."""

from __future__ import annotations

import heapq
import importlib
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mcap.reader import make_reader
from mcap.stream_reader import StreamReader

from soaring_sim.bags.errors import BagError, error_line


@dataclass(frozen=True)
class RawMessage:
    """One stored message: topic, type name, log time (ns) and the CDR bytes."""

    topic: str
    type: str
    log_time_ns: int
    data: bytes


def iter_raw(files: Iterable[Path], *, topics: set[str] | None = None,
             start_ns: int | None = None) -> Iterator[RawMessage]:
    """Messages of all ``files`` merged in log-time order, optionally filtered."""
    streams = [_iter_file(path, topics, start_ns) for path in files]
    yield from heapq.merge(*streams, key=lambda m: m.log_time_ns)


def _iter_file(path: Path, topics: set[str] | None,
               start_ns: int | None) -> Iterator[RawMessage]:
    try:
        with path.open('rb') as handle:
            reader = make_reader(handle)
            for schema, channel, message in reader.iter_messages(
                    topics=sorted(topics) if topics is not None else None,
                    start_time=start_ns, log_time_order=True):
                yield RawMessage(channel.topic, schema.name if schema else '', message.log_time,
                                 message.data)
    except Exception as exc:  # noqa: BLE001 (a damaged record: McapError, struct.error,
        # ZstdError from a corrupt compressed chunk, ...; the consumer's errors never land here)
        raise BagError(f'cannot read {path}: {error_line(exc)} '
                       '(damaged or truncated? try `soaring bag recover`)') from None


class RecordScan:
    """The records of one MCAP file in file order (inside its chunks too, their CRCs checked),
    up to its first damaged record; ``stopped_by`` then says why ('' when the file ended
    cleanly). Only reading errors stop the scan: the consumer's own propagate."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.stopped_by = ''

    def __iter__(self) -> Iterator[Any]:
        with self.path.open('rb') as handle:
            records = iter(StreamReader(handle, validate_crcs=True).records)
            while True:
                try:
                    record = next(records)
                except StopIteration:
                    return
                except Exception as exc:  # noqa: BLE001 a damaged record: McapError,
                    # struct.error (cut inside a chunk), ZstdError (a corrupt chunk), ...
                    self.stopped_by = error_line(exc)
                    return
                yield record


def message_class(type_name: str) -> Any | None:
    """The Python class of a ROS type like ``std_msgs/msg/String``, or None if not installed."""
    parts = type_name.split('/')
    if len(parts) != 3:
        return None
    package, kind, name = parts
    try:
        module = importlib.import_module(f'{package}.{kind}')
    except ImportError:
        return None
    return getattr(module, name, None)

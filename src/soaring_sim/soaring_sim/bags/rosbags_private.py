"""The rosbags internals the bags rely on, in one place, checked when this module is imported.

rosbags' public API writes a bag and reads it back; three promises of the recorder need more:

- a chunk closed and pushed to the OS every 0.5 s, so that a SIGKILL loses at most 0.5 s
  (rosbags closes one only at 1 MiB): ``Writer.storage`` is the open ``McapWriter``, whose
  ``chunk`` (a ``PendingChunk`` with ``bio`` and ``msgs``) is the pending chunk,
  ``close_chunk()`` writes it to ``bio``, the open file;
- split bags (``run_bag.SplitWriter``): a ``Writer`` subclass replacing ``storage`` with one
  ``McapWriter`` per file; ``McapWriter(path, compression)`` writes ``path / f'{path.name}.mcap'``
  and ``close(version, metadata)`` ends a file; ``Writer.path``, ``metapath``, ``version`` and
  ``compression_mode`` are the bag's;
- the run settings read back from metadata.yaml's custom_data: a rosbag2 ``Reader``'s
  ``storage.metadata.custom`` (``AnyReader.readers`` are those readers).

They are what ``rosbags==ROSBAGS_VERSION`` (pinned in requirements.lock) provides. A missing one
raises PrivateApiError (at import for classes, at first use for a writer or reader) rather than
a flush quietly doing nothing; tests/soaring_sim/bags/test_rosbags_private.py checks the behaviour
each use relies on and the pin, so that an upgrade breaks a test, not a promise. Run bags
(soaring_sim.bags.run_bag) and sweep bags (soaring_sim.sweep.bag) both read custom_data
through ``custom_data``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import Reader, Writer
from rosbags.rosbag2.enums import CompressionMode
from rosbags.rosbag2.storage_mcap import McapWriter, PendingChunk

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

"""The rosbags internals soaring_sim.bags.rosbags_private relies on: present, pinned, and doing what
the recorder's promises need (a flushed chunk is on disk before close; a named MCAP file; the
run settings read back). A rosbags upgrade that changes one of them fails here."""

from __future__ import annotations

import re
from importlib.metadata import version
from pathlib import Path
from types import SimpleNamespace

import pytest
from mcap.records import Message
from mcap.stream_reader import StreamReader
from rosbags.highlevel import AnyReader
from rosbags.rosbag2.enums import CompressionMode

from conftest import FIXTURES, ROOT
from soaring_sim.bags import rosbags_private
from soaring_sim.bags.rosbags_private import (
    McapFileWriter,
    PrivateApiError,
    custom_data,
    flush_chunk,
    open_storage,
)
from soaring_sim.bags.run_bag import TYPESTORE, BagRecorder, reliable_qos

CLOCK = 'rosgraph_msgs/msg/Clock'


def _clock_cdr(sec: int) -> bytes:
    types = TYPESTORE.types
    msg = types[CLOCK](clock=types['builtin_interfaces/msg/Time'](sec=sec, nanosec=0))
    return bytes(TYPESTORE.serialize_cdr(msg, CLOCK))


def _messages_on_disk(mcap: Path) -> list[int]:
    """Log times of the messages a reader finds in the file as it is now (no footer yet: read
    records until the data stops, as ``soaring bag recover`` does)."""
    times = []
    with mcap.open('rb') as handle:
        try:
            for record in StreamReader(handle, validate_crcs=True).records:
                if isinstance(record, Message):
                    times.append(record.log_time)
        except Exception:  # noqa: BLE001 the end of an unfinished file
            pass
    return times


def test_the_checked_rosbags_is_the_pinned_and_installed_one() -> None:
    pins = re.findall(r'^rosbags==(\S+)$', (ROOT / 'requirements.lock').read_text(),
                      flags=re.MULTILINE)
    assert pins == [rosbags_private.ROSBAGS_VERSION], (
        'requirements.lock pins another rosbags: re-check rosbags_private.py against it, then '
        'bump ROSBAGS_VERSION')
    assert version(rosbags_private.ROSBAGS_DISTRIBUTION) == rosbags_private.ROSBAGS_VERSION


@pytest.mark.parametrize('compress', [True, False])
def test_a_flushed_chunk_is_on_disk_before_the_bag_is_closed(tmp_path: Path,
                                                             compress: bool) -> None:
    """What bounds a SIGKILL's loss to the 0.5 s between flushes."""
    bag = BagRecorder(tmp_path / 'bag', {}, compress=compress)
    bag.add_topic('/clock', CLOCK, reliable_qos(depth=1, transient_local=False))
    (mcap,) = (tmp_path / 'bag').glob('*.mcap')
    assert not flush_chunk(bag._writer)  # nothing pending: nothing to do
    for sec in (1, 2, 3):
        bag.write('/clock', sec * 10**9, _clock_cdr(sec))
    assert _messages_on_disk(mcap) == []  # rosbags alone holds them until 1 MiB or close
    bag.flush_chunk()
    assert _messages_on_disk(mcap) == [10**9, 2 * 10**9, 3 * 10**9]
    bag.write('/clock', 4 * 10**9, _clock_cdr(4))
    assert flush_chunk(bag._writer)
    assert _messages_on_disk(mcap) == [10**9, 2 * 10**9, 3 * 10**9, 4 * 10**9]
    bag.close()
    bag.flush_chunk()  # after close: nothing to flush, no error


def test_a_writer_without_the_internals_fails_loudly() -> None:
    with pytest.raises(PrivateApiError, match=r'Writer\.storage.*0\.11\.9'):
        flush_chunk(SimpleNamespace())  # type: ignore[arg-type]
    with pytest.raises(PrivateApiError, match='not an open McapWriter'):
        open_storage(SimpleNamespace(storage=None))  # type: ignore[arg-type]


def test_the_mcap_file_writer_writes_the_named_file(tmp_path: Path) -> None:
    file = tmp_path / 'any_name_3.mcap'
    writer = McapFileWriter(file, CompressionMode.NONE)
    writer.close(9, '')
    assert [p.name for p in tmp_path.iterdir()] == ['any_name_3.mcap']
    assert file.read_bytes().startswith(b'\x89MCAP0\r\n')


def test_custom_data_is_read_back_and_empty_when_absent(tmp_path: Path) -> None:
    bag = BagRecorder(tmp_path / 'bag', {'soaring.run': '{"species": "GHA"}', 'other': 'x'})
    bag.close()
    with AnyReader([tmp_path / 'bag']) as reader:
        assert custom_data(reader) == {'soaring.run': '{"species": "GHA"}', 'other': 'x'}
    with AnyReader([FIXTURES / 'rosbag2' / 'talker']) as reader:  # ros2 bag record: none
        assert custom_data(reader) == {}


def _bag_written(path: Path, bulk: bool) -> bytes:
    """A two-topic MCAP bag of fixed-length messages (stamps interleaved, ties included, more
    than two 1 MiB chunks), written message by message or with write_messages."""
    import numpy as np
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.rosbag2.enums import CompressionFormat

    rng = np.random.default_rng(4)
    writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    writer.open()
    qos = reliable_qos(depth=10, transient_local=False)
    topics = []
    for name, count, length in (('/a', 9000, 120), ('/b', 4000, 200)):
        connection = writer.add_connection(name, 'std_msgs/msg/String', typestore=TYPESTORE,
                                           offered_qos_profiles=[qos])
        stamps = np.sort(rng.integers(0, 5000, count)) * 1000
        topics.append((connection, stamps, rng.integers(0, 256, (count, length), np.uint8)))
    if bulk:
        rosbags_private.write_messages(writer, topics)
    else:
        merged = np.concatenate([t[1] for t in topics])
        rows = [(t[0], t[2][i]) for t in topics for i in range(len(t[1]))]
        for i in np.argsort(merged, kind='stable'):
            writer.write(rows[i][0], int(merged[i]), rows[i][1].tobytes())
    writer.close()
    return (path / f'{path.name}.mcap').read_bytes() + (path / 'metadata.yaml').read_bytes()


def test_messages_written_at_once_make_the_file_written_one_by_one(tmp_path: Path) -> None:
    """write_messages against rosbags' own Writer.write message by message: the MCAP files
    (records, chunks, indexes, summary) and metadata.yaml are byte-identical."""
    (tmp_path / 'one').mkdir()
    (tmp_path / 'two').mkdir()
    one_by_one = _bag_written(tmp_path / 'one' / 'bag', bulk=False)
    assert one_by_one.count(b'\x06') > 2  # chunks were closed along the way
    assert _bag_written(tmp_path / 'two' / 'bag', bulk=True) == one_by_one

"""soaring bag info on real ros2-recorded bags, the project's own, and bad files."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.reader import make_reader

from conftest import FIXTURES
from soaring_sim.bags.inspect import format_info, summarize
from soaring_sim.bags.run_bag import BagError, BagRecorder, reliable_qos

ROSBAG2 = FIXTURES / 'rosbag2'
INFO = [sys.executable, '-m', 'soaring_sim.bags.command', 'info']


def test_talker_bag_is_described_like_ros2_bag_info() -> None:
    summary = summarize(ROSBAG2 / 'talker')
    assert summary.message_count == 20
    assert summary.start_ns == 1585866235112411371
    assert summary.duration_ns == 4531096768
    counts = {t.name: (t.type, t.count) for t in summary.topics}
    assert counts['/topic'] == ('std_msgs/msg/String', 10)
    assert counts['/rosout'] == ('rcl_interfaces/msg/Log', 10)
    text = format_info(summary)
    assert 'Duration:          4.531096768s' in text
    assert '(1585866235.112411371)' in text
    assert 'Topic: /topic ' in text and 'Count: 10' in text


def test_mcap_file_without_metadata_is_summarised_from_its_index(tmp_path: Path) -> None:
    lone = tmp_path / 'talker.mcap'
    lone.write_bytes((ROSBAG2 / 'talker' / 'talker.mcap').read_bytes())
    summary = summarize(lone)
    assert summary.message_count == 20
    assert {t.name: t.count for t in summary.topics}['/topic'] == 10


def _truncated(tmp_path: Path) -> Path:
    source = (ROSBAG2 / 'talker' / 'talker.mcap').read_bytes()
    bag = tmp_path / 'cut'
    bag.mkdir()
    (bag / 'cut.mcap').write_bytes(source[: len(source) // 2])
    return bag


@pytest.mark.parametrize('make, reason', [
    (lambda p: _truncated(p), 'truncated'),
    (lambda p: (p / 'empty.mcap').write_bytes(b'') and p / 'empty.mcap' or p / 'empty.mcap',
     'cannot read'),
    (lambda p: (p / 'notes.txt').write_text('hello') and p / 'notes.txt', 'not an MCAP file'),
    (lambda p: p / 'absent', 'no such bag'),
    (lambda p: (p / 'foreign').mkdir() or p / 'foreign', 'holds no .mcap file'),
])
def test_bad_files_get_one_line_and_exit_2(make, reason: str, tmp_path: Path) -> None:
    target = make(tmp_path)
    with pytest.raises(BagError, match=reason):
        summarize(target)
    result = subprocess.run([*INFO, str(target)], capture_output=True, text=True, timeout=30)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and reason in lines[0], result.stderr


def _files_statistics(bag: Path) -> tuple[int, int, int]:
    """(first log time, last log time, messages) over the bag's MCAP statistics records, read
    with the mcap reader alone."""
    stats = []
    for path in bag.glob('*.mcap'):
        with path.open('rb') as handle:
            stats.append(make_reader(handle).get_summary().statistics)
    return (min(s.message_start_time for s in stats), max(s.message_end_time for s in stats),
            sum(s.message_count for s in stats))


def test_wbag_info_shows_the_metadata_and_the_files_real_span() -> None:
    wbag = ROSBAG2 / 'wbag'
    first, last, count = _files_statistics(wbag)
    assert (first, last, count) == (1000, 2998, 6074)
    summary = summarize(wbag)
    assert (summary.start_ns, summary.duration_ns) == (2623, 411)  # as metadata.yaml says
    assert summary.messages_span_ns == (first, last)
    assert [f.name for f in summary.files] == [f'wbag_{i}.mcap' for i in range(5)]
    text = format_info(summary)
    assert 'Duration:          0.000000411s' in text
    assert 'Files start:       ' in text and '(0.000001000)' in text
    assert 'Files end:         ' in text and '(0.000002998)' in text
    assert 'disagrees with the MCAP files on start and duration' in text


def test_a_consistent_split_bag_needs_no_note() -> None:
    split = FIXTURES / 'soaring' / 'split_run'
    first, last, count = _files_statistics(split)
    summary = summarize(split)
    assert (summary.start_ns, summary.start_ns + summary.duration_ns) == (first, last)
    assert summary.message_count == count == 1415 and summary.disagreements() == []
    assert len(summary.files) == 4 and 'Files start' not in format_info(summary)



def _one_line(stderr: str) -> str:
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    return lines[0]


def test_info_on_a_truncated_bag_warns_in_one_line_what_it_can_read(tmp_path: Path) -> None:
    source = FIXTURES / 'soaring' / 'split_run'
    bag = tmp_path / 'cut'
    shutil.copytree(source, bag)  # metadata.yaml kept: only the last file is cut short
    last = bag / 'split_run_3.mcap'
    with last.open('rb') as handle:
        chunk = make_reader(handle).get_summary().chunk_indexes[-1]
    with last.open('r+b') as handle:  # inside its last chunk, as a full disk would leave it
        handle.truncate(chunk.chunk_start_offset + chunk.chunk_length // 2)
    complete = 0
    for path in sorted(source.glob('split_run_[012].mcap')):
        with path.open('rb') as handle:
            complete += make_reader(handle).get_summary().statistics.message_count
    result = subprocess.run([*INFO, str(bag)], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert 'Messages:          1415' in result.stdout  # what metadata.yaml says, still shown
    line = _one_line(result.stderr)
    assert line.startswith(f'soaring bag info: cannot read {last}: truncated'), line
    assert f'try `soaring bag recover {bag}`' in line
    assert f"metadata.yaml's; {complete} of its 1415 messages can be read" in line


def test_an_empty_run_bag_says_no_messages_instead_of_a_start(tmp_path: Path) -> None:
    bag = tmp_path / 'empty'  # a graph interrupted during start-up: topics, no message
    recorder = BagRecorder(bag, {})
    recorder.add_topic('/bird/state', 'sensor_msgs/msg/JointState',
                       reliable_qos(depth=10, transient_local=False))
    recorder.close()
    for target in (bag, bag / 'empty.mcap'):  # metadata.yaml, then the MCAP summary alone
        result = subprocess.run([*INFO, str(target)], capture_output=True, text=True,
                                timeout=60)
        assert result.returncode == 0 and result.stderr == '', result.stderr
        assert 'Start:             no messages' in result.stdout
        assert 'End:               no messages' in result.stdout
        assert '2262' not in result.stdout and '1970' not in result.stdout


@pytest.mark.parametrize('unbuffered, code', [('1', 141), ('', 0)],
                         ids=['a-write-fails-141', 'only-the-last-flush-fails-own-code'])
def test_a_reader_that_leaves_ends_info_quietly(unbuffered: str, code: int) -> None:
    """The reader has gone before info writes: a failed write exits 141 (128 + SIGPIPE, as a
    shell reports ``yes | head -1``), output only flushed at exit keeps the command's code; no
    traceback, no "Exception ignored" either way."""
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        result = subprocess.run([*INFO, str(ROSBAG2 / 'wbag')], stdout=write_end,
                                stderr=subprocess.PIPE, text=True, timeout=60,
                                env=os.environ | {'PYTHONUNBUFFERED': unbuffered})
    finally:
        os.close(write_end)
    assert result.returncode == code and result.stderr == '', result.stderr

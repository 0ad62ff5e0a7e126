"""soaring_bag info on real ros2-recorded bags, the project's own, and bad files."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from conftest import FIXTURES
from soaring_sim.bag_io import BagError
from soaring_sim.bagtools.inspect import format_info, summarize

ROSBAG2 = FIXTURES / 'rosbag2'
needs_fixtures = pytest.mark.skipif(not ROSBAG2.exists(), reason='shared fixtures not present')
INFO = [sys.executable, '-m', 'soaring_sim.bagtools.cli', 'info']


@needs_fixtures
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


@needs_fixtures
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


@needs_fixtures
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

"""Run bags: written, read back, and refused with one line when they are not bags."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader

from bag_factory import REPORT_MESSAGES, write_run_bag
from conftest import FIXTURES
from soaring_sim.bags.inspect import summarize
from soaring_sim.bags.run_bag import (
    BagError,
    BagRecorder,
    cdr_leading_stamp_ns,
    read_custom_run,
    read_run,
)
from soaring_sim.core.config import ClimbConfig

FIXTURE_BAGS = FIXTURES / 'rosbag2'


def test_written_bag_reads_back_exactly(tmp_path: Path) -> None:
    trajectory = write_run_bag(tmp_path / 'bag', ClimbConfig(species='BBA'))
    record = read_run(tmp_path / 'bag')
    state = record.streams['/bird/state']
    np.testing.assert_array_equal(state.position[:, :8], trajectory.x)
    np.testing.assert_array_equal(record.streams['/esc/command'].velocity[:, 0],
                                  trajectory.u_CL_per_s)
    assert record.run['species'] == 'BBA' and record.run['m_kg'] == 3.79
    assert read_custom_run(tmp_path / 'bag') == record.run


def test_stamp_is_read_from_the_cdr_payload() -> None:
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock

    from soaring_common.contract import time_msg
    assert cdr_leading_stamp_ns(serialize_message(Clock(clock=time_msg(3_000_000_007)))) == \
        3_000_000_007


def test_recorder_refuses_an_existing_bag(tmp_path: Path) -> None:
    (tmp_path / 'bag').mkdir()
    with pytest.raises(BagError, match='already exists'):
        BagRecorder(tmp_path / 'bag', {})


@pytest.mark.parametrize('make', ['missing', 'foreign', 'truncated', 'empty'])
def test_unreadable_bags_get_a_one_line_reason(make: str, tmp_path: Path) -> None:
    bag = tmp_path / 'bag'
    if make == 'foreign':
        bag.mkdir()
        (bag / 'metadata.yaml').write_text('just: text\n')
    elif make == 'truncated':
        write_run_bag(bag, ClimbConfig())
        (mcap,) = bag.glob('*.mcap')
        mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    elif make == 'empty':
        bag.mkdir()
    with pytest.raises(BagError) as excinfo:
        read_run(bag)
    assert '\n' not in str(excinfo.value)
    assert str(bag) in str(excinfo.value)


def test_opens_a_bag_recorded_by_ros2_bag_record() -> None:
    """A foreign bag opens and lists its topics; it has no run settings and no /bird/state."""
    record = read_run(FIXTURE_BAGS / 'talker')
    assert {'/topic', '/rosout'} <= set(record.counts)
    assert record.run == {}
    assert '/bird/state' not in record.streams


def _chunk_compressions(path: Path) -> set[str]:
    with path.open('rb') as handle:
        return {c.compression for c in make_reader(handle).get_summary().chunk_indexes}


def _mcap_messages(bag: Path) -> list[tuple[str, int, bytes]]:
    """Every message of every MCAP file of ``bag``, read with the mcap reader, in log-time order
    (ties by topic and bytes)."""
    rows = []
    for path in bag.glob('*.mcap'):
        with path.open('rb') as handle:
            rows += [(c.topic, m.log_time, m.data)
                     for _, c, m in make_reader(handle).iter_messages(log_time_order=False)]
    return sorted(rows, key=lambda r: (r[1], r[0], r[2]))


def test_bags_are_zstd_compressed_by_default_and_read_back_either_way(tmp_path: Path) -> None:
    config = ClimbConfig(dt_s=0.001)  # about 14,000 messages, several chunks
    trajectory = write_run_bag(tmp_path / 'zstd', config)
    write_run_bag(tmp_path / 'plain', config, compress=False)
    (zstd,), (plain,) = (tmp_path / 'zstd').glob('*.mcap'), (tmp_path / 'plain').glob('*.mcap')
    assert _chunk_compressions(zstd) == {'zstd'} and _chunk_compressions(plain) == {''}
    assert zstd.stat().st_size < 0.4 * plain.stat().st_size
    meta = yaml.safe_load((tmp_path / 'zstd' / 'metadata.yaml').read_text())
    # as ros2 bag record --storage-preset-profile zstd_fast: compression inside the storage
    assert meta['rosbag2_bagfile_information']['compression_mode'] == ''
    assert _mcap_messages(tmp_path / 'zstd') == _mcap_messages(tmp_path / 'plain')
    for bag in ('zstd', 'plain'):
        record = read_run(tmp_path / bag)  # rosbags' AnyReader
        np.testing.assert_array_equal(record.streams['/bird/state'].position[:, :8],
                                      trajectory.x)
        assert summarize(tmp_path / bag).message_count == (3 * len(trajectory.t_s)
                                                            + REPORT_MESSAGES)


@pytest.mark.parametrize('limit', [{'max_bag_size_bytes': 60_000},
                                   {'max_bag_duration_ns': 700_000_000}],
                         ids=['size', 'duration'])
def test_a_split_bag_holds_the_same_messages_in_several_complete_files(
        tmp_path: Path, limit: dict[str, int]) -> None:
    config = ClimbConfig(dt_s=0.005)
    trajectory = write_run_bag(tmp_path / 'whole', config)
    write_run_bag(tmp_path / 'split', config, **limit)
    files = sorted((tmp_path / 'split').glob('*.mcap'))
    assert len(files) >= 3
    meta = yaml.safe_load((tmp_path / 'split' / 'metadata.yaml').read_text())
    info = meta['rosbag2_bagfile_information']
    assert info['relative_file_paths'] == [f'split_{i}.mcap' for i in range(len(files))]
    total = 0
    for entry in info['files']:  # each file is a complete MCAP file with its own statistics
        with (tmp_path / 'split' / entry['path']).open('rb') as handle:
            stats = make_reader(handle).get_summary().statistics
        assert entry['message_count'] == stats.message_count > 0
        assert entry['starting_time']['nanoseconds_since_epoch'] == stats.message_start_time
        assert entry['duration']['nanoseconds'] == (stats.message_end_time
                                                    - stats.message_start_time)
        if 'max_bag_size_bytes' in limit:
            size = (tmp_path / 'split' / entry['path']).stat().st_size
            assert size < limit['max_bag_size_bytes'] + 10_000  # one message and the summary
        else:
            assert entry['duration']['nanoseconds'] < limit['max_bag_duration_ns']
        total += stats.message_count
    assert total == info['message_count'] == 3 * len(trajectory.t_s) + REPORT_MESSAGES
    assert _mcap_messages(tmp_path / 'split') == _mcap_messages(tmp_path / 'whole')
    split, whole = read_run(tmp_path / 'split'), read_run(tmp_path / 'whole')
    assert split.counts == whole.counts and split.run == whole.run
    np.testing.assert_array_equal(split.streams['/bird/state'].position,
                                  whole.streams['/bird/state'].position)


@pytest.mark.parametrize('parameters, named', [
    ([], 'bag_path is required'),
    (['compression:=lz4'], 'compression'),
    (['max_bag_size:=-5'], 'max_bag_size'),
    (['max_bag_size:=1.5'], 'max_bag_size'),
    (['max_bag_duration:=.nan'], 'max_bag_duration'),
])
def test_recorder_refuses_bad_bag_parameters_in_one_line(
        parameters: list[str], named: str, tmp_path: Path, ros_domain: int) -> None:
    bag = [] if not parameters else ['-p', f'bag_path:={tmp_path / "bag"}']
    argv = [a for p in parameters for a in ('-p', p)]
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.nodes.recorder_node', '--ros-args',
                             *bag, *argv], capture_output=True, text=True, timeout=30)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and 'bad parameter' in lines[0] and named in lines[0], result.stderr
    assert not (tmp_path / 'bag').exists()

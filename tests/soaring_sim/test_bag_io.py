"""Run bags: written, read back, and refused with one line when they are not bags."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from bag_factory import write_run_bag
from soaring_sim.bag_io import (
    BagError,
    BagRecorder,
    cdr_leading_stamp_ns,
    read_custom_run,
    read_run,
)
from soaring_sim.config import ClimbConfig

FIXTURE_BAGS = Path(__file__).resolve().parents[3] / 'shared' / 'fixtures' / 'rosbag2'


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


@pytest.mark.skipif(not FIXTURE_BAGS.exists(), reason='shared fixtures not present')
def test_opens_a_bag_recorded_by_ros2_bag_record() -> None:
    """A foreign bag opens and lists its topics; it has no run settings and no /bird/state."""
    record = read_run(FIXTURE_BAGS / 'talker')
    assert {'/topic', '/rosout'} <= set(record.counts)
    assert record.run == {}
    assert '/bird/state' not in record.streams

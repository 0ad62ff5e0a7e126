"""Sweep bags: the fixed-layout payloads round-trip, other layouts are decoded, others refused."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from rosbags.rosbag2 import StoragePlugin, Writer

from conftest import FIXTURES as ALL_FIXTURES
from soaring_sim.bags.run_bag import TYPESTORE, BagError, reliable_qos
from soaring_sim.sweep.bag import (
    CLIMB_FIELDS,
    CLIMB_TOPIC,
    INTEGER_FIELDS,
    JOINT_STATE,
    SAMPLE_FIELDS,
    SAMPLE_TOPIC,
    SWEEP_KEY,
    SweepBagWriter,
    climb_stamps_ns,
    read_sweep,
    sample_stamps_ns,
)

FIXTURES = ALL_FIXTURES / 'rosbag2'
META = {'species': ['BBA', 'GHA'], 'objectives': ['edot'], 'end_reasons': ['climb_end']}


def test_written_rows_read_back_exactly(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    climbs = rng.normal(size=(5, len(CLIMB_FIELDS)))
    climbs[:, 0] = np.arange(5)
    climbs[:, 1] = [0, 1, 0, 1, 1]
    samples = rng.normal(size=(4, len(SAMPLE_FIELDS)))
    samples[:, :3] = [[1, 0, 1], [1, 1, 1], [3, 0, 1], [3, 1, 1]]
    writer = SweepBagWriter(tmp_path / 'bag')
    writer.write({CLIMB_TOPIC: (climb_stamps_ns(climbs[:, 0]), climbs),
                  SAMPLE_TOPIC: (sample_stamps_ns(samples[:, 0], samples[:, 1]), samples)})
    writer.close(META)
    record = read_sweep(tmp_path / 'bag')
    for i, name in enumerate(CLIMB_FIELDS):
        if name not in INTEGER_FIELDS:
            np.testing.assert_array_equal(record.climbs[name], climbs[:, i])
    np.testing.assert_array_equal(record.samples['V_a'], samples[:, SAMPLE_FIELDS.index('V_a')])
    assert record.samples['climb_id'].dtype == np.int64
    assert list(record.species()) == ['BBA', 'GHA', 'BBA', 'GHA', 'GHA']
    assert record.meta == META


def test_messages_of_another_layout_are_decoded_one_by_one(tmp_path: Path) -> None:
    writer = Writer(tmp_path / 'bag', version=9, storage_plugin=StoragePlugin.MCAP)
    writer.set_custom_data(SWEEP_KEY, json.dumps(META))
    writer.open()
    connection = writer.add_connection(CLIMB_TOPIC, JOINT_STATE, typestore=TYPESTORE,
                                       offered_qos_profiles=[reliable_qos(depth=10,
                                                                          transient_local=False)])
    types = TYPESTORE.types
    names = list(reversed(CLIMB_FIELDS))  # other order, and a frame id
    msg = types[JOINT_STATE](
        header=types['std_msgs/msg/Header'](stamp=types['builtin_interfaces/msg/Time'](
            sec=0, nanosec=0), frame_id='grid'), name=names,
        position=np.arange(len(names), dtype=np.float64), velocity=np.zeros(0),
        effort=np.zeros(0))
    writer.write(connection, 0, bytes(TYPESTORE.serialize_cdr(msg, JOINT_STATE)))
    writer.close()
    record = read_sweep(tmp_path / 'bag')
    assert record.climbs['climb_id'].tolist() == [len(names) - 1]
    assert record.climbs['steps'].tolist() == [0] and len(record.samples['V_a']) == 0


def test_bags_that_are_not_sweeps_are_refused_in_one_line(tmp_path: Path) -> None:
    with pytest.raises(BagError, match=r'no such bag'):
        read_sweep(tmp_path / 'absent')
    with pytest.raises(BagError, match=r"not a sweep bag: no custom_data 'soaring.sweep'"):
        read_sweep(FIXTURES / 'talker')

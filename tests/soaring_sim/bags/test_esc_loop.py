"""Bag in the loop: a recorded run's measurements replayed into a fresh ESC node."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.reader import make_reader

from conftest import FIXTURES

pytestmark = pytest.mark.graph


# The replay of a healthy run, its commands identical, is tested on docs/nodes.md's hand-run
# recipe: tests/soaring_sim/graph/test_hand_run.py.


def test_esc_loop_refuses_a_bag_without_run_settings(tmp_path: Path) -> None:
    talker = FIXTURES / 'rosbag2' / 'talker'
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.bags.command', 'esc-loop',
                             str(talker), '--out', str(tmp_path / 'o')],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1 and 'run settings' in result.stderr


def _damaged(tmp_path: Path, how: str) -> Path:
    """The split run fixture with its file 2 cut or its file 2 zeroed inside its last chunk."""
    bag = tmp_path / how
    shutil.copytree(FIXTURES / 'soaring' / 'split_run', bag)
    target = bag / 'split_run_2.mcap'
    with target.open('rb') as handle:
        chunk = make_reader(handle).get_summary().chunk_indexes[-1]
    middle = chunk.chunk_start_offset + chunk.chunk_length // 2
    data = bytearray(target.read_bytes())
    if how == 'cut':  # no summary left: refused when the bag is opened
        del data[middle:]
    else:  # summary intact, a compressed chunk corrupt: refused by the player mid-play
        data[middle:middle + 64] = bytes(64)
    target.write_bytes(bytes(data))
    return bag


@pytest.mark.parametrize('how', ['cut', 'corrupt'])
def test_esc_loop_refuses_a_damaged_bag_with_exit_2(how: str, tmp_path: Path,
                                                    ros_domain: int) -> None:
    loop = [sys.executable, '-m', 'soaring_sim.bags.command', 'esc-loop',
            str(_damaged(tmp_path, how)), '--rate', '8', '--out', str(tmp_path / 'o')]
    result = subprocess.run(loop, capture_output=True, text=True, timeout=120)
    assert result.returncode == 2, result.stdout + result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('soaring bag esc-loop: '), result.stderr
    assert 'cannot read' in lines[0]


def test_esc_loop_refuses_an_existing_output_with_exit_2(tmp_path: Path) -> None:
    (tmp_path / 'o' / 'bag').mkdir(parents=True)
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.bags.command', 'esc-loop',
                             str(FIXTURES / 'soaring' / 'split_run'), '--out',
                             str(tmp_path / 'o')], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and 'already exists' in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_esc_loop_names_a_bag_without_metadata_and_offers_recover(tmp_path: Path) -> None:
    bag = tmp_path / 'bag'  # what a recorder killed before it closed the bag leaves
    shutil.copytree(FIXTURES / 'soaring' / 'split_run', bag)
    (bag / 'metadata.yaml').unlink()
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.bags.command', 'esc-loop',
                             str(bag), '--out', str(tmp_path / 'o')],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert lines == [f'soaring bag esc-loop: {bag} has no metadata.yaml (its recorder was '
                     f'stopped before closing it?); try `soaring bag recover {bag}`'], lines

"""Bag in the loop: a recorded run's measurements replayed into a fresh ESC node."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from soaring_sim.bag_io import read_run
from soaring_sim.bagtools.esc_loop import compare_commands

pytestmark = pytest.mark.graph


def test_replayed_measurements_give_the_recorded_commands(tmp_path: Path,
                                                         ros_domain: int) -> None:
    run = tmp_path / 'run'
    flown = subprocess.run([sys.executable, '-m', 'soaring_sim.graph_cli', '--out', str(run),
                            '--species', 'BBA', '--set', 'noise_sigma=0.05', '--set', 'seed=4'],
                           capture_output=True, text=True, timeout=120)
    assert flown.returncode == 0, flown.stderr
    out = tmp_path / 'loop'
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.bagtools.cli', 'esc-loop',
                             str(run / 'bag'), '--out', str(out), '--rate', '4'],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    assert 'commands identical' in result.stdout
    comparison = compare_commands(run / 'bag', out / 'bag')
    assert comparison.matched == comparison.original_count > 100
    assert comparison.max_abs_difference <= 1e-12
    replayed = read_run(out / 'bag')
    # only the replayed measurements and the new commands crossed the graph
    assert {t for t, n in replayed.counts.items() if n} == {'/sensor/measurement',
                                                           '/esc/command'}


def test_esc_loop_refuses_a_bag_without_run_settings(tmp_path: Path) -> None:
    from conftest import FIXTURES
    talker = FIXTURES / 'rosbag2' / 'talker'
    if not talker.exists():
        pytest.skip('shared fixtures not present')
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.bagtools.cli', 'esc-loop',
                             str(talker), '--out', str(tmp_path / 'o')],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1 and 'run settings' in result.stderr

"""Sensor faults through the ROS 2 graph: the robustness command's graph run with every fault on
repeats the in-process run of the same seed, measurement for measurement."""

from __future__ import annotations

import csv
import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from soaring_sim.bags.run_bag import read_run
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.model import STATE_NAMES
from soaring_sim.vehicles import fly_climb

pytestmark = pytest.mark.graph
FAULTS = {'bias': 0.02, 'delay_steps': 3, 'dropout_prob': 0.1, 'quant_step': 0.001}
"""With noise_sigma = 0.05 (the swept fault): every fault on at once."""
SHORT = {'t_max_s': 1.0, 'dt_s': 0.0025}


def test_graph_run_with_faults_equals_the_in_process_run(tmp_path: Path,
                                                         ros_domain: int) -> None:
    out = tmp_path / 'sweep'
    settings = [f'{key}={value}' for key, value in (FAULTS | SHORT).items()]
    argv = [sys.executable, '-m', 'soaring_sim.studies.robustness.command', '--fault',
            'noise_sigma', '--values', '0.05', '--seeds', '3', '--out', str(out)]
    for item in settings:
        argv += ['--set', item]
    result = subprocess.run(argv, capture_output=True, text=True, timeout=180)
    assert result.returncode == 0, result.stderr
    # stderr is a pipe: the runs counted in whole lines, the launcher's stages left out
    assert result.stderr.splitlines()[0] == 'soaring robustness: noise_sigma (graph): 1 run ...'
    assert 'soaring robustness: noise_sigma (graph): 1/1 run in ' in result.stderr
    assert 'graph: ' not in result.stderr and '\r' not in result.stderr, result.stderr
    record = read_run(out / 'graph_runs' / 'noise_sigma-0.05-seed3' / 'bag')
    reference = fly_climb(ClimbConfig(noise_sigma=0.05, seed=3, **FAULTS, **SHORT))

    states = record.streams['/bird/state']
    assert len(states) == len(reference.t_s) == 401
    graph_x = states.position[:, : len(STATE_NAMES)]
    scale = np.maximum(np.abs(reference.x), 1e-12)
    worst = float(np.max(np.abs(graph_x - reference.x) / scale))
    assert worst < 1e-9, f'largest relative state difference {worst:.3e}'
    measured = record.streams['/sensor/measurement'].position[:, 0]
    dropped = np.isnan(reference.J)
    assert 10 < dropped.sum() < 80, 'dropout must reach the run'
    np.testing.assert_array_equal(np.isnan(measured), dropped)
    np.testing.assert_allclose(measured[~dropped], reference.J[~dropped], rtol=1e-12, atol=0)
    commands = record.streams['/esc/command'].velocity[:, 0]
    np.testing.assert_allclose(commands, reference.u_CL_per_s, rtol=1e-12, atol=0)

    with (out / 'runs.csv').open() as handle:
        (row,) = list(csv.DictReader(handle))
    energy = reference.column('E')
    assert float(row['delta_E_J']) == pytest.approx(energy[-1] - energy[0], rel=1e-9)
    assert (row['mode'], row['end_reason'], int(row['dropped'])) == (
        'graph', reference.end_reason, int(dropped.sum()))
    # the dither alone and constant C_L of the same config, flown in process by hand
    config = ClimbConfig(noise_sigma=0.05, seed=3, **FAULTS, **SHORT)
    gains = {}
    for name, zeroed in (('dither', {'a1': 0.0}), ('constant', {'a1': 0.0, 'a2': 0.0})):
        flown = fly_climb(dataclasses.replace(config, **zeroed)).column('E')
        gains[name] = flown[-1] - flown[0]
    assert row['ablation_mode'] == 'in-process'
    assert float(row['delta_E_dither_J']) == gains['dither']
    assert float(row['delta_E_constant_J']) == gains['constant']
    esc = float(row['delta_E_J'])
    assert float(row['feedback_share']) == pytest.approx(
        (esc - gains['dither']) / abs(gains['dither']), rel=1e-12)
    assert float(row['gain_over_constant_J']) == pytest.approx(esc - gains['constant'],
                                                               rel=1e-12)
    assert (out / 'robustness.png').stat().st_size > 10_000

"""The sensor node refuses a bad fault parameter at start, in one line, with exit code 2."""

from __future__ import annotations

import subprocess
import sys

import pytest

pytestmark = pytest.mark.graph


@pytest.mark.parametrize(('parameter', 'named'), [
    ('bias:=.nan', 'bias must be finite'),
    ('delay_steps:=2.5', 'delay_steps must be an integer >= 0, got 2.5'),
    ('dropout_prob:=1.0', 'dropout_prob must lie in [0, 1)'),
    ('quant_step:=-0.1', 'quant_step must be >= 0'),
])
def test_sensor_node_refuses_a_bad_fault_in_one_line(parameter: str, named: str,
                                                     ros_domain: int) -> None:
    result = subprocess.run([sys.executable, '-m', 'wind_sensor.sensor_node', '--ros-args',
                             '-p', parameter], capture_output=True, text=True, timeout=20)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith('wind_sensor: bad parameter: ') and named in lines[0], lines[0]

"""``soaring soar``'s command line: bad input refused in one line, exit 2, before anything
flies; the defaults as documented."""

from __future__ import annotations

import subprocess
import sys

import pytest

from soaring_sim.soar.command import build_parser, soar_settings
from soaring_sim.soar.defaults import SOAR_DEFAULTS

SOAR = [sys.executable, '-m', 'soaring_sim.soar.command']


@pytest.mark.parametrize('argv, named', [
    (['--set', 'level_height_m=0.5'], 'level_height_m'),
    (['--set', 'flight=climb'], 'flight=cycles'),
    (['--set', 'VW_ref_mps=nan'], 'VW_ref_mps'),
    (['--species', 'DODO'], 'DODO'),
    (['--species', 'WAN', '--set', 'species=BBA'], '--species'),
    (['--set', 'pullout_arc_share=-1'], 'pullout_arc_share'),
])
def test_bad_input_is_refused_in_one_line(argv: list[str], named: str, tmp_path) -> None:
    result = subprocess.run([*SOAR, *argv, '--in-process', '--out', str(tmp_path / 'x')],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('soaring soar: ') and named in lines[0], \
        result.stderr
    assert not (tmp_path / 'x').exists()


def test_the_defaults_are_ten_minutes_of_cycles_at_a_held_C_L() -> None:
    settings = soar_settings(build_parser().parse_args([]))
    assert settings['flight'] == 'cycles' and settings['t_max_s'] == 600.0
    assert (settings['a1'], settings['a2'], settings['roll_a1'], settings['roll_a2']) == (0,) * 4
    assert settings['z_floor_m'] == 1.0 and SOAR_DEFAULTS['CL0'] == settings['CL0'] == 1.3
    esc = soar_settings(build_parser().parse_args(['--controller', 'esc']))
    assert (esc['omega_radps'], esc['a1'], esc['a2']) == (10.0, 0.05, 1.0)  # the paper's law


def test_the_periodic_settings_file_flies_closed_loops_that_hold() -> None:
    """configs/periodic.yaml (docs/cycles.md): loops of about 360 deg a cycle that hold 60 s."""
    from pathlib import Path

    import numpy as np

    from soaring_sim.core.config import config_from_mapping
    from soaring_sim.core.flights import fly_flights

    path = Path(__file__).parents[3] / 'configs' / 'periodic.yaml'
    settings = soar_settings(build_parser().parse_args(['--params-file', str(path)]))
    assert settings['shape'] == 'periodic'
    config = config_from_mapping(settings | {'t_max_s': 60.0, 'dt_s': 0.01})
    result = fly_flights([config])
    assert result.end_reasons() == ['time_limit'] and result.cycles[0] >= 7
    # loops closed in the air drift with the wind: successive cycle starts move downwind (-y),
    # not across it as the travelling shape's S-turns do
    x, y = result.cycle['x_start_m'][0], result.cycle['y_start_m'][0]
    keep = ~np.isnan(x)
    dx, dy = np.diff(x[keep][1:]), np.diff(y[keep][1:])
    assert np.all(dy < 0) and np.abs(dx).mean() < 0.5 * np.abs(dy).mean()

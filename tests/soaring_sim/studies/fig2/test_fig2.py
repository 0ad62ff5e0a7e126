"""The Fig. 2 study: planning, tabulating, target checks, step-size study and the command."""

from __future__ import annotations

import csv
import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import pytest

from soaring_sim.core.config import ClimbConfig
from soaring_sim.studies.fig2.study import (
    PHI_DEG,
    TABLE_COLUMNS,
    check_targets,
    fly_in_process,
    plan,
    step_study,
    write_table,
)


def _row(species: str, objective: str, phi: float, gain: float, across: float,
         **extra: object) -> dict[str, object]:
    return {'species': species, 'objective': objective, 'phi_deg': phi, 't_f_s': 3.2,
            'delta_E_J': gain, 'CL_min': 0.5, 'CL_max': 1.4, 'n_max': 2.0,
            'across_wind_m': across, 'upwind_m': 30.0, 'end_reason': 'climb_end'} | extra


def _lines(rows: list[dict[str, object]]) -> dict[str, str]:
    return {c.target: c.line() for c in check_targets(rows)}


def test_plan_covers_every_species_objective_and_roll_angle() -> None:
    configs = plan(ClimbConfig())
    assert len(configs) == 3 * 2 * len(PHI_DEG)
    assert {(c.species, c.objective, c.phi_deg) for c in configs} == {
        (s, o, p) for s in ('WAN', 'BBA', 'GHA') for o in ('edot', 'wdot') for p in PHI_DEG}
    shared = {json.dumps(c.as_dict() | {'species': 0, 'objective': 0, 'phi_deg': 0})
              for c in configs}
    assert len(shared) == 1, 'every run must share one tuning and one set of initial conditions'


def test_plan_refuses_an_unknown_species_by_name() -> None:
    with pytest.raises(ValueError, match='XYZ'):
        plan(ClimbConfig(), species=['XYZ'])


def test_targets_met_by_rows_that_match_the_paper() -> None:
    rows = [_row('WAN', o, p, g, a) for o in ('edot', 'wdot')
            for p, g, a in ((0.0, 107.0, 0.0), (10.0, 80.0, 5.0), (20.0, 58.0, 9.0))]
    checks = check_targets(rows)
    assert all(c.met for c in checks), [c.line() for c in checks if not c.met]


def test_targets_name_each_miss() -> None:
    rows = [_row('BBA', 'edot', 0.0, 80.0, 0.0), _row('BBA', 'edot', 10.0, 20.0, 5.0),
            _row('BBA', 'wdot', 0.0, 60.0, 0.0), _row('BBA', 'wdot', 10.0, 70.0, 4.0)]
    lines = _lines(rows)
    missed = [line for line in lines.values() if line.startswith('[MISSED]')]
    text = '\n'.join(missed)
    assert 'BBA delta_E range' in text          # 20-80 J against 34-50 J
    assert 'J_edot and J_Wdot' in text          # 80 against 60 at phi = 0
    assert 'BBA J_wdot: delta_E falls' in text  # 60 -> 70 J as the bank grows
    assert 'BBA J_edot: delta_E falls' not in text


def test_table_is_written_as_csv_and_markdown(tmp_path: Path) -> None:
    rows = [fly_in_process(c).row() for c in plan(ClimbConfig(), species=['BBA'],
                                                    objectives=['edot'], phi_deg=[0, 20])]
    write_table(rows, tmp_path / 't.csv', tmp_path / 't.md')
    with (tmp_path / 't.csv').open() as handle:
        read = list(csv.DictReader(handle))
    assert [tuple(r) for r in read][0] == TABLE_COLUMNS
    assert [float(r['delta_E_J']) for r in read] == pytest.approx([r['delta_E_J'] for r in rows])
    md = (tmp_path / 't.md').read_text().splitlines()
    assert md[0].startswith('| species | objective |') and len(md) == 2 + len(rows)


def test_a_ten_times_smaller_step_changes_delta_E_by_less_than_half_a_percent() -> None:
    config = dataclasses.replace(ClimbConfig(), species='WAN', objective='edot', phi_deg=10.0)
    (study,) = step_study([config], factor=10)
    assert study['dt_s'] == config.dt_s
    assert study['relative_difference'] < 0.005, study


def test_fig2_command_writes_figure_table_and_target_report(tmp_path: Path) -> None:
    out = tmp_path / 'fig2'
    result = subprocess.run(
        [sys.executable, '-m', 'soaring_sim.studies.fig2.command', '--out', str(out),
         '--species', 'GHA', '--phi-deg', '0', '30', '--no-step-study'],
        capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    for name in ('fig2.png', 'fig2_table.csv', 'fig2_table.md', 'fig2_report.json'):
        assert (out / name).stat().st_size > 0, name
    report = json.loads((out / 'fig2_report.json').read_text())
    assert len(report['rows']) == 4
    assert report['tuning']['omega_radps'] == ClimbConfig().omega_radps
    assert 'GHA delta_E range within 15%' in result.stdout


@pytest.mark.parametrize('argv, named', [
    (['--species', 'XYZ'], 'XYZ'),
    (['--phi-deg', 'nan'], 'phi_deg'),
    (['--set', 'omega_radps=-1'], 'omega_radps'),
])
def test_fig2_command_refuses_bad_input_in_one_line(argv: list[str], named: str,
                                                    tmp_path: Path) -> None:
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.studies.fig2.command', '--out',
                             str(tmp_path / 'o'), *argv], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], result.stderr

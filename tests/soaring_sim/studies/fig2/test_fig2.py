"""The Fig. 2 study: planning, tabulating, target checks, step-size study and the command."""

from __future__ import annotations

import csv
import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from soaring_sim.core.config import ClimbConfig
from soaring_sim.studies.fig2.study import (
    PHI_DEG,
    TABLE_COLUMNS,
    Fig2Run,
    check_targets,
    fly_in_process,
    markdown_table,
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
            for p, g, a in ((0.0, 107.0, 0.0), (10.0, 80.0, -5.0), (20.0, 58.0, -9.0))]
    checks = check_targets(rows)
    assert all(c.met for c in checks), [c.line() for c in checks if not c.met]


def test_targets_name_each_miss() -> None:
    rows = [_row('BBA', 'edot', 0.0, 80.0, 0.0), _row('BBA', 'edot', 10.0, 20.0, -5.0),
            _row('BBA', 'wdot', 0.0, 60.0, 0.0), _row('BBA', 'wdot', 10.0, 70.0, -4.0)]
    lines = _lines(rows)
    missed = [line for line in lines.values() if line.startswith('[MISSED]')]
    text = '\n'.join(missed)
    assert 'BBA delta_E range' in text          # 20-80 J against 34-50 J
    assert 'J_edot and J_Wdot' in text          # 80 against 60 at phi = 0
    assert 'BBA J_wdot: delta_E falls' in text  # 60 -> 70 J as the bank grows
    assert 'BBA J_edot: delta_E falls' not in text


def test_across_wind_growth_is_read_on_magnitudes_of_the_signed_distance() -> None:
    """The rows' across-wind distance is signed (a bank to positive phi drifts to negative
    x); the target holds it to |across| growing with |phi|, whatever the sign."""
    target = 'WAN J_edot: delta_E falls and across-wind distance grows with |phi|'
    def line(across: tuple[float, float, float]) -> str:
        return _lines([_row('WAN', 'edot', p, g, a) for p, g, a in
                       zip((0.0, 10.0, 20.0), (107.0, 80.0, 58.0), across, strict=True)])[target]
    assert line((0.0, -5.0, -9.0)).startswith('[met]')
    assert line((0.0, 5.0, 9.0)).startswith('[met]')
    assert '|across| 0.0 < 5.0 < 9.0 m' in line((0.0, -5.0, -9.0))
    assert line((-9.0, -5.0, 0.0)).startswith('[MISSED]')  # signed values grow, sizes fall


def test_fig2_row_keeps_the_sign_of_the_x_displacement_and_zeroes_round_off() -> None:
    """across_wind_m is x at the end less x at the start, as summary.json; a distance under
    1e-9 m (round-off of a straight climb) is 0, so the table prints 0, not 3.12e-15."""
    t = np.linspace(0.0, 1.0, 5)
    def run(x_end: float, y_end: float) -> Fig2Run:
        cols = {'t': t, 'E': 100.0 + t, 'C_L': np.full(5, 1.0), 'n': np.full(5, 1.5),
                'x': np.linspace(0.0, x_end, 5) + 2.0, 'y': np.linspace(0.0, y_end, 5),
                'z': t}
        return Fig2Run(config=ClimbConfig(), columns=cols, end_reason='climb_end')
    left = run(-4.5, 20.0).row()
    assert left['across_wind_m'] == pytest.approx(-4.5) and left['upwind_m'] == 20.0
    assert run(4.5, 20.0).row()['across_wind_m'] == pytest.approx(4.5)
    straight = run(-3.12e-15, 2e-10).row()
    assert straight['across_wind_m'] == 0.0 and straight['upwind_m'] == 0.0
    table = markdown_table([straight], ('across_wind_m', 'upwind_m'))
    assert table.splitlines()[-1] == '| 0 | 0 |'
    (flown,) = [fly_in_process(c) for c in plan(ClimbConfig(), species=['BBA'],
                                                 objectives=['edot'], phi_deg=[10.0])]
    drift = float(flown.columns['x'][-1] - flown.columns['x'][0])
    assert drift < 0 and flown.row()['across_wind_m'] == drift


def test_fig2_figure_tells_objective_by_line_style_and_bank_by_shade(
        tmp_path: Path, kept_figures: list) -> None:
    """J_edot solid and J_Wdot dashed in the same shade for the same bank; the legend names
    each bank and each objective with its style; each bank is written at the end of its 3D
    path, whose z label reads upright."""
    from soaring_sim.studies.fig2.plot import plot_fig2
    t = np.linspace(0.0, 1.0, 20)
    runs = [Fig2Run(config=dataclasses.replace(ClimbConfig(), species='BBA', objective=o,
                                               phi_deg=phi),
                    columns={'t': t, 'E': 500.0 + (30.0 - phi) * t, 'x': -phi * t,
                             'y': 10.0 * t, 'z': 2.0 + 5.0 * t},
                    end_reason='climb_end')
            for o in ('edot', 'wdot') for phi in (0.0, 10.0, 20.0)]
    path = plot_fig2(runs, tmp_path / 'fig2.png')
    assert path.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
    (fig,) = kept_figures
    ax3d, ax_e = fig.axes
    lines = ax_e.get_lines()
    styles = [line.get_linestyle() for line in lines]
    assert styles == ['-'] * 3 + ['--'] * 3
    colours = [line.get_color() for line in lines]
    assert colours[:3] == colours[3:] and len(set(map(tuple, colours[:3]))) == 3
    labels = [text.get_text() for text in ax_e.get_legend().get_texts()]
    assert labels[:3] == [f'$\\phi$ = {p}°' for p in (0, 10, 20)]
    assert 'solid' in labels[3] and 'dot e' in labels[3]
    assert 'dashed' in labels[4] and 'dot W' in labels[4]
    assert sorted(text.get_text() for text in ax3d.texts) == ['0°', '10°', '20°']
    assert ax3d.zaxis.label.get_rotation() == 90 and not ax3d.zaxis.get_rotate_label('z')


def test_a_met_target_says_whether_the_ESC_or_the_dither_met_it() -> None:
    """With the ablation columns, a met target is the ESC's only when every row it draws on
    has a feedback share at the floor (25%); one row under it makes it the dither's."""
    rows = [_row('WAN', o, p, g, a, feedback_share=0.3) for o in ('edot', 'wdot')
            for p, g, a in ((0.0, 107.0, 0.0), (10.0, 80.0, -5.0), (20.0, 58.0, -9.0))]
    lines = _lines(rows)
    assert all(line.startswith('[met by the ESC]') for line in lines.values()), lines
    rows[2]['feedback_share'] = 0.2  # J_edot at 20 deg: an end of the range, its own row
    lines = _lines(rows)
    assert lines['WAN delta_E range within 15% of 58-107 J'].startswith('[met by the dither]')
    assert lines['WAN J_edot: delta_E falls and across-wind distance grows with |phi|'
                 ].startswith('[met by the dither]')
    assert lines['WAN J_wdot: delta_E falls and across-wind distance grows with |phi|'
                 ].startswith('[met by the ESC]')
    assert lines['WAN J_edot phi=10 deg t_f within 10% of 3.26 s'].startswith('[met by the ESC]')
    plain = _lines([{k: v for k, v in r.items() if k != 'feedback_share'} for r in rows])
    assert all(line.startswith('[met] ') for line in plain.values())


def test_ablated_rows_are_the_climbs_flown_with_the_gains_set_by_hand() -> None:
    """fig2's ablation columns: the same climb with a1 = 0 and with a1 = a2 = 0 (fly_climb),
    the share and the gain over constant by hand, and who met it at the 25% floor."""
    from soaring_sim.studies.fig2.mechanism import ablated_rows
    configs = plan(dataclasses.replace(ClimbConfig(), dt_s=0.005), species=['GHA'],
                   objectives=['wdot'], phi_deg=[0.0, 20.0])
    rows = ablated_rows([fly_in_process(c) for c in configs])
    for config, row in zip(configs, rows, strict=True):
        def gain(c: ClimbConfig) -> float:
            return fly_in_process(c).row()['delta_E_J']
        dither = gain(dataclasses.replace(config, a1=0.0))
        constant = gain(dataclasses.replace(config, a1=0.0, a2=0.0))
        share = (row['delta_E_J'] - dither) / abs(dither)
        assert row['delta_E_dither_J'] == pytest.approx(dither, rel=1e-9)
        assert row['delta_E_constant_J'] == pytest.approx(constant, rel=1e-9)
        assert row['feedback_share'] == pytest.approx(share, rel=1e-9)
        assert row['gain_over_constant_J'] == pytest.approx(row['delta_E_J'] - constant,
                                                            rel=1e-9)
        assert row['met_by'] == ('ESC' if share >= 0.25 else 'dither')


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
    for name in ('fig2_adaptation.csv', 'fig2_adaptation.md', 'fig2_adaptation.png'):
        assert (out / name).stat().st_size > 0, name
    assert len(report['adaptation']['rows']) == 4 * 5  # every climb from five C_L0
    assert 'GHA J_edot: ESC' in result.stdout and 'dither alone' in result.stdout
    assert ' of 4 climbs pass every seeking criterion at their own dither phase' in result.stdout


@pytest.mark.parametrize('argv, named', [
    (['--species', 'XYZ'], 'XYZ'),
    (['--share-floor', 'inf'], 'share_floor'),
    (['--regime', 'loud'], 'regime'),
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

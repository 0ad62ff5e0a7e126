"""The fig2g command: table, figures, verdict lines and one-line refusals."""

from __future__ import annotations

import csv
import json

import pytest

from soaring_sim.optimal.command import main


def test_fig2g_writes_table_and_figure(tmp_path, capsys) -> None:
    assert main(['--out', str(tmp_path), '--t-f-max-s', '1', '--no-species',
                 '--intervals', '8', '--reading', 'caption']) == 0
    with (tmp_path / 'fig2g_table.csv').open() as handle:
        rows = list(csv.DictReader(handle))
    assert [r['reading'] for r in rows] == ['caption', 'caption', 'ESC']
    assert rows[0]['t_f_max_s'] == '1.0' and rows[-1]['t_f_max_s'] == 'ESC'
    assert rows[0]['status'] == 'Solve_Succeeded'
    assert (tmp_path / 'fig2g.png').stat().st_size > 10_000
    assert 'delta_E_J' in (tmp_path / 'fig2g_table.md').read_text()
    out, err = capsys.readouterr()
    assert '[caption] t_f_max 1 s' in err
    verdicts = [line for line in out.splitlines() if line.startswith('[')]
    assert len(verdicts) == 4 and verdicts[1].startswith('[not run] t_f_max = 2 s')


def test_fig2g_all_readings_default_reading_first(tmp_path, capsys) -> None:
    assert main(['--out', str(tmp_path), '--t-f-max-s', '1', '--no-species',
                 '--intervals', '8']) == 0
    report = json.loads((tmp_path / 'fig2g_report.json').read_text())
    assert [r['reading'] for r in report['rows']] == ['caption'] * 2 + ['esc-warm'] * 2 + [
        'fixed-tf'] * 2 + ['ESC']
    assert report['figures'] == {'caption': 'fig2g.png', 'esc-warm': 'fig2g_esc-warm.png',
                                 'fixed-tf': 'fig2g_fixed-tf.png'}
    assert all((tmp_path / name).exists() for name in report['figures'].values())
    assert len(report['verdicts']) == 12
    assert 'caption: ' in capsys.readouterr().out


@pytest.mark.parametrize('argv, reason', [
    (['--reading', 'foo'], "argument --reading: invalid choice: 'foo'"),
    (['--t-f-max-s', 'abc'], "argument --t-f-max-s: 'abc' is not a number"),
    (['--t-f-max-s', 'nan'], "argument --t-f-max-s: 'nan' is not a finite number"),
    (['--t-f-max-s', '0'], "argument --t-f-max-s: '0' must exceed 0.05 s"),
    (['--intervals', '2'], "argument --intervals: '2' must be >= 4"),
])
def test_fig2g_refuses_bad_arguments_in_one_line(tmp_path, capsys, argv, reason) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(['--out', str(tmp_path / 'never'), *argv])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith(f'fig2g: {reason}') and err.count('\n') == 1, err
    assert not (tmp_path / 'never').exists()


def test_fig2g_refuses_bad_settings_in_one_line(tmp_path, capsys) -> None:
    assert main(['--out', str(tmp_path / 'never'), '--species', 'XYZ']) == 2
    err = capsys.readouterr().err
    assert err.startswith("fig2g: unknown species 'XYZ'") and err.count('\n') == 1
    assert not (tmp_path / 'never').exists()


def test_fig2g_help_names_the_readings(capsys) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(['--help'])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    assert all(name in out for name in ('caption', 'esc-warm', 'fixed-tf'))

"""The fig2g command: table, figures, verdict lines and one-line refusals."""

from __future__ import annotations

import csv
import dataclasses
import json

import pytest

from soaring_sim.core.paper_reading import fig2_config
from soaring_sim.optimal.command import main
from soaring_sim.vehicles import fly_climb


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
    assert err.startswith(f'soaring fig2g: {reason}') and err.count('\n') == 1, err
    assert not (tmp_path / 'never').exists()


def test_fig2g_refuses_bad_settings_in_one_line(tmp_path, capsys) -> None:
    assert main(['--out', str(tmp_path / 'never'), '--species', 'XYZ']) == 2
    err = capsys.readouterr().err
    assert err.startswith("soaring fig2g: unknown species 'XYZ'") and err.count('\n') == 1
    assert not (tmp_path / 'never').exists()


def test_fig2g_help_names_the_readings(capsys) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(['--help'])
    assert exit_.value.code == 0
    out = capsys.readouterr().out
    assert all(name in out for name in ('caption', 'esc-warm', 'fixed-tf'))


def _gain(config) -> float:
    """delta_E (J) of ``config`` flown by hand."""
    energy = fly_climb(config).column('E')
    return float(energy[-1] - energy[0])


def test_fig2g_judges_every_esc_climb_three_ways(tmp_path, capsys) -> None:
    """The ESC row and each species row carry the same config (--set included) flown with
    a1 = 0 and with a1 = a2 = 0; the optima carry their gain over constant C_L; one line per
    ESC climb gives the three gains and the share."""
    assert main(['--out', str(tmp_path), '--t-f-max-s', '1', '--intervals', '8',
                 '--reading', 'caption', '--set', 'a2=0.8']) == 0
    expected = {}
    for species in ('WAN', 'BBA', 'GHA'):
        config = fig2_config(species, 'edot', 10.0, a2=0.8)
        esc = _gain(config)
        dither = _gain(dataclasses.replace(config, a1=0.0))
        constant = _gain(dataclasses.replace(config, a1=0.0, a2=0.0))
        expected[species] = (esc, dither, constant)
    with (tmp_path / 'fig2g_table.csv').open() as handle:
        rows = list(csv.DictReader(handle))
    esc, dither, constant = expected['WAN']
    (esc_row,) = [r for r in rows if r['reading'] == 'ESC']
    assert float(esc_row['delta_E_J']) == esc
    assert float(esc_row['delta_E_dither_J']) == dither
    assert float(esc_row['delta_E_constant_J']) == constant
    assert float(esc_row['feedback_share']) == pytest.approx((esc - dither) / abs(dither),
                                                             rel=1e-12)
    assert float(esc_row['gain_over_constant_J']) == pytest.approx(esc - constant, rel=1e-12)
    for row in rows[:-1]:
        assert (row['delta_E_dither_J'], row['delta_E_constant_J'], row['feedback_share']) == (
            '', '', '')
        assert float(row['gain_over_constant_J']) == pytest.approx(
            float(row['delta_E_J']) - constant, rel=1e-12)
    with (tmp_path / 'fig2g_species.csv').open() as handle:
        gaps = {r['species']: r for r in csv.DictReader(handle)}
    assert set(gaps) == set(expected)
    out = capsys.readouterr().out
    for species, (esc, dither, constant) in expected.items():
        row = gaps[species]
        assert float(row['delta_E_ESC_J']) == esc
        assert float(row['delta_E_dither_J']) == dither
        assert float(row['delta_E_constant_J']) == constant
        share = (esc - dither) / abs(dither)
        assert float(row['feedback_share']) == pytest.approx(share, rel=1e-12)
        assert float(row['gain_over_constant_J']) == pytest.approx(esc - constant, rel=1e-12)
        assert float(row['gap_constant_J']) == pytest.approx(
            float(row['delta_E_opt_J']) - constant, rel=1e-12)
        assert (f'{species} (t_f_max = t_f_ESC): ESC {esc:.1f} J, dither alone {dither:.1f} J, '
                f'constant C_L {constant:.1f} J, feedback share {100 * share:+.1f}%') in out
    assert out.count('(t_f_max study): ESC ') == 1

"""The fig2g command: table, figure and one-line refusals."""

from __future__ import annotations

import csv

from soaring_sim.fig2g_cli import main


def test_fig2g_writes_table_and_figure(tmp_path, capsys) -> None:
    assert main(['--out', str(tmp_path), '--t-f-max-s', '1', '--no-species',
                 '--intervals', '30']) == 0
    with (tmp_path / 'fig2g_table.csv').open() as handle:
        rows = list(csv.DictReader(handle))
    assert [r['t_f_max_s'] for r in rows][0] == '1.0' and rows[-1]['t_f_max_s'] == 'ESC'
    assert len(rows) == 3 and rows[0]['status'] == 'Solve_Succeeded'
    assert (tmp_path / 'fig2g.png').stat().st_size > 10_000
    assert 'delta_E_J' in (tmp_path / 'fig2g_table.md').read_text()
    assert 't_f_max 1 s' in capsys.readouterr().err


def test_fig2g_refuses_bad_input_in_one_line(tmp_path, capsys) -> None:
    assert main(['--out', str(tmp_path), '--species', 'XYZ']) == 2
    err = capsys.readouterr().err
    assert err.startswith('fig2g: ') and err.count('\n') == 1
    assert main(['--out', str(tmp_path), '--t-f-max-s', '0']) == 2
    assert 'must exceed 0.05 s' in capsys.readouterr().err

"""``soaring compare SWEEP --field movebank:TRACKS`` end to end on the committed fixture: the
table, the figure, the summary of what was read and left out, the paper's Table 3 rows beside
ours, and one-line refusals of bad files and settings."""

from __future__ import annotations

import csv
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest
from movebank_tracks import FIXTURE, generate, write
from small_sweep import COMPARE

from figure_checks import check_figure

# Table 3 of the paper's supplement, typed from the paper (J_edot's e_a is printed "4.83.45")
PAPER_TABLE3 = {'J_edot': ('4.83', '2.36', '0.111', '0.166', '0.203', '0.512', '1.007', '1.209'),
                'J_Wdot': ('-1.6', '-3.32', '0.278', '0.162', '0.07', '1.955', '1.123', '0.452')}


def _compare(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*COMPARE, *args], capture_output=True, text=True, timeout=180)


def test_the_fixture_compared_writes_table_figure_and_summary(sweep_bag: Path,
                                                              tmp_path: Path) -> None:
    truth = write(tmp_path / 'same.csv.gz')  # the committed fixture's truth
    out = tmp_path / 'cmp'
    result = _compare(str(sweep_bag), '--field', f'movebank:{FIXTURE}', '--out', str(out))
    assert result.returncode == 0, result.stderr
    for name in ('table3.csv', 'table3.md', 'fig3.png', 'field_summary.json',
                 'field_tracks.csv', 'table3_paper.csv'):
        assert (out / name).is_file(), name
    summary = json.loads((out / 'field_summary.json').read_text())
    kinds = [r['kind'] for r in truth.rows]
    assert summary['fixes_dropped'] == {'bad timestamp': 0} | truth.drops
    assert summary['steps_dropped'] == {'gap': kinds.count('gap'), 'no ground speed': 0,
                                        'on the water': kinds.count('sitting'),
                                        'no wind': kinds.count('no wind'), 'calm': 0}
    chosen = [r for r in truth.flight() if r['upwind'] and r['VW_ref'] < 15.0]
    assert summary['subset'] == sum(r['upwind'] for r in truth.flight())
    assert summary['samples'] == len(chosen)
    assert f'field samples: {len(chosen):,} of {summary["subset"]:,} with VW_ref < 15 m/s' \
        in result.stdout
    # the field row's line is the least-squares line of the true samples (within the 1%)
    slope, intercept = np.polyfit([r['V_wf'] for r in chosen], [r['V_g'] for r in chosen], 1)
    with (out / 'table3.csv').open() as handle:
        field = next(r for r in csv.DictReader(handle) if r['dataset'] == 'field')
    assert float(field['slope']) == pytest.approx(slope, rel=0.01)
    assert float(field['intercept']) == pytest.approx(intercept, rel=0.01)
    with (out / 'field_tracks.csv').open() as handle:
        tracks = list(csv.DictReader(handle))
    assert sum(int(t['samples']) for t in tracks) == summary['subset']
    # the paper's rows, printed and written beside ours
    with (out / 'table3_paper.csv').open() as handle:
        paper = [r for r in csv.DictReader(handle) if r['source'] == 'paper, Table 3']
    for row in paper:
        assert tuple(row[k] for k in ('e_a_pct', 'e_b_pct', 'L2_VW_ref', 'L2_V_g', 'L2_V_a',
                                      'DW_VW_ref', 'DW_V_g', 'DW_V_a')) \
            == PAPER_TABLE3[row['dataset']]
        assert '| ' + ' | '.join(PAPER_TABLE3[row['dataset']]) + ' |' in result.stdout
    assert '"4.83.45"' in result.stdout


def _one_line(result: subprocess.CompletedProcess) -> str:
    assert result.returncode == 2, result.stdout + result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    return lines[0]


def test_bad_movebank_files_and_settings_get_one_line(sweep_bag: Path, tmp_path: Path) -> None:
    text, _ = generate(birds=1, legs=1, steps_per_leg=30, spoil=False)
    no_lat = tmp_path / 'no_lat.csv'
    no_lat.write_text(text.replace('location.lat', 'lat', 1))
    assert "missing column 'location-lat'" in _one_line(
        _compare(str(sweep_bag), '--field', f'movebank:{no_lat}', '--out', str(tmp_path / 'a')))
    header, *rows = text.splitlines()
    sitting = tmp_path / 'sitting.csv'
    sitting.write_text('\n'.join([header] + [','.join(r.split(',')[:6] + ['sitting']
                                                      + r.split(',')[7:]) for r in rows]))
    assert 'no flight left' in _one_line(
        _compare(str(sweep_bag), '--field', f'movebank:{sitting}', '--out',
                 str(tmp_path / 'b')))
    good = tmp_path / 'good.csv'
    good.write_text(text)
    assert 'unknown setting(s): max_gap (did you mean max_gap_s?)' in _one_line(
        _compare(str(sweep_bag), '--field', f'movebank:{good}', '--field-set', 'max_gap=5',
                 '--out', str(tmp_path / 'c')))
    assert 'max_gap_s must be > 0' in _one_line(
        _compare(str(sweep_bag), '--field', f'movebank:{good}', '--field-set', 'max_gap_s=-1',
                 '--out', str(tmp_path / 'd')))
    assert '--field-set is for --field movebank:PATH' in _one_line(
        _compare(str(sweep_bag), '--field', str(good), '--field-set', 'max_gap_s=5',
                 '--out', str(tmp_path / 'e')))
    assert 'no such Movebank file' in _one_line(
        _compare(str(sweep_bag), '--field', f'movebank:{tmp_path / "absent.csv"}',
                 '--out', str(tmp_path / 'f')))


def test_fig3_from_movebank_keeps_its_legend_off_the_histograms(sweep_bag: Path, tmp_path: Path,
                                                                kept_figures, capsys) -> None:
    """Three datasets (the field's tracks, J_edot, J_Wdot): one legend below the figure, none
    on a histogram, each histogram's means in its title; on the canvas, nothing unmarked
    outside its axes."""
    from bio_compare.compare_cli import main

    assert main([str(sweep_bag), '--field', f'movebank:{FIXTURE}', '--out',
                 str(tmp_path / 'mb')]) == 0
    capsys.readouterr()
    (figure,) = kept_figures
    check_figure(figure)
    renderer = figure.canvas.get_renderer()
    (legend,) = figure.legends
    assert all(ax.get_legend() is None for ax in figure.axes[1:])
    box = legend.get_window_extent(renderer)
    assert not any(box.overlaps(ax.get_window_extent(renderer)) for ax in figure.axes)
    for ax in figure.axes[1:]:
        assert 'means: field ' in ax.get_title() and 'J_edot' in ax.get_title()

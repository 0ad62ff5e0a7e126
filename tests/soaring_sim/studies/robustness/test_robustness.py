"""The robustness command in process: a tiny sweep writes its rows, summary and figure; bad
input is refused in one line with exit code 2."""

from __future__ import annotations

import csv
import dataclasses
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from figure_checks import check_figure
from soaring_sim.core.config import ClimbConfig
from soaring_sim.studies.robustness.command import main
from soaring_sim.studies.robustness.study import (
    MIN_SPAN_FRACTION,
    RUN_COLUMNS,
    fault_values,
    honest_ylim,
    plot_robustness,
    summarise,
)
from soaring_sim.vehicles import fly_climb

SHORT = ('--set', 't_max_s=0.5', '--set', 'dt_s=0.0025')
"""200 steps per run: enough to see a fault, quick to fly."""


def test_tiny_sweep_writes_every_run_the_summary_and_the_figure(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / 'sweep'
    code = main(['--fault', 'noise_sigma', '--values', '0', '0.2', '--seeds', '4', '5',
                 '--in-process', *SHORT, '--out', str(out)])
    assert code == 0
    with (out / 'runs.csv').open() as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0]) == RUN_COLUMNS
    assert [(float(r['value']), int(r['seed'])) for r in rows] == [
        (0.0, 4), (0.0, 5), (0.2, 4), (0.2, 5)]
    assert {r['fault'] for r in rows} == {'noise_sigma'}
    assert {r['mode'] for r in rows} == {'in-process'}
    reference = fly_climb(ClimbConfig(noise_sigma=0.2, seed=5, t_max_s=0.5,
                                      dt_s=0.0025)).column('E')
    assert float(rows[3]['delta_E_J']) == reference[-1] - reference[0]
    assert rows[0]['delta_E_J'] == rows[1]['delta_E_J'] != rows[2]['delta_E_J']
    assert all(r['end_reason'] == 'time_limit' and int(r['steps']) == 200 for r in rows)
    with (out / 'summary.csv').open() as handle:
        assert [float(r['value']) for r in csv.DictReader(handle)] == [0.0, 0.2]
    png = (out / 'robustness.png').read_bytes()
    assert png[:8] == b'\x89PNG\r\n\x1a\n' and len(png) > 10_000
    printed = capsys.readouterr().out
    assert '| noise_sigma | runs | delta_E_mean_J' in printed
    assert '| 0.2 | 2 |' in printed


def _gain(config: ClimbConfig) -> float:
    """delta_E (J) of ``config`` flown by hand."""
    energy = fly_climb(config).column('E')
    return float(energy[-1] - energy[0])


def test_every_run_is_flown_again_with_the_dither_alone_and_constant_CL(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Each row's dither-alone and constant-C_L gains are its own config (fault, value, seed)
    flown with a1 = 0 and a1 = a2 = 0; the share and gain over constant follow from them, and
    the summary and printed table carry their means."""
    out = tmp_path / 'three_way'
    assert main(['--fault', 'noise_sigma', '--values', '0', '0.3', '--seeds', '1', '2',
                 '--in-process', *SHORT, '--out', str(out)]) == 0
    with (out / 'runs.csv').open() as handle:
        rows = list(csv.DictReader(handle))
    assert tuple(rows[0])[-5:] == ('delta_E_dither_J', 'delta_E_constant_J', 'feedback_share',
                                   'gain_over_constant_J', 'ablation_mode')
    by_hand = {}
    for row in rows:
        config = ClimbConfig(noise_sigma=float(row['value']), seed=int(row['seed']),
                             t_max_s=0.5, dt_s=0.0025)
        esc = _gain(config)
        dither = _gain(dataclasses.replace(config, a1=0.0))
        constant = _gain(dataclasses.replace(config, a1=0.0, a2=0.0))
        by_hand[(row['value'], row['seed'])] = (dither, constant, (esc - dither) / abs(dither),
                                                esc - constant)
        assert float(row['delta_E_J']) == esc
        assert float(row['delta_E_dither_J']) == dither
        assert float(row['delta_E_constant_J']) == constant
        assert float(row['feedback_share']) == pytest.approx((esc - dither) / abs(dither),
                                                             rel=1e-12)
        assert float(row['gain_over_constant_J']) == pytest.approx(esc - constant, rel=1e-12)
        assert row['ablation_mode'] == 'in-process'
    # the noise reaches the ESC's climb; the dither alone flies the same whatever J says
    assert rows[2]['delta_E_J'] != rows[3]['delta_E_J']
    assert len({row['delta_E_dither_J'] for row in rows}) == 1
    assert len({row['delta_E_constant_J'] for row in rows}) == 1
    with (out / 'summary.csv').open() as handle:
        summary = {r['value']: r for r in csv.DictReader(handle)}
    for value, row in summary.items():
        mine = [v for (val, _), v in by_hand.items() if val == value]
        for i, name in enumerate(('delta_E_dither_mean_J', 'delta_E_constant_mean_J',
                                  'feedback_share_mean', 'gain_over_constant_mean_J')):
            assert float(row[name]) == pytest.approx(np.mean([v[i] for v in mine]), rel=1e-12)
    printed = capsys.readouterr().out
    assert ('| delta_E_dither_mean_J | delta_E_constant_mean_J | feedback_share_mean | '
            'gain_over_constant_mean_J |') in printed


def test_summary_means_the_three_way_columns_over_finite_values() -> None:
    rows = [{'value': 1, 'seed': s, 'delta_E_J': 3.0, 't_f_s': 1.0, 'n_max': 1.0,
             'end_reason': 'climb_end', 'delta_E_dither_J': d, 'delta_E_constant_J': 4.0,
             'feedback_share': f, 'gain_over_constant_J': -1.0}
            for s, (d, f) in enumerate([(2.0, 0.5), (0.0, math.nan)])]
    (row,) = summarise(rows)
    assert (row['delta_E_dither_mean_J'], row['delta_E_constant_mean_J'],
            row['feedback_share_mean'], row['gain_over_constant_mean_J']) == (1.0, 4.0, 0.5, -1.0)


def test_dropout_rows_count_the_dropped_measurements(tmp_path: Path) -> None:
    out = tmp_path / 'dropout'
    assert main(['--fault', 'dropout_prob', '--range', '0', '0.4', '2', '--seeds', '0',
                 '--in-process', *SHORT, '--out', str(out)]) == 0
    with (out / 'runs.csv').open() as handle:
        dropped = {float(r['value']): int(r['dropped']) for r in csv.DictReader(handle)}
    assert dropped[0.0] == 0
    assert 0.3 * 201 < dropped[0.4] < 0.5 * 201


def test_the_delta_E_axis_spans_at_least_a_tenth_of_the_gain() -> None:
    """A 0.3 J effect on a 93 J gain gets an axis 9.5 J tall, centred on the values; a wide
    spread keeps its own range (5% each side); all zeros get 1 J; nothing finite, None."""
    low, high = honest_ylim([93.14, 93.26, 93.43, 93.52, 95.36])
    assert high - low == pytest.approx(MIN_SPAN_FRACTION * 95.36)
    assert (low + high) / 2 == pytest.approx((93.14 + 95.36) / 2)
    assert honest_ylim([10.0, 90.0]) == pytest.approx((6.0, 94.0))
    assert honest_ylim([0.0, 0.0]) == (-0.5, 0.5)
    assert honest_ylim([math.nan]) is None


def test_the_figure_does_not_zoom_into_a_negligible_effect(tmp_path: Path,
                                                           kept_figures: list) -> None:
    rows = [{'fault': 'bias', 'value': v, 'seed': 0, 'delta_E_J': g, 't_f_s': 3.5,
             'n_max': 2.3, 'end_reason': 'climb_end', 'delta_E_dither_J': 93.52,
             'delta_E_constant_J': 95.36, 'feedback_share': 0.0, 'gain_over_constant_J': -2.0}
            for v, g in ((0.0, 93.14), (0.1, 93.26), (0.25, 93.43))]
    path = plot_robustness(rows, tmp_path / 'r.png', fault='bias', config=ClimbConfig(),
                           mode='in-process')
    assert path.stat().st_size > 10_000
    (fig,) = kept_figures
    check_figure(fig)
    low, high = fig.axes[0].get_ylim()
    assert high - low >= MIN_SPAN_FRACTION * 95.36 - 1e-9
    assert low < 93.14 and high > 95.36


def test_fault_values_merge_a_range_and_explicit_values() -> None:
    assert fault_values('bias', [0.5, -0.1], (0.0, 1.0, 3)) == [-0.1, 0.0, 0.5, 1.0]
    assert fault_values('delay_steps', [2], (0, 9, 4)) == [0, 2, 3, 6, 9]
    assert all(isinstance(v, int) for v in fault_values('delay_steps', [1.0]))


def test_summary_statistics_per_value() -> None:
    rows = [{'value': 0.1, 'seed': s, 'delta_E_J': g, 't_f_s': 2.0, 'n_max': 1.5,
             'end_reason': 'climb_end'} for s, g in enumerate([1.0, 2.0, 6.0])]
    (row,) = summarise(rows)
    assert (row['runs'], row['delta_E_mean_J'], row['delta_E_min_J'], row['delta_E_max_J']) == (
        3, 3.0, 1.0, 6.0)
    assert row['delta_E_std_J'] == pytest.approx(float(np.std([1.0, 2.0, 6.0], ddof=1)))
    assert row['end_reasons'] == 'climb_end:3'
    assert math.isnan(summarise([rows[0] | {'delta_E_J': math.nan}])[0]['delta_E_mean_J'])


@pytest.mark.parametrize(('args', 'reason'), [
    (['--fault', 'wind', '--values', '1'], r"invalid choice: 'wind'"),
    (['--fault', 'bias'], r'no fault values: give --values and/or --range'),
    (['--fault', 'bias', '--values', 'nan'], r"'nan' is not a finite number"),
    (['--fault', 'bias', '--values', 'x'], r"'x' is not a number"),
    (['--fault', 'dropout_prob', '--values', '0.5', '1.0'], r'dropout_prob must lie in \[0, 1\)'),
    (['--fault', 'noise_sigma', '--values', '-0.1'], r'noise_sigma must be >= 0'),
    (['--fault', 'delay_steps', '--values', '1.5'], r'delay_steps values must be whole numbers'),
    (['--fault', 'bias', '--values', '1', '--seeds', '-1'], r"'-1' must be >= 0"),
    (['--fault', 'bias', '--values', '1', '--seeds', '2', '2'], r'seeds repeat'),
    (['--fault', 'bias', '--values', '1', '--set', 'bias=2'], r'--set bias conflicts'),
    (['--fault', 'bias', '--values', '1', '--set', 'species=DODO'], r"unknown species 'DODO'"),
    (['--fault', 'bias', '--range', '0', '1', '0'], r'--range COUNT must be >= 1'),
    (['--fault', 'bias', '--range', '1', '0', '3'], r'--range min \(1\) must not exceed max'),
])
def test_bad_input_is_refused_in_one_line(args: list[str], reason: str, tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    argv = [*args, '--in-process', '--out', str(tmp_path / 'never')]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own refusals
        code = exc.code
    assert code == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('soaring robustness: '), lines
    assert re.search(reason, lines[0]), lines[0]
    assert not (tmp_path / 'never').exists()


def test_the_command_line_refuses_without_a_traceback(tmp_path: Path) -> None:
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.studies.robustness.command',
                             '--fault', 'quant_step', '--values', 'inf', '--in-process'],
                            capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert result.returncode == 2
    assert result.stderr.strip() == ("soaring robustness: argument --values: 'inf' is not a finite "
                                     'number (see --help)')
    assert not (tmp_path / 'runs').exists()

"""The sweep engine: grid points match the in-process loop, the bag holds what the chunks hold,
and neither Dask, the chunking nor an interruption changes the result."""

from __future__ import annotations

import dataclasses
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from soaring_sim.core.climb import END_REASONS
from soaring_sim.sweep import (
    GridSample,
    SweepError,
    chunk_path,
    dask_client,
    missing_chunks,
    plan_chunks,
    read_chunk,
    read_sweep,
    run_sweep,
)
from soaring_sim.sweep.bag import CLIMB_FIELDS, SAMPLE_FIELDS, SWEEP_KEY
from soaring_sim.sweep.chunks import climb_ids
from soaring_sim.sweep.config import SweepConfig, sweep_config_from_mapping
from sweep_helpers import TINY_SWEEP as TINY

CONFIGS = Path(__file__).resolve().parents[3] / 'configs'


@pytest.fixture(scope='module')
def tiny() -> SweepConfig:
    return sweep_config_from_mapping(TINY)


@pytest.fixture(scope='module')
def reference(tiny: SweepConfig, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The tiny sweep flown uninterrupted in this process: its bag."""
    out = tmp_path_factory.mktemp('reference')
    outcome = run_sweep(tiny, out, progress=False)
    assert outcome.bag is not None
    return outcome.bag


def _assert_same_bag(a: Path, b: Path) -> None:
    ra, rb = read_sweep(a), read_sweep(b)
    for table in ('climbs', 'samples'):
        left, right = getattr(ra, table), getattr(rb, table)
        assert left.keys() == right.keys()
        for name in left:
            np.testing.assert_array_equal(left[name], right[name], err_msg=f'{table}.{name}')
    assert ra.meta['counts'] == rb.meta['counts']


def test_the_bag_holds_every_climb_and_the_samples_of_the_kept_ones(
        tiny: SweepConfig, reference: Path) -> None:
    record = read_sweep(reference)
    climbs, samples, meta = record.climbs, record.samples, record.meta
    assert list(climbs) == list(CLIMB_FIELDS) and list(samples) == list(SAMPLE_FIELDS)
    np.testing.assert_array_equal(climbs['climb_id'], np.arange(tiny.simulations()))
    chunks = plan_chunks(tiny)
    arrays = [read_chunk(chunk_path(reference.parent, tiny, c), tiny, c) for c in chunks]
    np.testing.assert_array_equal(climbs['delta_E_J'],
                                  np.concatenate([a['delta_E_J'] for a in arrays]))
    assert meta['species'] == ['BBA', 'WAN_a'] and meta['objectives'] == ['edot', 'wdot']
    assert meta['end_reasons'] == list(END_REASONS) and meta['config'] == tiny.as_dict()
    assert set(record.species()) == {'BBA', 'WAN_a'}
    complete = climbs['end_code'] == END_REASONS.index('climb_end') + 1
    kept = ((climbs['delta_E_J'] > 0) & complete & (climbs['n_max'] < 2.0)
            & (climbs['VW_ref_mps'] < 10.0))
    floor = np.where(climbs['species'] == 0, 18.0, 8.98)
    counts = meta['counts']
    total = counts['total']
    assert total['net_gain'] == int((climbs['delta_E_J'] > 0).sum())
    assert total['complete'] == int(((climbs['delta_E_J'] > 0) & complete).sum())
    assert total['VW_ref<10'] == int(kept.sum())
    assert total['n_max<2'] > total['VW_ref<10']
    assert counts['BBA edot']['sampled'] == 0 < counts['WAN_a edot']['sampled']
    assert total['sampled'] < total['VW_ref<10']
    assert len(samples['climb_id']) == total['points'] <= total['sampled'] * 3
    assert len(set(samples['climb_id'])) == total['sampled']
    assert total['complete/filter_then_draw sampled'] >= total['sampled']  # drawn among passing
    assert total['complete/filter_then_draw points'] == 3 * total[
        'complete/filter_then_draw sampled']
    assert set(samples['climb_id']) <= set(climbs['climb_id'][kept])
    assert np.all(samples['V_a'] >= floor[samples['climb_id']])
    assert np.all(samples['t_s'] <= climbs['t_f_s'][samples['climb_id']])
    assert set(samples['resample']) == {0, 1, 2}
    for name in SAMPLE_FIELDS:
        assert not np.isnan(samples[name]).any(), name
    np.testing.assert_allclose(samples['V_g'], np.hypot(samples['xdot'], samples['ydot']))


def test_dask_gives_the_same_bag_as_this_process(tiny: SweepConfig, reference: Path,
                                                 tmp_path: Path) -> None:
    with dask_client(workers=2) as client:
        outcome = run_sweep(tiny, tmp_path, client=client, progress=False)
    assert outcome.bag is not None and len(outcome.flown) == len(plan_chunks(tiny)) > 4
    _assert_same_bag(reference, outcome.bag)


def test_an_interrupted_sweep_resumes_to_the_same_bag(tiny: SweepConfig, reference: Path,
                                                      tmp_path: Path) -> None:
    first = run_sweep(tiny, tmp_path, max_chunks=3, progress=False)
    assert first.bag is None and len(first.flown) == 3
    left = missing_chunks(tmp_path, tiny, plan_chunks(tiny))
    assert len(left) == len(plan_chunks(tiny)) - 3
    second = run_sweep(tiny, tmp_path, progress=False)
    assert len(second.flown) == len(left) and second.bag is not None
    _assert_same_bag(reference, second.bag)
    chunk_path(tmp_path, tiny, plan_chunks(tiny)[5]).unlink()  # a chunk lost: flown again
    third = run_sweep(tiny, tmp_path, progress=False)
    assert third.flown == [plan_chunks(tiny)[5]]
    _assert_same_bag(reference, third.bag)


def test_other_chunk_sizes_and_limits_give_the_same_climbs(tiny: SweepConfig, reference: Path,
                                                           tmp_path: Path) -> None:
    coarse = dataclasses.replace(tiny, chunk_size=81)
    _assert_same_bag(reference, run_sweep(coarse, tmp_path / 'coarse', progress=False).bag)
    limited = run_sweep(tiny, tmp_path / 'limited', limit=50, progress=False)
    part = read_sweep(limited.bag).climbs
    full = read_sweep(reference).climbs
    assert len(part['climb_id']) == 4 * 50
    rows = np.searchsorted(full['climb_id'], part['climb_id'])
    np.testing.assert_array_equal(part['delta_E_J'], full['delta_E_J'][rows])
    assert read_sweep(limited.bag).meta['limit'] == 50


def test_a_directory_of_another_config_is_refused(tiny: SweepConfig, tmp_path: Path) -> None:
    run_sweep(tiny, tmp_path, max_chunks=1, progress=False)
    other = dataclasses.replace(tiny, sample_seed=6)
    with pytest.raises(SweepError, match=r'holds chunks of another sweep config'):
        run_sweep(other, tmp_path, progress=False)


def test_a_grid_sample_is_seeded_spread_and_the_same_in_every_group(tiny: SweepConfig) -> None:
    chunks = plan_chunks(tiny, sample=GridSample(50, seed=3))
    assert [(c.group, len(c)) for c in chunks] == [(g, n) for g in range(4) for n in (40, 10)]
    combos = [np.concatenate([c.indices() for c in chunks if c.group == g]) for g in range(4)]
    assert all(np.array_equal(combos[0], other) for other in combos[1:])
    assert len(set(combos[0].tolist())) == 50 and np.all(np.diff(combos[0]) > 0)
    assert combos[0].max() >= 60  # a spread of the 81 combinations, not the first 50
    np.testing.assert_array_equal(climb_ids(tiny, chunks[2]), 81 + chunks[2].indices())
    assert plan_chunks(tiny, sample=GridSample(50, seed=3)) == chunks  # the seed fixes it
    assert plan_chunks(tiny, sample=GridSample(50, seed=4)) != chunks
    assert len({c.name(tiny) for c in chunks}) == len(chunks)
    assert chunks[0].name(tiny) == 'BBA-edot-sample-0000000-0000040'
    with pytest.raises(ValueError, match='either a limit or a grid sample'):
        plan_chunks(tiny, 20, GridSample(50))


def test_a_sampled_climb_is_the_climb_of_the_full_sweep(tiny: SweepConfig, reference: Path,
                                                       tmp_path: Path) -> None:
    """Every climb field and every data point of a sample's climbs are those the full sweep
    gives the same ids; its counts are those of the full sweep's climbs of those ids."""
    sample = GridSample(30, seed=7)
    outcome = run_sweep(tiny, tmp_path, sample=sample, progress=False)
    part, full = read_sweep(outcome.bag), read_sweep(reference)
    ids = np.concatenate([g * 81 + sample.combos(81) for g in range(4)])
    np.testing.assert_array_equal(part.climbs['climb_id'], ids)
    rows = np.searchsorted(full.climbs['climb_id'], ids)
    for name in CLIMB_FIELDS:
        np.testing.assert_array_equal(part.climbs[name], full.climbs[name][rows], err_msg=name)
    mine = np.isin(full.samples['climb_id'], ids)
    assert mine.sum() > 0
    for name in SAMPLE_FIELDS:
        np.testing.assert_array_equal(part.samples[name], full.samples[name][mine],
                                      err_msg=name)
    total = part.meta['counts']['total']
    assert total['simulated'] == 120
    assert total['sampled'] == len(set(full.samples['climb_id'][mine].tolist()))
    assert total['net_gain'] == int((full.climbs['delta_E_J'][rows] > 0).sum())
    assert part.meta['sample'] == {'climbs': 30, 'seed': 7}
    assert part.meta['flown'].startswith('a sample of 30 of the 81 combinations')


def test_a_sampled_sweep_resumes_and_its_directory_takes_no_other(tiny: SweepConfig,
                                                                  tmp_path: Path) -> None:
    sample = GridSample(50, seed=1)
    first = run_sweep(tiny, tmp_path, sample=sample, max_chunks=3, progress=False)
    assert first.bag is None and len(first.flown) == 3
    second = run_sweep(tiny, tmp_path, sample=sample, progress=False)
    assert len(second.flown) == 5 and second.bag is not None
    _assert_same_bag(run_sweep(tiny, tmp_path / 'once', sample=sample, progress=False).bag,
                     second.bag)
    for other, flown in ((GridSample(50, seed=2), 'a sample of 50 climbs per species-objective '
                          '(seed 2)'), (None, 'the grid in order (a whole or --limit sweep)')):
        with pytest.raises(SweepError, match=re.escape(
                'holds chunks of a sample of 50 climbs per species-objective (seed 1), not of '
                f'{flown}; choose another --out')):
            run_sweep(tiny, tmp_path, sample=other, progress=False)
    run_sweep(tiny, tmp_path / 'whole', max_chunks=1, progress=False)
    with pytest.raises(SweepError, match='holds chunks of the grid in order'):
        run_sweep(tiny, tmp_path / 'whole', sample=sample, progress=False)


def test_the_command_flies_a_sample_and_says_so(tmp_path: Path) -> None:
    config = tmp_path / 'tiny.yaml'
    config.write_text(yaml.safe_dump(TINY))
    out = tmp_path / 'out'
    done = _cli(str(config), '--out', str(out), '--no-dask', '--sample', '30',
                '--sample-seed', '2', '--feedback-sample', '5')
    assert done.returncode == 0, done.stderr
    named = 'a sample of 30 of the 81 combinations per species-objective (uniform without ' \
            'replacement, seed 2'
    assert f'120 climbs, {named}' in done.stdout
    assert f'these counts are of {named}' in done.stdout
    assert 'this sample alone ("about": times 2.7, its estimate over the whole grid)' in \
        done.stdout and 'over the grid (' in done.stdout
    assert 'what the feedback adds: 5 random climbs of those flown' in done.stdout
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['sample'] == {'climbs': 30, 'seed': 2} and summary['limit'] is None
    assert summary['counts']['total']['simulated'] == 120
    again = _cli(str(config), '--out', str(out), '--no-dask', '--sample', '30')
    assert again.returncode == 2 and len(again.stderr.strip().splitlines()) == 1
    assert 'holds chunks of a sample of 30 climbs per species-objective (seed 2), not of a ' \
           'sample of 30 climbs per species-objective (seed 0)' in again.stderr
    other = tmp_path / 'other.yaml'
    other.write_text(yaml.safe_dump(TINY | {'name': 'other', 'species': ['WAN_a']}))
    both = _cli(str(other), '--out', str(tmp_path / 'other'), '--no-dask', '--limit', '20',
                '--feedback-sample', '0', '--with-sweep', str(out))
    assert both.returncode == 0, both.stderr
    assert ('both sweeps together (other [first 20 per species-objective] + tiny [sample of '
            '30 per species-objective, seed 2])') in both.stdout
    for args, message in ((('--sample', '30', '--limit', '20'), 'not allowed with argument'),
                          (('--sample-seed', '3'), '--sample-seed applies to --sample only')):
        refused = _cli(str(config), '--out', str(tmp_path / 'x'), '--no-dask', *args)
        assert refused.returncode == 2 and message in refused.stderr, refused.stderr
        assert len(refused.stderr.strip().splitlines()) == 1


def test_a_sample_of_the_whole_grid_says_it_flies_the_whole_grid(tmp_path: Path) -> None:
    """--sample above the grid's 81 combinations (TINY's 3 x 3 x 3 x 3, counted here) flies and
    counts the whole grid, and says so; the kernel's load (a first run compiles it for tens of
    seconds) is named before the first chunk flies."""
    config = tmp_path / 'tiny.yaml'
    config.write_text(yaml.safe_dump(TINY))
    done = _cli(str(config), '--out', str(tmp_path / 'out'), '--no-dask', '--sample',
                '999999999', '--feedback-sample', '0')
    assert done.returncode == 0, done.stderr
    assert ("--sample 999,999,999 is at least the grid's 81 combinations per "
            'species-objective: flying the whole grid') in done.stdout
    assert 'a sample of' not in done.stdout and 'this sweep alone' in done.stdout
    assert '324 climbs in ' in done.stdout  # 81 x 2 species x 2 objectives
    lines = done.stderr.splitlines()
    loading = next(i for i, line in enumerate(lines) if 'loading the vector kernel' in line)
    assert 'numba compiles it on the first run after a clone' in lines[loading]
    assert re.fullmatch(r'soaring sweep: the vector kernel is ready \(\d+\.\d s\)',
                        lines[loading + 1]), lines
    assert loading == 0, lines  # before any chunk's progress


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, '-m', 'soaring_sim.sweep.command', *args],
                          capture_output=True, text=True, timeout=120)


def test_the_command_sweeps_and_prints_counts(tmp_path: Path) -> None:
    config = tmp_path / 'tiny.yaml'
    config.write_text(yaml.safe_dump(TINY))
    done = _cli(str(config), '--out', str(tmp_path / 'out'), '--no-dask', '--limit', '20')
    assert done.returncode == 0, done.stderr
    assert '81 combinations per species-objective' in done.stdout
    assert '10,691 net-energy-gaining DS maneuvers' in done.stdout and 'sampled' in done.stdout
    assert 'every reading' in done.stdout and '* complete/draw_then_filter' in done.stdout
    summary = json.loads((tmp_path / 'out' / 'summary.json').read_text())
    assert summary['counts']['total']['simulated'] == 80
    assert 'what the feedback adds: 20 random climbs of those flown' in done.stdout
    assert 'the first 20 of the 81 combinations per species-objective in grid order' in \
        done.stdout and 'this part of the grid alone (not scaled)' in done.stdout
    assert [s['sample']['climbs'] for s in summary['feedback_sample']] == [20] * 4
    assert SWEEP_KEY in (tmp_path / 'out' / 'bag' / 'metadata.yaml').read_text()
    other = tmp_path / 'other.yaml'
    other.write_text(yaml.safe_dump(TINY | {'name': 'other', 'species': ['WAN_a']}))
    both = _cli(str(other), '--out', str(tmp_path / 'other'), '--no-dask', '--limit', '20',
                '--with-sweep', str(tmp_path / 'out'))
    assert both.returncode == 0, both.stderr
    assert ('both sweeps together (other [first 20 per species-objective] + tiny [first 20 '
            'per species-objective])') in both.stdout
    refused = _cli(str(other), '--out', str(tmp_path / 'other'), '--no-dask', '--limit', '20',
                   '--with-sweep', str(tmp_path / 'absent'))
    assert refused.returncode == 2 and 'no ' in refused.stderr and 'summary.json' in \
        refused.stderr


@pytest.mark.parametrize(('content', 'match'), [
    (None, 'no such config file'),
    ('species: [BBA\n', 'bad YAML'),
    (yaml.safe_dump(TINY | {'species': ['DODO']}), "unknown species 'DODO'"),
    (yaml.safe_dump(TINY | {'axes': {'CL0': {'min': 1, 'max': 0.5, 'step': 0.25}}}),
     'axis CL0 is empty'),
    (yaml.safe_dump(TINY | {'axes': {'CL0': {'min': 0.5, 'max': 1, 'step': -0.25}}}),
     'step must be > 0'),
])
def test_the_command_refuses_bad_input_in_one_line(tmp_path: Path, content: str | None,
                                                   match: str) -> None:
    config = tmp_path / 'config.yaml'
    if content is not None:
        config.write_text(content)
    done = _cli(str(config), '--out', str(tmp_path / 'out'), '--no-dask')
    assert done.returncode == 2
    assert match in done.stderr and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert 'Traceback' not in done.stderr


def test_ctrl_c_stops_the_cluster_and_keeps_the_finished_chunks(tmp_path: Path) -> None:
    out = tmp_path / 'out'
    proc = subprocess.Popen(
        [sys.executable, '-m', 'soaring_sim.sweep.command', str(CONFIGS / 'richardson.yaml'),
         '--out', str(out), '--limit', '16000', '--workers', '2'],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while not list((out / 'chunks').glob('*.npz')) and time.monotonic() < deadline:
            time.sleep(0.1)
        os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole group
        _, stderr = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, stderr
    assert 'interrupted' in stderr and 'Traceback' not in stderr
    *before, last = stderr.strip().splitlines()  # the kernel's load, then the one reason
    assert last.startswith('soaring sweep: interrupted; ') and len(before) == 2, stderr
    kept = list((out / 'chunks').glob('*.npz'))
    assert 1 <= len(kept) < 8 and not (out / 'bag').exists()
    deadline = time.monotonic() + 15  # no worker outlives the command (once reaped)
    while _group_alive(proc.pid) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not _group_alive(proc.pid)


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def test_the_help_says_what_a_worker_is_and_its_examples_are_command_lines() -> None:
    """docs/dataset.md: the vector engine's local workers are threads of the sweep's process;
    each example of the help is a whole command line (with ``soaring``) that its parser takes."""
    from soaring_sim.sweep.command import build_parser

    parser = build_parser()
    text = ' '.join(parser.format_help().split())
    assert 'threads of this process on the vector engine' in text
    examples = parser.epilog.split('examples:\n', 1)[1].split('\n\n', 1)[0].splitlines()
    assert examples and all(line.startswith('  soaring sweep ') for line in examples)
    for line in examples:
        parser.parse_args(line.split()[2:])

"""``soaring soar`` through the graph: the same cycles as in process, every step on every loop
topic of the bag, the same rows from ``run_table --cycles``, a replay that regenerates both
command streams, and a flight cut by Ctrl-C that keeps its cycles. The flight is the cycle ESC's
(seeking from its first whole cycle), so the guidance node's seeker is in every check."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import claimed_domain
from graph_helpers import finish, kill_session, wait_for_steps
from soaring_sim.bags.run_bag import read_run
from soaring_sim.soar.outputs import read_cycles_csv

pytestmark = pytest.mark.graph

SOAR = [sys.executable, '-m', 'soaring_sim.soar.command']
SHORT = ['--controller', 'cycle-esc', '--set', 't_max_s=24', '--set', 'dt_s=0.005',
         '--set', 'cycle_esc_hold_cycles=0', '--no-contributions']
LOOP_TOPICS = ('/clock', '/bird/state', '/bird/odom', '/sensor/measurement', '/esc/command',
               '/guidance/command')


@pytest.fixture(scope='module')
def flown(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """One short flight through the graph and the same flight in process."""
    root = tmp_path_factory.mktemp('soar')
    with claimed_domain():
        for name, extra in (('graph', []), ('in_process', ['--in-process'])):
            result = subprocess.run([*SOAR, *SHORT, *extra, '--out', str(root / name)],
                                    capture_output=True, text=True, timeout=240)
            assert result.returncode == 0, result.stderr
    return {'graph': root / 'graph', 'in_process': root / 'in_process'}


def test_the_graph_flies_the_in_process_flights_cycles_byte_for_byte(flown) -> None:
    graph = (flown['graph'] / 'cycles.csv').read_bytes()
    assert graph == (flown['in_process'] / 'cycles.csv').read_bytes()
    rows = read_cycles_csv(flown['graph'] / 'cycles.csv')
    assert len([r for r in rows if r['complete']]) >= 4  # 24 s: the start and three cycles
    summary = json.loads((flown['graph'] / 'summary.json').read_text())
    assert summary['end_reason'] == 'time_limit' and summary['t_f_s'] == 24.0
    assert summary['steps'] == 4800 and summary['mode'] == 'lockstep graph'
    assert summary['wall_s'] > 0 and summary['rtf'] == pytest.approx(24.0 / summary['wall_s'])


def test_the_bag_holds_every_step_on_every_loop_topic(flown) -> None:
    record = read_run(flown['graph'] / 'bag')
    for topic in LOOP_TOPICS:
        assert record.counts[topic] == 4801, topic  # the start and 4800 steps
    assert {r['role'] for r in record.reports} == {'vehicle', 'sensor', 'esc', 'guidance'}
    # the seeker's held C_L: the start's over cycles 0-2, then stepped at each new cycle
    held = record.streams['/guidance/command'].position_of('C_L')
    assert held[0] == 1.3 + 0.04 * 0.0 and len(set(held.tolist())) >= 3


def test_run_table_gives_a_row_per_cycle_from_the_bag(flown) -> None:
    result = subprocess.run([sys.executable, '-m', 'bio_compare.run_table', '--cycles',
                             '--format', 'csv', str(flown['graph'] / 'bag')],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.strip().splitlines()
    expected = read_cycles_csv(flown['graph'] / 'cycles.csv')
    assert len(lines) == 1 + len(expected)
    header = lines[0].split(',')
    for line, row in zip(lines[1:], expected, strict=True):
        values = dict(zip(header, line.split(','), strict=True))
        assert int(values['cycle']) == row['cycle']
        assert float(values['E_start_J']) == pytest.approx(row['E_start_J'], rel=1e-5)
        assert float(values['delta_E_J']) == pytest.approx(row['delta_E_J'], rel=1e-5,
                                                           abs=1e-3)


def test_esc_loop_replays_a_flight_of_cycles_identically(flown, tmp_path: Path) -> None:
    with claimed_domain():
        result = subprocess.run([sys.executable, '-m', 'soaring_sim.bags.command', 'esc-loop',
                                 str(flown['graph'] / 'bag'), '--out', str(tmp_path / 'loop'),
                                 '--rate', '4'], capture_output=True, text=True, timeout=240)
    assert result.returncode == 0, result.stdout + result.stderr
    assert 'commands identical' in result.stdout
    assert '/esc/command 4801 replayed' in result.stdout
    assert '/guidance/command 4801 replayed' in result.stdout


def test_ctrl_c_mid_flight_keeps_a_bag_with_the_cycles_flown_so_far(tmp_path: Path) -> None:
    out = tmp_path / 'cut'
    with claimed_domain():
        proc = subprocess.Popen([*SOAR, '--set', 'dt_s=0.005', '--no-contributions',
                                 '--out', str(out)], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, start_new_session=True)
        try:
            wait_for_steps(out, timeout_s=60)
            log = out / 'logs' / 'dynamics.log'
            deadline = time.monotonic() + 90
            while time.monotonic() < deadline:  # fly until the vehicle has said 15 s
                progress = [json.loads(line.split(' ', 2)[2]) for line in
                            log.read_text().splitlines() if line.startswith('dynamics: progress')]
                if progress and progress[-1]['t_s'] > 15.0:
                    break
                time.sleep(0.5)
            os.killpg(proc.pid, signal.SIGINT)
            code, _, stderr, _ = finish(proc, timeout_s=60)
        finally:
            kill_session(proc)
    assert code == 130, stderr
    assert 'interrupted; bag kept' in stderr and 'cycles complete' in stderr
    rows = read_cycles_csv(out / 'cycles.csv')
    assert len([r for r in rows if r['complete']]) >= 2
    summary = json.loads((out / 'summary.json').read_text())
    assert summary['interrupted'] is True and summary['end_reason'] == 'interrupted'
    assert 15.0 < summary['t_f_s'] < 600.0

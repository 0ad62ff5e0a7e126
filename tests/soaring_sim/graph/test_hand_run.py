"""docs/nodes.md's "Running a node by hand" recipe, followed as a user types it: four node
processes started one by one, every one with non-default parameters. The bag must say what they
flew (learned from the nodes' own reports), run_table must list it so, and esc-loop must find
the replayed ESC identical: the sensor is noisy, so the replay must feed the ESC the very
measurements it saw, and esc-loop runs faster than real time (--rate 4)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from bio_compare.run_table import run_row
from soaring_sim.bags.esc_loop import compare_commands
from soaring_sim.bags.run_bag import read_custom_run, read_run

pytestmark = pytest.mark.graph
BIN = Path(sys.executable).parent
"""The venv's console scripts: the names docs/nodes.md types."""
RECIPE = {
    'recorder_node': ['-p', 'bag_path:={bag}'],
    'sensor_node': ['-p', 'objective:=wdot', '-p', 'noise_sigma:=0.05', '-p', 'seed:=4'],
    'esc_node': ['-p', 'omega_radps:=20.0', '-p', 'a1:=1.0', '-p', 'a2:=0.1'],
    'dynamics_node': ['-p', 'species:=BBA', '-p', 'phi_deg:=20.0', '-p', 'dt_s:=0.005',
                      '-p', 'required_state_subscribers:=2'],
}
"""docs/nodes.md's recipe (its values), plus a coarser step so the test stays short."""


def _run_recipe(bag: Path, timeout_s: float = 120.0) -> dict[str, str]:
    procs = {}
    for name, params in RECIPE.items():
        args = [a.format(bag=bag) for a in params]
        procs[name] = subprocess.Popen([str(BIN / name), '--ros-args', *args],
                                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                       text=True)
    logs = {}
    try:
        for name in reversed(list(procs)):  # the vehicle ends the run; the others follow it
            out, _ = procs[name].communicate(timeout=timeout_s)
            logs[name] = out
            assert procs[name].returncode == 0, f'{name} exited {procs[name].returncode}:\n{out}'
    finally:
        for proc in procs.values():
            if proc.poll() is None:
                proc.kill()
    return logs


def test_the_hand_run_bag_records_what_each_node_flew(tmp_path: Path, ros_domain: int) -> None:
    bag = tmp_path / 'mybag'
    _run_recipe(bag)
    run = read_custom_run(bag)
    assert (run['species'], run['phi_deg'], run['dt_s']) == ('BBA', 20.0, 0.005)
    assert (run['objective'], run['noise_sigma'], run['seed']) == ('wdot', 0.05, 4)
    assert run['esc_gains'] == {'omega_radps': 20.0, 'a1': 1.0, 'a2': 0.1,
                                'dither_phase_deg': 0.0}
    assert run['settings_unknown'] == [] and run['settings_conflicts'] == []
    assert set(run['settings_reported_by'].values()) == {'vehicle', 'sensor', 'esc'}
    assert run['m_kg'] == 3.79  # BBA's mass, supplement Table 1, typed here
    record = read_run(bag)
    assert len(record.reports) == 3 and record.end_reason == 'climb_end'
    row = run_row(bag)
    assert (row['species'], row['objective'], row['phi_deg']) == ('BBA', 'wdot', 20.0)
    assert (row['end_reason'], row['interrupted']) == ('climb_end', False)
    out = tmp_path / 'loop'
    loop = subprocess.run([sys.executable, '-m', 'soaring_sim.bags.command', 'esc-loop',
                           str(bag), '--out', str(out), '--rate', '4'],
                          capture_output=True, text=True, timeout=180)
    assert loop.returncode == 0, loop.stdout + loop.stderr
    assert 'commands identical' in loop.stdout
    (esc,) = compare_commands(bag, out / 'bag').streams  # a climb: the ESC's stream only
    assert esc.topic == '/esc/command'
    assert esc.matched == esc.original_count > 100
    assert esc.max_abs_difference <= 1e-12
    replayed = read_run(out / 'bag')
    # only the replayed measurements, the new commands and the ESC's settings report crossed
    # the graph (the player makes no report)
    assert {t for t, n in replayed.counts.items() if n} == {'/sensor/measurement',
                                                           '/esc/command', '/run/settings'}
    assert [r['role'] for r in replayed.reports] == ['esc']


def test_a_bag_without_reports_says_its_settings_are_unknown(tmp_path: Path) -> None:
    """A graph that makes no settings reports (a foreign one): the tools say "unknown", and
    esc-loop refuses to guess the gains."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    from bag_factory import write_run_bag
    from soaring_sim.core.config import ClimbConfig

    write_run_bag(tmp_path / 'bag', ClimbConfig(species='GHA'), reports=False, end=False)
    row = run_row(tmp_path / 'bag')
    assert (row['species'], row['objective'], row['end_reason']) == ('unknown',) * 3
    assert row['interrupted'] == 'unknown'
    loop = subprocess.run([sys.executable, '-m', 'soaring_sim.bags.command', 'esc-loop',
                           str(tmp_path / 'bag'), '--out', str(tmp_path / 'loop')],
                          capture_output=True, text=True, timeout=60)
    assert loop.returncode == 2
    lines = loop.stderr.strip().splitlines()
    assert len(lines) == 1 and 'settings unknown' in lines[0] and 'gains' in lines[0], lines
    json.dumps(row)  # a row is plain data

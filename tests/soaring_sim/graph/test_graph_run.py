"""The lockstep graph end to end: four processes over DDS, recorded, against the in-process loop."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader

from conftest import claimed_domain
from graph_helpers import finish, kill_session, start_graph, wait_for_steps
from soaring_sim.bags.run_bag import RUN_KEY, read_run
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES
from soaring_sim.core.model import STATE_NAMES
from soaring_sim.vehicles import fly_climb

pytestmark = pytest.mark.graph
TOPICS = ('/clock', '/bird/state', '/bird/odom', '/sensor/measurement', '/esc/command')
SUMMARY_KEYS = ('species', 'objective', 'phi_deg', 't_f_s', 'delta_E_J', 'CL_min', 'CL_max',
                'n_max', 'steps', 'wall_s', 'rtf')
RUN_KEYS = ('species', 'm_kg', 'S_m2', 'AR', 'VW_ref', 'z_ref', 'h0', 'dt_s', 'objective',
            'phi_deg', 'esc_gains', 'seed', 'code_version')


@pytest.fixture(scope='module')
def graph_out(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """One noise-free default climb flown by the graph command, in a domain of its own."""
    out = tmp_path_factory.mktemp('graph') / 'run'
    with claimed_domain():
        result = subprocess.run([sys.executable, '-m', 'soaring_sim.graph.command',
                                 '--out', str(out), '--set', 'noise_sigma=0'],
                                capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    (out.parent / 'stderr.txt').write_text(result.stderr)
    yield out


def test_the_command_names_each_stage_on_stderr_as_it_starts(graph_out: Path) -> None:
    """stderr is a pipe here: one whole line per stage, in order (the launcher's progress)."""
    stderr = (graph_out.parent / 'stderr.txt').read_text()
    said = [line for line in stderr.splitlines() if line.startswith('graph: ')]
    assert '\r' not in stderr
    assert said[0] == f'graph: starting the recorder ({graph_out / "bag"}) ...', stderr
    assert said[1].startswith('graph: waiting for the sensor and the ESC'), stderr
    assert said[2].startswith('graph: flying WAN J_edot phi=10 deg (lockstep; 4 nodes'), stderr
    assert re.match(r'graph: flown \(climb_end, [\d.]+ s simulated in [\d.]+ s\)', said[3]), stderr
    assert said[3].endswith(('; closing the bag ...', ')')), stderr
    assert said[4:] == [f'graph: reading the bag ({graph_out / "bag"}) ...',
                        f'graph: writing {graph_out}/summary.json and climb.png ...'], stderr


def test_graph_matches_in_process_loop_to_round_off(graph_out: Path) -> None:
    record = read_run(graph_out / 'bag')
    reference = fly_climb(ClimbConfig(noise_sigma=0.0))
    state = record.streams['/bird/state']
    assert state.names[: len(STATE_NAMES)] == list(STATE_NAMES)
    assert state.names[len(STATE_NAMES):] == list(DERIVED_NAMES)
    assert len(state) == len(reference.t_s)
    np.testing.assert_array_equal(state.stamp_ns / 1e9, reference.t_s)
    graph_x = state.position[:, : len(STATE_NAMES)]
    scale = np.maximum(np.abs(reference.x), 1e-12)
    worst = float(np.max(np.abs(graph_x - reference.x) / scale))
    assert worst < 1e-9, f'largest relative state difference {worst:.3e}'
    measurement = record.streams['/sensor/measurement']
    command = record.streams['/esc/command']
    np.testing.assert_allclose(measurement.position[:, 0], reference.J, rtol=1e-12, atol=0)
    np.testing.assert_allclose(command.velocity[:, 0], reference.u_CL_per_s, rtol=1e-12, atol=0)
    assert measurement.names == ['J_edot'] and command.names == ['C_L']


def test_every_message_of_every_topic_is_in_the_bag(graph_out: Path) -> None:
    record = read_run(graph_out / 'bag')
    summary = json.loads((graph_out / 'summary.json').read_text())
    assert {topic: record.counts[topic] for topic in TOPICS} == {
        topic: summary['steps'] + 1 for topic in TOPICS}


def test_bag_metadata_is_rosbag2_v9_mcap_with_run_settings(graph_out: Path) -> None:
    info = yaml.safe_load((graph_out / 'bag' / 'metadata.yaml').read_text())
    info = info['rosbag2_bagfile_information']
    assert info['version'] == 9
    assert info['storage_identifier'] == 'mcap'
    run = json.loads(info['custom_data'][RUN_KEY])
    assert set(RUN_KEYS) <= set(run)
    assert (run['species'], run['m_kg'], run['S_m2'], run['AR']) == ('WAN', 8.73, 0.611, 15.0)
    assert set(run['esc_gains']) == {'omega_radps', 'a1', 'a2', 'dither_phase_deg'}
    assert run['settings_unknown'] == [] and len(run['settings_reported_by']) == 3
    qos = {t['topic_metadata']['name']: t['topic_metadata']['offered_qos_profiles']
           for t in info['topics_with_message_count']}
    assert all(profiles for profiles in qos.values())


def test_bag_reads_back_with_the_mcap_reader(graph_out: Path) -> None:
    (mcap_file,) = (graph_out / 'bag').glob('*.mcap')
    counts: Counter[str] = Counter()
    with mcap_file.open('rb') as stream:
        reader = make_reader(stream)
        for schema, channel, message in reader.iter_messages():
            counts[channel.topic] += 1
            assert channel.message_encoding == 'cdr'
            assert schema is not None and schema.encoding == 'ros2msg'
            assert message.log_time == message.publish_time
    summary = json.loads((graph_out / 'summary.json').read_text())
    # every state's five messages, the three nodes' settings reports and the vehicle's end
    assert dict(counts) == {topic: summary['steps'] + 1 for topic in TOPICS} | {
        '/run/settings': 3, '/run/end': 1}


def test_outputs_hold_summary_and_figure(graph_out: Path) -> None:
    summary = json.loads((graph_out / 'summary.json').read_text())
    assert set(SUMMARY_KEYS) <= set(summary)
    reference = fly_climb(ClimbConfig(noise_sigma=0.0))
    energy = reference.column('E')
    assert summary['delta_E_J'] == pytest.approx(energy[-1] - energy[0], rel=1e-12)
    assert summary['steps'] == len(reference.t_s) - 1
    assert summary['end_reason'] == reference.end_reason
    assert summary['rtf'] == pytest.approx(summary['t_f_s'] / summary['wall_s'])
    png = (graph_out / 'climb.png').read_bytes()
    assert png[:8] == b'\x89PNG\r\n\x1a\n' and len(png) > 20_000


def test_lockstep_loop_nodes_share_one_cpu_and_the_recorder_has_the_rest(
        graph_out: Path, tmp_path: Path, ros_domain: int) -> None:
    """The affinity each node process has, read back from the OS while the graph runs: the
    dynamics, sensor and ESC on one and the same CPU, the recorder on all the other CPUs this
    process may use (with a single CPU nothing is pinned); the summary says the same."""
    available = frozenset(os.sched_getaffinity(0))
    out = tmp_path / 'run'
    proc = start_graph(out, 'dt_s=0.0002', 't_max_s=30.0')
    try:
        pids = wait_for_steps(out)
        affinity = {name: frozenset(os.sched_getaffinity(pid)) for name, pid in pids.items()}
        os.killpg(proc.pid, signal.SIGINT)
        finish(proc, timeout_s=10)
    finally:
        kill_session(proc)
    assert set(affinity) == {'dynamics', 'wind_sensor', 'esc_controller', 'recorder'}
    loop = {affinity[name] for name in ('dynamics', 'wind_sensor', 'esc_controller')}
    summary = json.loads((graph_out / 'summary.json').read_text())
    if len(available) < 2:
        assert loop == {available} and affinity['recorder'] == available
        assert summary['cpus'] == 'not pinned'
        return
    (loop_cpus,) = loop
    assert len(loop_cpus) == 1
    assert affinity['recorder'] == available - loop_cpus
    (cpu,) = loop_cpus
    assert summary['cpus'] == (f'loop nodes on CPU {cpu}, recorder on CPU '
                               f'{",".join(map(str, sorted(affinity["recorder"])))}')

"""The JSBSim glider in the ROS 2 graph: deterministic, equal to the in-process loop of the same
vehicle, sensor and ESC, and refused in one line when it cannot fly."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import claimed_domain
from soaring_sim.bags.run_bag import read_run
from soaring_sim.core.config import config_from_mapping
from soaring_sim.jsbsim.climb_setup import climb_setup
from soaring_sim.vehicles import fly_climb

pytestmark = pytest.mark.graph
GRAPH = [sys.executable, '-m', 'soaring_sim.graph.command']
VEHICLE = 'jsbsim:minisgs'
DOCUMENTED_BAD_INPUT = 2
"""docs/commands.md's exit code for refused input (typed here, not taken from the code)."""
STREAMS = ('/bird/state', '/sensor/measurement', '/esc/command', '/bird/inner_loop')


def _fly(out: Path, *settings: str) -> subprocess.CompletedProcess[str]:
    argv = [*GRAPH, '--vehicle', VEHICLE, '--out', str(out)]
    for item in settings:
        argv += ['--set', item]
    with claimed_domain():
        return subprocess.run(argv, capture_output=True, text=True, timeout=180)


@pytest.fixture(scope='module')
def two_runs(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    runs = []
    for name in ('first', 'second'):
        out = tmp_path_factory.mktemp('jsbsim') / name
        result = _fly(out)
        assert result.returncode == 0, result.stderr
        runs.append(out)
    return runs[0], runs[1]


def test_two_graph_runs_record_the_same_bag_contents(two_runs: tuple[Path, Path]) -> None:
    first, second = (read_run(run / 'bag') for run in two_runs)
    for topic in STREAMS:
        a, b = first.streams[topic], second.streams[topic]
        assert len(a) > 500
        np.testing.assert_array_equal(a.stamp_ns, b.stamp_ns)
        np.testing.assert_array_equal(a.position, b.position)
        np.testing.assert_array_equal(a.velocity, b.velocity)
    assert first.counts == second.counts


def test_the_graph_equals_the_in_process_loop_of_the_same_vehicle(
        two_runs: tuple[Path, Path]) -> None:
    record = read_run(two_runs[0] / 'bag')
    reference = fly_climb(config_from_mapping(climb_setup(VEHICLE)))
    state = record.streams['/bird/state']
    assert len(state) == len(reference.t_s)
    np.testing.assert_array_equal(state.stamp_ns / 1e9, reference.t_s)
    rows = np.hstack([reference.x, reference.derived])
    scale = np.maximum(np.abs(rows), 1e-12)
    assert float(np.max(np.abs(state.position - rows) / scale)) < 1e-9
    command = record.streams['/esc/command'].velocity[:, 0]
    assert float(np.max(np.abs(command - reference.u_CL_per_s))) < 1e-9
    inner = record.streams['/bird/inner_loop']
    assert inner.names == list(reference.inner_loop)
    np.testing.assert_allclose(inner.position, np.array(list(reference.inner_loop.values())).T,
                               rtol=1e-9, atol=1e-12)


def test_an_aircraft_flown_into_the_ground_ends_ground_strike_with_its_bag(
        tmp_path: Path) -> None:
    result = _fly(tmp_path / 'dive', 'gamma0_deg=-30', 'z0_m=1.0', 'CL0=0.1')
    assert result.returncode == 0, result.stderr
    assert 'ground_strike' in result.stdout
    heights = read_run(tmp_path / 'dive' / 'bag').streams['/bird/state'].columns()['z']
    assert len(heights) >= 2 and heights[-1] <= 0.03 + 1e-9  # at or below h0 (0.03 m)


@pytest.mark.parametrize(('argv', 'reason'), [
    (['--vehicle', 'jsbsim:nope'], "invalid choice: 'jsbsim:nope'"),
    (['--set', 'vehicle=jsbsim:nope'], "unknown vehicle 'jsbsim:nope'"),
])
def test_a_bad_aircraft_is_refused_in_one_line(tmp_path: Path, argv: list[str],
                                               reason: str) -> None:
    result = subprocess.run([*GRAPH, '--out', str(tmp_path / 'never'), *argv],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == DOCUMENTED_BAD_INPUT
    assert len(result.stderr.strip().splitlines()) == 1 and reason in result.stderr
    assert not (tmp_path / 'never').exists()


@pytest.mark.parametrize(('argv', 'species', 'vehicle', 'flies'), [
    (['--vehicle', 'jsbsim:minisgs', '--species', 'BBA'], 'BBA', 'jsbsim:minisgs', 'minisgs'),
    (['--vehicle', 'jsbsim:WAN', '--species', 'BBA'], 'BBA', 'jsbsim:WAN', 'WAN'),
    (['--vehicle', 'jsbsim:WAN', '--set', 'species=GHA'], 'GHA', 'jsbsim:WAN', 'WAN'),
    (['--species', 'GHA', '--set', 'vehicle=jsbsim:minisgs'], 'GHA', 'jsbsim:minisgs',
     'minisgs'),
])
def test_a_species_that_contradicts_the_aircraft_is_refused(
        tmp_path: Path, argv: list[str], species: str, vehicle: str, flies: str) -> None:
    """A JSBSim vehicle is its own airframe: another species beside it would be printed and
    recorded while the aircraft flies, so the pair is refused in one line, before any node."""
    result = subprocess.run([*GRAPH, '--out', str(tmp_path / 'never'), *argv],
                            capture_output=True, text=True, timeout=60)
    assert (result.returncode, result.stderr) == (
        DOCUMENTED_BAD_INPUT,
        f'soaring demo: species {species} contradicts vehicle {vehicle}, which flies its own '
        f'airframe ({flies}): leave species out or give species={flies}\n')
    assert not (tmp_path / 'never').exists()


@pytest.mark.parametrize('species', ['WAN', 'WAN_a', 'WAN(a)'])
def test_a_species_naming_the_aircraft_is_taken(species: str) -> None:
    from soaring_sim.core.config import config_from_mapping
    from soaring_sim.graph.command import build_parser, settings_from_args
    from soaring_sim.vehicles import check_vehicle

    args = build_parser().parse_args(['--vehicle', 'jsbsim:WAN', '--species', species])
    check_vehicle(config_from_mapping(settings_from_args(args)))


def test_the_node_refuses_a_species_beside_another_aircraft() -> None:
    with claimed_domain():
        node = subprocess.run([sys.executable, '-m', 'soaring_sim.nodes.dynamics_node',
                               '--ros-args', '-p', 'vehicle:=jsbsim:minisgs', '-p',
                               'species:=BBA'], capture_output=True, text=True, timeout=60)
    assert node.returncode == DOCUMENTED_BAD_INPUT
    assert node.stderr.strip().splitlines()[-1] == (
        'dynamics: bad parameter: species BBA contradicts vehicle jsbsim:minisgs, which flies '
        'its own airframe (minisgs): leave species out or give species=minisgs')


def _without_jsbsim(tmp_path: Path) -> dict[str, str]:
    """An environment whose ``import jsbsim`` fails, as on a machine without the wheel."""
    shadow = tmp_path / 'shadow' / 'jsbsim'
    shadow.mkdir(parents=True)
    (shadow / '__init__.py').write_text("raise ImportError('no jsbsim here')\n")
    import os
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join([str(shadow.parent), env.get('PYTHONPATH', '')])
    return env


def test_a_missing_jsbsim_is_one_line_for_the_command_and_the_node(tmp_path: Path) -> None:
    env = _without_jsbsim(tmp_path)
    graph = subprocess.run([*GRAPH, '--vehicle', VEHICLE, '--out', str(tmp_path / 'never')],
                           capture_output=True, text=True, timeout=60, env=env)
    assert graph.returncode == DOCUMENTED_BAD_INPUT
    assert graph.stderr.strip() == ('soaring demo: JSBSim is not installed '
                                    '(pip install jsbsim==1.3.3)')
    with claimed_domain():
        node = subprocess.run([sys.executable, '-m', 'soaring_sim.nodes.dynamics_node',
                               '--ros-args', '-p', f'vehicle:={VEHICLE}'],
                              capture_output=True, text=True, timeout=60, env=env)
    assert node.returncode == DOCUMENTED_BAD_INPUT
    assert node.stderr.strip().splitlines()[-1] == (
        'dynamics: bad parameter: JSBSim is not installed (pip install jsbsim==1.3.3)')

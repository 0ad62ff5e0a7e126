"""The workspace as a user gets it: a real ``colcon build`` of src/, then the installed nodes.

One colcon build (isolated install layout) into a temporary directory per module; then each node
executable is looked up the way ``ros2 run`` does (ament index -> ``<prefix>/lib/<pkg>/<exe>``),
started from the install space alone (src/ is kept off its PYTHONPATH), and shown to start, to
stop on Ctrl-C, and to refuse a bad parameter with one line on stderr.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import pytest
from ament_index_python.packages import get_package_prefix, get_packages_with_prefixes

pytestmark = pytest.mark.graph

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / 'src'
COLCON = Path(sys.executable).parent / 'colcon'
PY_DIR = f'python{sys.version_info.major}.{sys.version_info.minor}'
BUILD_TIMEOUT_S = 180.0
STOP_TIMEOUT_S = 10.0
ALIVE_AFTER_S = 3.0
READY_TIMEOUT_S = 10.0

NODES = [
    ('soaring_sim', 'dynamics_node'),
    ('soaring_sim', 'recorder_node'),
    ('wind_sensor', 'sensor_node'),
    ('esc_controller', 'esc_node'),
    ('soaring_guidance', 'guidance_node'),
]
BAD_PARAMETERS = [
    ('soaring_sim', 'dynamics_node', 'species:=DODO', 'DODO'),
    ('esc_controller', 'esc_node', 'a1:=-1.0', 'a1'),
    ('soaring_guidance', 'guidance_node', 'shape:=spiral', 'shape'),
]


def _src_packages() -> set[str]:
    """Names (from package.xml) of the packages under src/."""
    names = set()
    for manifest in SRC.glob('*/package.xml'):
        name = ET.parse(manifest).getroot().findtext('name')
        assert name, f'{manifest} has no <name>'
        names.add(name.strip())
    return names


def _without_src(pythonpath: str) -> list[str]:
    """The entries of a PYTHONPATH that are not inside src/ (the installed code must be used)."""
    kept = []
    for entry in pythonpath.split(os.pathsep):
        if not entry:
            continue
        path = Path(entry) if Path(entry).is_absolute() else ROOT / entry
        if not path.resolve().is_relative_to(SRC.resolve()):
            kept.append(entry)
    return kept


def _run(cmd: list[str], *, timeout: float, **kwargs) -> subprocess.CompletedProcess[str]:
    """subprocess.run in a session of its own; the whole session is killed on timeout."""
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, **kwargs)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        _kill_session(proc)
        out, err = proc.communicate()
        pytest.fail(f'{cmd[0]} did not finish within {timeout:g} s\n'
                    f'stdout:\n{out[-3000:]}\nstderr:\n{err[-3000:]}')
    finally:
        _kill_session(proc)
    return subprocess.CompletedProcess(cmd, proc.returncode, out, err)


def _kill_session(proc: subprocess.Popen) -> None:
    """SIGKILL the session ``proc`` leads (it and anything it started), if any is left."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    try:
        proc.wait(timeout=5.0)
    except subprocess.TimeoutExpired:
        pass


@dataclass(frozen=True)
class Build:
    base: Path
    install: Path
    returncode: int
    stdout: str
    stderr: str
    repo_dirs_created: list[str]

    def prefix(self, package: str) -> Path:
        return self.install / package

    def site_packages(self, package: str) -> Path:
        return self.prefix(package) / 'lib' / PY_DIR / 'site-packages'

    def require_ok(self) -> None:
        if self.returncode != 0:
            pytest.fail(f'colcon build failed (exit {self.returncode}); see test_colcon_build')


@pytest.fixture(scope='module')
def build(tmp_path_factory: pytest.TempPathFactory) -> Build:
    """One ``colcon build`` of src/, run from (and logging into) a temporary directory."""
    assert COLCON.is_file(), f'colcon not found next to the test interpreter: {COLCON}'
    base = tmp_path_factory.mktemp('colcon')
    watched = ('build', 'install', 'log')
    existing = {name for name in watched if (ROOT / name).exists()}
    env = os.environ.copy()
    env['COLCON_LOG_PATH'] = str(base / 'log')
    env['COLCON_HOME'] = str(base / 'colcon_home')  # no user defaults.yaml
    env['PYTHONPATH'] = os.pathsep.join(_without_src(env.get('PYTHONPATH', '')))
    env.pop('AMENT_PREFIX_PATH', None)
    cmd = [str(COLCON), 'build', '--base-paths', str(SRC),
           '--build-base', str(base / 'build'), '--install-base', str(base / 'install')]
    result = _run(cmd, timeout=BUILD_TIMEOUT_S, cwd=base, env=env)
    created = sorted(name for name in watched
                     if name not in existing and (ROOT / name).exists())
    return Build(base, base / 'install', result.returncode, result.stdout, result.stderr,
                 created)


def _ament_prefix_path(build: Build) -> str:
    """AMENT_PREFIX_PATH of the sourced install space (isolated layout: one prefix a package),
    in front of whatever underlay is already set."""
    prefixes = [str(build.prefix(name)) for name in sorted(_src_packages())]
    underlay = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    return os.pathsep.join(prefixes + underlay)


def _ros2_run_path(build: Build, package: str, executable: str,
                   monkeypatch: pytest.MonkeyPatch) -> Path:
    """Where ``ros2 run <package> <executable>`` finds the executable."""
    monkeypatch.setenv('AMENT_PREFIX_PATH', _ament_prefix_path(build))
    return Path(get_package_prefix(package)) / 'lib' / package / executable


def _node_env(build: Build, domain: int) -> dict[str, str]:
    """The environment of an installed node: the install space's site-packages, not src/."""
    env = os.environ.copy()
    site = [str(build.site_packages(name)) for name in sorted(_src_packages())]
    env['PYTHONPATH'] = os.pathsep.join(site + _without_src(env.get('PYTHONPATH', '')))
    env['AMENT_PREFIX_PATH'] = _ament_prefix_path(build)
    env['ROS_DOMAIN_ID'] = str(domain)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env['PYTHONUNBUFFERED'] = '1'
    return env


def test_colcon_build(build: Build) -> None:
    """colcon exits 0, finishes every package of src/ and leaves the repository alone."""
    tail = f'stdout:\n{build.stdout[-4000:]}\nstderr:\n{build.stderr[-4000:]}'
    assert build.returncode == 0, f'colcon build exited {build.returncode}\n{tail}'
    finished = set(re.findall(r'^Finished <<< (\S+)', build.stdout, re.MULTILINE))
    expected = _src_packages()
    assert expected, f'no packages found under {SRC}'
    assert finished == expected, (
        f'colcon finished {sorted(finished)}, src/ has {sorted(expected)}\n{tail}')
    assert not re.search(r'^Failed <<<', build.stdout, re.MULTILINE), tail
    for name in expected:
        assert build.site_packages(name).is_dir(), f'no {build.site_packages(name)}'
    assert not build.repo_dirs_created, (
        f'colcon wrote {build.repo_dirs_created} into the repository {ROOT}')


def test_ament_index_lists_every_package(build: Build,
                                         monkeypatch: pytest.MonkeyPatch) -> None:
    """Each package's resource marker is installed: the index maps it to its own prefix."""
    build.require_ok()
    monkeypatch.setenv('AMENT_PREFIX_PATH', _ament_prefix_path(build))
    indexed = get_packages_with_prefixes()
    for name in _src_packages():
        assert name in indexed, f'{name} missing from the ament index of {build.install}'
        assert Path(indexed[name]) == build.prefix(name)


def test_installed_code_is_imported(build: Build, ros_domain: int) -> None:
    """With the nodes' environment the packages import from the install space, not src/."""
    build.require_ok()
    names = sorted(_src_packages())
    code = ('import importlib, sys\n'
            'for name in sys.argv[1:]:\n'
            '    print(name, importlib.import_module(name).__file__)\n')
    result = _run([sys.executable, '-c', code, *names], timeout=30.0,
                  env=_node_env(build, ros_domain), cwd=build.base)
    assert result.returncode == 0, result.stderr
    files = dict(line.split(' ', 1) for line in result.stdout.splitlines())
    for name in names:
        assert Path(files[name]).is_relative_to(build.site_packages(name)), (
            f'{name} imported from {files[name]}, not from {build.site_packages(name)}')


@pytest.mark.parametrize(('package', 'executable'), NODES)
def test_ros2_run_finds_executable(build: Build, monkeypatch: pytest.MonkeyPatch,
                                   package: str, executable: str) -> None:
    build.require_ok()
    path = _ros2_run_path(build, package, executable, monkeypatch)
    assert path.parent.parent.parent == build.prefix(package)
    assert path.is_file(), f'{package}/{executable}: no {path}'
    assert os.access(path, os.X_OK), f'{path} is not executable'


def _wait_for_text(path: Path, text: str, proc: subprocess.Popen, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if text in path.read_text(errors='replace'):
            return True
        if proc.poll() is not None:
            return text in path.read_text(errors='replace')
        time.sleep(0.05)
    return False


def _default_sigint() -> None:
    """In the child before exec: SIGINT handled as in a terminal, even if this test run was
    started with it ignored (a background job of a script), which the child would inherit."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.parametrize(('package', 'executable'), NODES)
def test_installed_node_starts_and_stops_on_sigint(
        build: Build, monkeypatch: pytest.MonkeyPatch, tmp_path: Path, ros_domain: int,
        package: str, executable: str) -> None:
    """Up (ready line, or alive waiting for peers after a few seconds), then Ctrl-C ends it."""
    build.require_ok()
    path = _ros2_run_path(build, package, executable, monkeypatch)
    cmd = [str(path)]
    bag = tmp_path / f'bag_{ros_domain}'
    if executable == 'recorder_node':
        cmd += ['--ros-args', '-p', f'bag_path:={bag}']
    out_file, err_file = tmp_path / 'stdout.txt', tmp_path / 'stderr.txt'

    def output() -> str:
        return (f'stdout:\n{out_file.read_text(errors="replace")[-3000:]}\n'
                f'stderr:\n{err_file.read_text(errors="replace")[-3000:]}')

    with out_file.open('w') as out, err_file.open('w') as err:
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, stdin=subprocess.DEVNULL,
                                env=_node_env(build, ros_domain), cwd=tmp_path,
                                start_new_session=True, preexec_fn=_default_sigint)
    try:
        if executable == 'recorder_node':
            assert _wait_for_text(out_file, 'recorder: ready', proc, READY_TIMEOUT_S), (
                f'no "recorder: ready" within {READY_TIMEOUT_S:g} s '
                f'(exit {proc.poll()})\n{output()}')
        else:
            time.sleep(ALIVE_AFTER_S)
        assert proc.poll() is None, (
            f'{executable} exited {proc.returncode} while waiting for peers\n{output()}')
        proc.send_signal(signal.SIGINT)
        try:
            code = proc.wait(timeout=STOP_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            pytest.fail(f'{executable} still running {STOP_TIMEOUT_S:g} s after SIGINT\n'
                        f'{output()}')
        assert code in (0, 130), f'{executable} exited {code} on SIGINT\n{output()}'
        if executable == 'recorder_node':
            assert (bag / 'metadata.yaml').is_file(), f'bag {bag} not closed\n{output()}'
    finally:
        _kill_session(proc)


@pytest.mark.parametrize(('package', 'executable', 'parameter', 'named'), BAD_PARAMETERS)
def test_installed_node_refuses_bad_parameter(
        build: Build, monkeypatch: pytest.MonkeyPatch, tmp_path: Path, ros_domain: int,
        package: str, executable: str, parameter: str, named: str) -> None:
    build.require_ok()
    path = _ros2_run_path(build, package, executable, monkeypatch)
    result = _run([str(path), '--ros-args', '-p', parameter], timeout=STOP_TIMEOUT_S,
                  env=_node_env(build, ros_domain), cwd=tmp_path)
    assert result.returncode != 0, f'{executable} accepted {parameter}\n{result.stdout}'
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, f'expected one line on stderr, got:\n{result.stderr}'
    assert named in lines[0], f'stderr does not name {named!r}: {lines[0]}'
    assert 'Traceback' not in result.stderr

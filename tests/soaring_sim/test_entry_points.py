"""The command namespace: one ``soaring`` command with a verb per job, the four node executables,
and nothing generic on PATH. Every verb and node answers ``--help`` with exit 0 in a fresh
process, and every script in ``scripts/`` runs the verb of its own name."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import ROOT
from soaring_sim.command import VERBS
from soaring_sim.command import main as soaring_main

SETUPS = sorted((ROOT / 'src').glob('*/setup.py'))
SCRIPTS = sorted(p for p in (ROOT / 'scripts').iterdir() if p.name not in ('_env.sh', 'test'))
NODES = {'dynamics_node': 'soaring_sim.nodes.dynamics_node',
         'recorder_node': 'soaring_sim.nodes.recorder_node',
         'sensor_node': 'wind_sensor.sensor_node',
         'esc_node': 'esc_controller.esc_node',
         'guidance_node': 'soaring_guidance.guidance_node'}
SOARING = [sys.executable, '-m', 'soaring_sim.command']


def _console_scripts() -> dict[str, str]:
    """name -> module of every console script the packages' setup.py files declare."""
    found: dict[str, str] = {}
    for setup in SETUPS:
        found.update(re.findall(r"'(\w+) = ([\w.]+):main'", setup.read_text()))
    return found


def _run(argv: list[str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(argv, capture_output=True, text=True, timeout=120)


def test_path_holds_one_command_and_the_five_nodes() -> None:
    assert _console_scripts() == {'soaring': 'soaring_sim.command', **NODES}


@pytest.mark.parametrize('verb', sorted(VERBS))
def test_every_verb_answers_help_under_its_soaring_name(
        verb: str, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch) -> None:
    """In this process (the dispatcher as the console script runs it; one fresh process is
    tested below), so the 14 verbs cost no interpreter start each."""
    monkeypatch.setattr(sys, 'argv', list(sys.argv))  # the dispatcher renames the program
    with pytest.raises(SystemExit) as ended:
        soaring_main([verb, '--help'])
    out, err = capsys.readouterr()
    assert ended.value.code == 0, err
    assert out.startswith(f'usage: soaring {verb}'), out[:200]
    # No argparse noise: booleans and empty lists show no default.
    assert '(default: False)' not in out and '(default: [])' not in out
    assert '(default: None)' not in out


@pytest.mark.parametrize('node', sorted(NODES))
def test_every_node_lists_its_parameters(node: str) -> None:
    result = _run([sys.executable, '-m', NODES[node], '--help'])
    assert result.returncode == 0, result.stderr
    assert 'Parameters (--ros-args' in result.stdout, result.stdout[:300]


@pytest.mark.parametrize('script', SCRIPTS, ids=lambda p: p.name)
def test_every_script_runs_the_verb_of_its_name(script: Path) -> None:
    assert script.name in VERBS, f'{script.name} is no soaring verb'
    assert f'exec soaring {script.name} "$@"' in script.read_text()


def test_the_installed_command_is_the_same_command() -> None:
    """The console script on PATH (the venv's bin) dispatches like ``python -m``."""
    installed = shutil.which('soaring', path=str(Path(sys.executable).parent))
    assert installed is not None, 'no soaring console script beside the interpreter'
    result = _run([installed, '--version'])
    assert result.returncode == 0 and result.stdout == _run([*SOARING, '--version']).stdout


def test_version_names_the_code() -> None:
    result = _run([*SOARING, '--version'])
    assert result.returncode == 0, result.stderr
    assert re.fullmatch(r'soaring \S+\n', result.stdout), result.stdout
    git = subprocess.run(['git', '-C', str(ROOT), 'rev-parse', '--short', 'HEAD'],
                         capture_output=True, text=True)
    if git.returncode == 0:  # a clone: the version names its commit
        assert git.stdout.strip()[:7] in result.stdout, (result.stdout, git.stdout)


def test_a_mistyped_verb_is_refused_in_one_line_with_a_suggestion() -> None:
    result = _run([*SOARING, 'fgi2'])
    assert result.returncode == 2 and result.stdout == ''
    assert result.stderr == ("soaring: unknown verb 'fgi2' (did you mean fig2?); "
                             '`soaring --help` lists them\n'), result.stderr


def test_no_verb_prints_the_verbs_and_fails() -> None:
    result = _run(SOARING)
    assert result.returncode == 2
    for verb in VERBS:
        assert re.search(rf'^  {verb} +\S', result.stdout, re.M), verb
    assert _run([*SOARING, '--help']).returncode == 0

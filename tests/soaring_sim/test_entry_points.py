"""Every console script and every ``python -m`` entry point answers ``--help`` with exit 0 and a
usage text (the nodes list their parameters), in a fresh process."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest

from conftest import ROOT

SETUPS = sorted((ROOT / 'src').glob('*/setup.py'))
SCRIPTS = sorted(ROOT.glob('scripts/*'))


def _console_scripts() -> list[tuple[str, str]]:
    """(name, module) of every console script the packages' setup.py files declare."""
    found = []
    for setup in SETUPS:
        found += re.findall(r"'(\w+) = ([\w.]+):main'", setup.read_text())
    return found


def _module_entry_points() -> list[str]:
    """Modules the scripts run with ``python -m``."""
    found = []
    for script in SCRIPTS:
        found += re.findall(r'python -m ([\w.]+)', script.read_text())
    return sorted(set(found) - {'pytest'})


CONSOLE = _console_scripts()
MODULES = sorted({m for _, m in CONSOLE} | set(_module_entry_points())
                 | {'soaring_sim.core.paper_reading', 'soaring_sim.graph.parameter_tables'})


def test_the_entry_points_were_found() -> None:
    assert len(CONSOLE) >= 13 and 'soaring_sim.nodes.dynamics_node' in MODULES


@pytest.mark.parametrize('module', MODULES)
def test_help_exits_0_with_a_usage_text(module: str) -> None:
    result = subprocess.run([sys.executable, '-m', module, '--help'], capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert 'usage:' in result.stdout or 'Parameters (--ros-args' in result.stdout, result.stdout

"""The Fig. 2 table of one species is the same through the ROS 2 graph as in-process (both
objectives at the widest roll angle of the set: two graph runs; the graph against the in-process
loop at phi = 10 deg is tests/soaring_sim/graph/test_graph_run.py's)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from soaring_sim.studies.fig2.study import PHI_DEG

ENDS_DEG = (str(PHI_DEG[-1]),)

pytestmark = pytest.mark.graph
NUMERIC = ('t_f_s', 'delta_E_J', 'CL_min', 'CL_max', 'n_max', 'across_wind_m', 'upwind_m')


def _fig2(out: Path, *extra: str) -> list[dict[str, object]]:
    result = subprocess.run(
        [sys.executable, '-m', 'soaring_sim.studies.fig2.command', '--out', str(out),
         '--species', 'BBA', '--phi-deg', *ENDS_DEG, '--no-step-study', '--no-adaptation',
         *extra],
        capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    return json.loads((out / 'fig2_report.json').read_text())['rows']


def test_one_species_gives_the_same_table_both_ways(tmp_path: Path, ros_domain: int) -> None:
    in_process = _fig2(tmp_path / 'in_process')
    graph = _fig2(tmp_path / 'graph', '--graph')
    assert len(graph) == len(in_process) == 2 * len(ENDS_DEG)
    for a, b in zip(in_process, graph, strict=True):
        assert (a['species'], a['objective'], a['phi_deg'], a['end_reason']) == (
            b['species'], b['objective'], b['phi_deg'], b['end_reason'])
        for key in NUMERIC:
            assert b[key] == pytest.approx(a[key], rel=1e-9, abs=1e-9), (key, a, b)
    bags = sorted((tmp_path / 'graph' / 'graph_runs').glob('*/bag/metadata.yaml'))
    assert len(bags) == 2 * len(ENDS_DEG)

"""The climb is what it was before flights of cycles: the demo bag's loop topics byte for byte,
and Fig. 2's table (tests/fixtures/soaring/README.md says how each record was made)."""

from __future__ import annotations

import csv
import hashlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import FIXTURES, claimed_domain

pytestmark = pytest.mark.graph

BEFORE = FIXTURES / 'soaring'


def test_the_demo_bags_loop_topics_are_todays_byte_for_byte(tmp_path: Path) -> None:
    from rosbags.highlevel import AnyReader

    with claimed_domain():
        result = subprocess.run([sys.executable, '-m', 'soaring_sim.graph.command', '--out',
                                 str(tmp_path / 'demo')], capture_output=True, text=True,
                                timeout=180)
    assert result.returncode == 0, result.stderr
    expected = json.loads((BEFORE / 'demo_loop_topics_before_cycles.json').read_text())['topics']
    with AnyReader([tmp_path / 'demo' / 'bag']) as reader:
        for topic, record in expected.items():
            connections = [c for c in reader.connections if c.topic == topic]
            raws = sorted(bytes(raw) for _, _, raw in reader.messages(connections=connections))
            assert len(raws) == record['messages'], topic
            assert hashlib.sha256(b''.join(raws)).hexdigest() == record['sha256'], topic


def test_fig2s_rows_are_todays_byte_for_byte(tmp_path: Path) -> None:
    """GHA at 0 and 15 deg, both objectives: the rows of fig2_table.csv as they were."""
    out = tmp_path / 'fig2'
    result = subprocess.run([sys.executable, '-m', 'soaring_sim.studies.fig2.command', '--out',
                             str(out), '--species', 'GHA', '--phi-deg', '0', '15',
                             '--no-step-study'], capture_output=True, text=True, timeout=180)
    assert result.returncode == 0, result.stderr
    with (BEFORE / 'fig2_table_before_cycles.csv').open() as stream:
        before = {(r['species'], r['objective'], r['phi_deg']): r for r in csv.DictReader(stream)}
    with (out / 'fig2_table.csv').open() as stream:
        now = list(csv.DictReader(stream))
    assert len(now) == 4
    for row in now:
        assert row == before[(row['species'], row['objective'], row['phi_deg'])]

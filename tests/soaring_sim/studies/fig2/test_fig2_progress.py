"""fig2 with stderr to a pipe (``| tee``, CI): whole progress lines on stderr, none on stdout,
and stdout exactly what the report says it printed (the table, the three-way lines, the
targets, the files written)."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

from soaring_sim.core.ablation import Floors
from soaring_sim.studies.fig2.mechanism import ablation_lines
from soaring_sim.studies.fig2.study import ABLATED_COLUMNS, TargetCheck, markdown_table


def test_fig2_piped_prints_progress_lines_on_stderr_and_keeps_stdout(tmp_path: Path) -> None:
    out = tmp_path / 'fig2'
    result = subprocess.run(
        [sys.executable, '-m', 'soaring_sim.studies.fig2.command', '--out', str(out),
         '--species', 'GHA', '--phi-deg', '0', '--no-step-study', '--no-adaptation'],
        capture_output=True, text=True, timeout=120)  # stdout and stderr: pipes
    assert result.returncode == 0, result.stderr
    assert '\r' not in result.stderr + result.stdout  # no bar drawn into the pipe
    errors = result.stderr.splitlines()
    assert errors[0] == 'soaring fig2: flying (in-process loop): 2 climbs ...', result.stderr
    assert re.fullmatch(r'soaring fig2: flying \(in-process loop\): 2/2 climbs in [\d.]+ s',
                        errors[1]), result.stderr
    assert errors[2:] == ['soaring fig2: flying each climb again with its dither alone and with '
                          'constant C_L ...'], result.stderr

    report = json.loads((out / 'fig2_report.json').read_text())
    rows, floors = report['rows'], Floors(**report['floors'])
    targets = [TargetCheck(**{k: t[k] for k in ('target', 'measured', 'met', 'by')}).line()
               for t in report['targets']]
    assert result.stdout == (
        markdown_table(rows, ABLATED_COLUMNS) + '\n'
        + ''.join(f'{line}\n' for line in [*ablation_lines(rows, floors), *targets])
        + f'wrote {out}/fig2.png, fig2_table.csv, fig2_table.md, fig2_report.json\n')

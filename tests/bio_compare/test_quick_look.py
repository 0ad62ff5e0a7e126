"""docs/dataset.md's quick look on the shipped Richardson config: a grid sample keeps climbs of both
objectives, and compare runs on its bag (J_edot against J_Wdot)."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
import time
from pathlib import Path

CONFIGS = Path(__file__).resolve().parents[2] / 'configs'
QUICK_SAMPLE = '2000'
"""docs/dataset.md's quick look: ``./scripts/sweep configs/richardson.yaml --out runs/quick
--sample 2000 --no-dask``, then ``./scripts/compare runs/quick/bag --reference-dataset J_Wdot
--out runs/quick/compare`` (about 6 s each on 2 cores once the engine is compiled)."""


def test_the_quick_look_keeps_climbs_and_compare_runs_on_it(tmp_path: Path) -> None:
    out = tmp_path / 'quick'
    started = time.perf_counter()
    sweep = subprocess.run([sys.executable, '-m', 'soaring_sim.sweep.command',
                            str(CONFIGS / 'richardson.yaml'), '--out', str(out),
                            '--sample', QUICK_SAMPLE, '--no-dask'],
                           capture_output=True, text=True, timeout=180)
    assert sweep.returncode == 0, sweep.stderr
    assert 'these counts are of a sample of 2,000 of the 155,520 combinations' in sweep.stdout
    counts = json.loads((out / 'summary.json').read_text())['counts']
    kept = {key: row['sampled'] for key, row in counts.items() if key != 'total'}
    assert set(kept) == {'WAN_b edot', 'WAN_b wdot'}
    assert min(kept.values()) >= 20, kept  # 37 and 40 with seed 0; compare needs a few
    compare = subprocess.run([sys.executable, '-m', 'bio_compare.compare_cli',
                              str(out / 'bag'), '--reference-dataset', 'J_Wdot',
                              '--out', str(out / 'compare')],
                             capture_output=True, text=True, timeout=120)
    assert compare.returncode == 0, compare.stderr
    assert compare.stdout.startswith('histograms: bins V_a 1, V_g 1, VW_ref 2 m/s')
    with (out / 'compare' / 'table3.csv').open() as handle:
        assert [r['dataset'] for r in csv.DictReader(handle)] == ['J_Wdot', 'J_edot']
    assert time.perf_counter() - started < 60

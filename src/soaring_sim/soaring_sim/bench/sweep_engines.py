"""Both shipped full sweeps on the scalar compiled engine (bit for bit the numpy engine's
results on a host whose numpy math is libm) and on the vector kernel: their counts side by
side, and every climb whose end or delta_E differs beyond equality's tolerance, with why: whether
it is kept, and how far the reference itself moves when the climb starts one ulp faster."""

from __future__ import annotations

import json
import subprocess
import sys
from collections import Counter
from pathlib import Path

import numpy as np

from soaring_sim.core.batch import fly_batch
from soaring_sim.core.climb import END_REASONS
from soaring_sim.core.compiled.equality import VECTOR_ATOL, VECTOR_RTOL, own_sensitivity_J
from soaring_sim.sweep.bag import read_sweep
from soaring_sim.sweep.config import load_sweep_config

KEPT_COUNTS = ('complete', 'n_max<3', 'sampled', 'points')


def sweep_on(config_path: Path, out: Path, engine: str) -> None:
    """``sweep`` of ``config_path`` on ``engine`` into ``out`` (no feedback sample)."""
    argv = [sys.executable, '-m', 'soaring_sim.sweep.command', str(config_path), '--out',
            str(out), '--engine', engine, '--feedback-sample', '0']
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def compare_engines(config_path: Path, root: Path) -> list[str]:
    """Lines: the two engines' kept counts and the climbs that differ, with why."""
    config = load_sweep_config(config_path)
    outs = {engine: root / f'{config.name}-{engine}' for engine in ('compiled', 'vector')}
    for engine, out in outs.items():
        sweep_on(config_path, out, engine)
    counts = {e: json.loads((o / 'summary.json').read_text())['counts']['total']
              for e, o in outs.items()}
    kept = {e: {k: c.get(k) for k in KEPT_COUNTS} for e, c in counts.items()}
    same_kept = 'equal' if kept['compiled'] == kept['vector'] else 'DIFFERENT'
    same_all = 'equal' if counts['compiled'] == counts['vector'] else 'not all equal'
    lines = [f'{config.name}: kept counts {same_kept} '
             f'({", ".join(f"{k} {v:,}" for k, v in kept["vector"].items())}); all counts '
             f'{same_all}']
    a, b = (read_sweep(o / 'bag').climbs for o in outs.values())
    close = np.isclose(a['delta_E_J'], b['delta_E_J'], rtol=VECTOR_RTOL, atol=VECTOR_ATOL)
    differs = np.flatnonzero(~close | (a['end_code'] != b['end_code'])
                             | (a['steps'] != b['steps']))
    explained = 0
    reasons: Counter[str] = Counter()
    for i in differs:
        group, combo = divmod(int(a['climb_id'][i]), config.combinations())
        climb = config.climb_configs_at(group, np.array([combo]))[0]
        apart = abs(a['delta_E_J'][i] - b['delta_E_J'][i])
        explained += bool(apart <= 10 * own_sensitivity_J(fly_batch, climb))
        reasons[END_REASONS[a['end_code'][i] - 1]] += 1
    lines.append(f'  {len(differs):,} of {len(a["climb_id"]):,} climbs differ beyond the tolerance '
                 f'(end reason, step or delta_E): by end {dict(reasons)}; kept among them '
                 f'{int(np.sum(a["end_code"][differs] == 1))}; as far as the reference itself '
                 f'moves for a 1-ulp change of V0 (within 10x): {explained}')
    changed = np.flatnonzero(a['end_code'] != b['end_code'])
    lines += [f'  climb {int(a["climb_id"][i])}: {END_REASONS[a["end_code"][i] - 1]} against '
              f'{END_REASONS[b["end_code"][i] - 1]}' for i in changed]
    return lines

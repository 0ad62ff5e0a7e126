"""What the feedback does in a sweep: a random sample of its climbs flown three ways.

``SAMPLE_CLIMBS`` climbs of each species-objective group, drawn uniformly without replacement
(seeded) among those the sweep flew (the whole grid, its first ``limit`` combinations or its
grid sample), are flown with the ESC, with its dither alone (a1 = 0) and with constant C_L
(``core.ablation``); the summary gives the feedback share's quartiles, the fraction of climbs
whose share reaches the floor, how often and by how much the ESC beats constant C_L, over the
whole sample and over its dataset candidates (complete, gaining, n below the sweep's limit).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from soaring_sim.core.ablation import Ablation, ablate
from soaring_sim.core.fly_many import fly_many
from soaring_sim.core.seeking_criteria import DEFAULT_FLOORS, Floors
from soaring_sim.sweep.config import SweepConfig
from soaring_sim.sweep.grid_sample import GridSample, sample_indices

__all__ = ['SAMPLE_CLIMBS', 'SAMPLE_SEED', 'feedback_sample', 'lines', 'sample_indices',
           'summarise']

SAMPLE_CLIMBS = 2000
SAMPLE_SEED = 0


def feedback_sample(config: SweepConfig, *, limit: int | None = None,
                    sample: GridSample | None = None, size: int = SAMPLE_CLIMBS,
                    seed: int = SAMPLE_SEED, floors: Floors = DEFAULT_FLOORS,
                    engine: str = 'compiled') -> list[dict[str, Any]]:
    """One summary per species-objective group of the sweep (module docstring)."""
    if sample is not None:
        pool = sample.combos(config.combinations())
    else:
        pool = np.arange(config.combinations() if limit is None
                         else min(limit, config.combinations()))
    n_limit = config.selection.n_max_below
    out = []
    for group, (species, objective) in enumerate(config.groups()):
        picks = pool[sample_indices(len(pool), size, seed + group)]
        configs = [config.climb_configs(group, int(i), int(i) + 1)[0] for i in picks]
        esc = fly_many(configs, engine=engine)
        ablations = ablate(configs, fly=lambda c: fly_many(c, engine=engine),
                           esc_J=esc.delta_E_J)
        candidate = ((np.array(esc.end_reasons) == 'climb_end') & (esc.delta_E_J > 0.0)
                     & ((esc.n_max < n_limit) if n_limit is not None else True))
        out.append({'species': species, 'objective': objective, 'seed': seed + group,
                    'sample': summarise(ablations, floors),
                    'candidates': summarise([a for a, c in zip(ablations, candidate,
                                                               strict=True) if c], floors)})
    return out


def summarise(ablations: Sequence[Ablation], floors: Floors = DEFAULT_FLOORS) -> dict[str, Any]:
    """Climbs, the share's quartiles (of the finite shares), the fraction at the share floor,
    the fraction of climbs and the median and mean gain (J) over constant C_L (a few climbs
    that constant C_L crashes into the surface carry the mean)."""
    shares = np.array([a.share for a in ablations], dtype=float)
    finite = shares[np.isfinite(shares)]
    over = np.array([a.gain_over_constant_J for a in ablations], dtype=float)
    quartiles = (np.percentile(finite, [25, 50, 75]).tolist() if finite.size
                 else [float('nan')] * 3)
    return {'climbs': len(ablations), 'share_quartiles': quartiles,
            'at_share_floor': float(np.mean(finite >= floors.share_floor)) if finite.size
            else float('nan'),
            'beats_constant': float(np.mean(over > 0.0)) if over.size else float('nan'),
            'gain_over_constant_mean_J': float(np.mean(over)) if over.size else float('nan'),
            'gain_over_constant_median_J': (float(np.median(over)) if over.size
                                            else float('nan'))}


def lines(summaries: Sequence[dict[str, Any]], floors: Floors = DEFAULT_FLOORS) -> list[str]:
    """What ``feedback_sample`` found, one line per group and set."""
    out = []
    for s in summaries:
        J = 'J_edot' if s['objective'] == 'edot' else 'J_Wdot'
        for label in ('sample', 'candidates'):
            v = s[label]
            if not v['climbs']:
                out.append(f'  {s["species"]} {J}, {label}: none')
                continue
            q1, q2, q3 = v['share_quartiles']
            out.append(f'  {s["species"]} {J}, {label} ({v["climbs"]:,} climbs): feedback share '
                       f'median {q2:+.1%} (quartiles {q1:+.1%}, {q3:+.1%}), '
                       f'{v["at_share_floor"]:.0%} at the {floors.share_floor:+.0%} floor; the ESC '
                       f'beats constant C_L in {v["beats_constant"]:.0%} (median '
                       f'{v["gain_over_constant_median_J"]:+.1f} J, mean '
                       f'{v["gain_over_constant_mean_J"]:+.1f} J)')
    return out

"""What the feedback does in each Fig. 2 climb: the climb flown again with its dither alone and
with constant C_L (``core.ablation``), and from every C_L0 of the adaptation test.

The ablations and the adaptation fly on the batch engine when the climbs allow it (the point
mass, an ideal sensor), else one at a time; a climb flown through the graph is ablated in
process (the graph adds transport, not physics: the two agree bit for bit).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from typing import Any

from soaring_sim.core.ablation import ablate
from soaring_sim.core.adaptation import ADAPTATION_COLUMNS, Adaptation, adaptation
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.seeking_criteria import DEFAULT_FLOORS, Floors
from soaring_sim.studies.fig2.study import Fig2Run

ADAPTATION_TABLE_COLUMNS = ('species', 'objective', 'phi_deg', *ADAPTATION_COLUMNS)
ADAPTATION_SUMMARY_COLUMNS = ('species', 'objective', 'phi_deg', 'best_constant_CL',
                              'delta_E_best_constant_J', 'delta_E_fig2_J', 'adaptation_ratio',
                              'worst_closure', 'worst_feedback_closure', 'seeks', 'fails')


def ablated_rows(runs: Sequence[Fig2Run], floors: Floors = DEFAULT_FLOORS) -> list[dict[str, Any]]:
    """Each run's table row with the ablation columns (its dither alone, constant C_L, the
    feedback share, the gain over constant C_L and who meets it at the floor)."""
    rows = [run.row() for run in runs]
    ablations = ablate([run.config for run in runs], esc_J=[r['delta_E_J'] for r in rows])
    return [row | a.columns(floors) for row, a in zip(rows, ablations, strict=True)]


def adaptation_tables(configs: Sequence[ClimbConfig], floors: Floors = DEFAULT_FLOORS
                      ) -> tuple[list[Adaptation], list[dict[str, Any]], list[dict[str, Any]]]:
    """The adaptation test of every climb: (the tests, one row per climb and C_L0, one
    summary row per climb)."""
    tests = adaptation(configs)
    rows, summary = [], []
    for config, test in zip(configs, tests, strict=True):
        key = {'species': config.species, 'objective': config.objective,
               'phi_deg': config.phi_deg}
        rows += [key | row for row in test.rows()]
        at = test.CL0.index(config.CL0) if config.CL0 in test.CL0 else None
        summary.append(key | {
            'best_constant_CL': test.best_CL, 'delta_E_best_constant_J': test.best_J,
            'delta_E_fig2_J': float(test.esc_J[at]) if at is not None else float('nan'),
            'adaptation_ratio': test.ratio(floors), 'worst_closure': test.worst_closure(floors),
            'worst_feedback_closure': test.worst_feedback_closure(floors),
            'seeks': test.seeks(floors), 'fails': ' '.join(test.failed(floors)) or '-'})
    return tests, rows, summary


def ablation_lines(rows: Sequence[dict[str, Any]], floors: Floors = DEFAULT_FLOORS) -> list[str]:
    """Per species and objective: the ESC's gain range beside its dither alone's and constant
    C_L's, and how many climbs the feedback share puts on the ESC's side of the floor."""
    lines = []
    keys = list(dict.fromkeys((r['species'], r['objective']) for r in rows))
    for species, objective in keys:
        mine = [r for r in rows if r['species'] == species and r['objective'] == objective]

        def span(column: str, rows: list[dict[str, Any]] = mine) -> str:
            values = [r[column] for r in rows]
            return f'{min(values):.1f}-{max(values):.1f} J'
        shares = [r['feedback_share'] for r in mine]
        by_esc = sum(r['met_by'] == 'ESC' for r in mine)
        lines.append(f'{species} J_{objective}: ESC {span("delta_E_J")}, dither alone '
                     f'{span("delta_E_dither_J")}, constant C_L {span("delta_E_constant_J")}; '
                     f'feedback share {min(shares):+.1%} to {max(shares):+.1%} '
                     f'({by_esc} of {len(mine)} climbs at the {floors.share_floor:+.0%} floor)')
    return lines


def adaptation_line(summary: Sequence[dict[str, Any]], floors: Floors = DEFAULT_FLOORS) -> str:
    """The adaptation test in one line: the ratios' range, how many climbs seek at their own
    dither phase, and the criterion failed most."""
    ratios = [s['adaptation_ratio'] for s in summary]
    seeking = sum(s['seeks'] for s in summary)
    fails = Counter(name for s in summary for name in s['fails'].split() if name != '-')
    common = ', '.join(f'{name} {count}' for name, count in fails.most_common(3))
    return (f'adaptation: worst over best ESC gain across the scored starts from '
            f'{min(ratios):.2f} to {max(ratios):.2f}; {seeking} of {len(summary)} climbs pass '
            f'every seeking criterion at their own dither phase (docs/seeking.md; a tuning '
            f'seeks only at every phase: soaring seeking)'
            + (f'; criteria failed most: {common}' if common else ''))

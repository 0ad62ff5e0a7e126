"""The paper's supplementary Tables 3 and 4, typed from the paper, printed beside every
comparison of the same kind so a user sees how far their figures are from the published ones.

Table 3 is each ESC dataset against Richardson et al.'s (2018) field data; Table 4 is the
J_edot dataset against Pennycuick's (1982) Fig. 11 lines, per species. The Wasserstein distance
is a metric, so the triangle inequality through the field data bounds the distance between the
paper's J_edot and J_Wdot datasets from below:
D_W(J_edot, J_Wdot) >= |D_W(J_edot, field) - D_W(J_Wdot, field)|.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from soaring_sim.core.species import species_name

VARIABLES = ('VW_ref', 'V_g', 'V_a')
TABLE3: dict[str, dict[str, Any]] = {
    'J_edot': {'e_a_pct': 4.83, 'e_b_pct': 2.36,
               'L2': {'VW_ref': 0.111, 'V_g': 0.166, 'V_a': 0.203},
               'DW': {'VW_ref': 0.512, 'V_g': 1.007, 'V_a': 1.209}},
    'J_Wdot': {'e_a_pct': -1.60, 'e_b_pct': -3.32,
               'L2': {'VW_ref': 0.278, 'V_g': 0.162, 'V_a': 0.070},
               'DW': {'VW_ref': 1.955, 'V_g': 1.123, 'V_a': 0.452}},
}
"""Table 3: per ESC dataset, the signed percent errors of the V_g-on-V_wf line's slope and
intercept, and per variable the L2 and D_W (m/s) of its histogram against the field data."""
TABLE3_NOTE = ('the paper prints J_edot\'s e_a as "4.83.45", a typo; read here as 4.83 (the '
               'caption of Fig. 3 says both errors are below 5%)')
TABLE4: dict[str, dict[str, float]] = {
    'WAN': {'e_a_pct': 10.31, 'e_b_pct': -1.09, 'mean_V_a_error_mps': 1.06},
    'BBA': {'e_a_pct': 6.76, 'e_b_pct': 2.14, 'mean_V_a_error_mps': 1.58},
    'GHA': {'e_a_pct': -6.61, 'e_b_pct': -0.20, 'mean_V_a_error_mps': 1.22},
}
"""Table 4: per species, the J_edot dataset's signed percent errors of the V_a-on-(V_g - V_a)
line's slope and intercept against Pennycuick's, and its mean airspeed error (m/s)."""


def table3_rows(ours: Sequence[Mapping[str, Any]], reference: str) -> list[dict[str, Any]]:
    """The paper's two Table 3 rows, then ``ours`` (rows of richardson.table_rows, the
    reference's own left out) in the same columns, each with its source."""
    rows = []
    for name, paper in TABLE3.items():
        rows.append({'dataset': name, 'against': 'field (Richardson et al. 2018)',
                     'source': 'paper, Table 3', 'e_a_pct': paper['e_a_pct'],
                     'e_b_pct': paper['e_b_pct']}
                    | {f'L2_{v}': paper['L2'][v] for v in VARIABLES}
                    | {f'DW_{v}': paper['DW'][v] for v in VARIABLES})
    for row in ours:
        if row['dataset'] == reference:
            continue
        rows.append({'dataset': row['dataset'], 'against': reference, 'source': 'ours',
                     'e_a_pct': row['e_a_pct'], 'e_b_pct': row['e_b_pct']}
                    | {f'L2_{v}': row[f'L2_{v}'] for v in VARIABLES}
                    | {f'DW_{v}': row[f'DW_{v}'] for v in VARIABLES})
    return rows


def table4_rows(ours: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Per species of the paper's Table 4, its row and then each of ``ours`` (rows of
    pennycuick.species_rows) of that species; our species the paper has not follow."""
    keys = ('e_a_pct', 'e_b_pct', 'mean_V_a_error_mps')
    paper = {species_name(name): row for name, row in TABLE4.items()}
    rows = []
    for species in [*paper, *sorted({species_name(r['species']) for r in ours} - set(paper))]:
        if species in paper:
            rows.append({'species': species, 'dataset': 'J_edot', 'source': 'paper, Table 4'}
                        | paper[species])
        rows.extend({'species': species, 'dataset': r['dataset'], 'source': 'ours'}
                    | {k: r[k] for k in keys} for r in ours
                    if species_name(r['species']) == species)
    return rows


def objective_gap_bound(variable: str) -> float:
    """The least D_W (m/s) between the paper's J_edot and J_Wdot datasets in ``variable``."""
    return abs(TABLE3['J_edot']['DW'][variable] - TABLE3['J_Wdot']['DW'][variable])


def objective_lines(measured: dict[str, tuple[float, float]]) -> list[str]:
    """The least D_W between the paper's two datasets that its rows imply, beside ``measured``
    (variable -> (L2, D_W) of one ESC dataset against the other)."""
    lines = ['the paper\'s two datasets are not compared with each other; its Table 3 rows '
             'imply, by the triangle inequality through the field data:']
    for variable in VARIABLES:
        ours = measured.get(variable)
        mine = f'{ours[1]:.3f}' if ours else 'not compared'
        lines.append(f'  {variable}: D_W(J_edot, J_Wdot) >= {objective_gap_bound(variable):.3f} '
                     f'm/s in the paper; ours {mine} m/s')
    return lines

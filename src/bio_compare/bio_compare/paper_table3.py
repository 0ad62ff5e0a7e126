"""The paper's supplementary Table 3 (each ESC dataset against Richardson et al.'s field data)
and what it implies for the two ESC datasets against each other.

The Wasserstein distance is a metric, so the triangle inequality through the field data bounds
the distance between the paper's J_edot and J_Wdot datasets from below:
D_W(J_edot, J_Wdot) >= |D_W(J_edot, field) - D_W(J_Wdot, field)|.
"""

from __future__ import annotations

PAPER_TABLE3: dict[str, dict[str, tuple[float, float]]] = {
    'J_edot': {'VW_ref': (0.111, 0.512), 'V_g': (0.166, 1.007), 'V_a': (0.203, 1.209)},
    'J_Wdot': {'VW_ref': (0.278, 1.955), 'V_g': (0.162, 1.123), 'V_a': (0.070, 0.452)},
}
"""Table 3, typed from the paper: per dataset and variable, (L2, D_W in m/s) against the field
data. (Its J_edot slope error prints as "4.83.45", a typo, so the regression errors are left
out.)"""


def objective_gap_bound(variable: str) -> float:
    """The least D_W (m/s) between the paper's J_edot and J_Wdot datasets in ``variable``."""
    return abs(PAPER_TABLE3['J_edot'][variable][1] - PAPER_TABLE3['J_Wdot'][variable][1])


def objective_lines(measured: dict[str, tuple[float, float]]) -> list[str]:
    """The paper's two rows beside ``measured`` (variable -> (L2, D_W) of one ESC dataset
    against the other), with the least D_W the paper's rows imply between its two."""
    lines = ['the paper\'s Table 3, each ESC dataset against the field data (L2, D_W m/s), and '
             'ours, one ESC dataset against the other:']
    for variable in ('VW_ref', 'V_g', 'V_a'):
        (le, de), (lw, dw) = PAPER_TABLE3['J_edot'][variable], PAPER_TABLE3['J_Wdot'][variable]
        ours = measured.get(variable)
        mine = f'{ours[0]:.3f}, {ours[1]:.3f}' if ours else 'not compared'
        lines.append(f'  {variable}: paper J_edot {le:.3f}, {de:.3f}; J_Wdot {lw:.3f}, {dw:.3f} '
                     f'(so D_W between them >= {objective_gap_bound(variable):.3f}); ours '
                     f'J_edot against J_Wdot {mine}')
    return lines

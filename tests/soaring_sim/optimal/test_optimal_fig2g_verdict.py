"""The caption's four statements against hand-made table rows (ESC: 100 J in 2.8 s)."""

from __future__ import annotations

import pytest

from soaring_sim.optimal.fig2g_verdict import caption_verdicts, tally

ESC_T_F_S, ESC_J, BOX = 2.8, 100.0, (0.0, 1.5)


def _row(t_f_max_s, delta_E_J, t_f_s=None, CL=(0.2, 1.2), success=True):
    return {'reading': 'r', 't_f_max_s': t_f_max_s, 't_f_s': t_f_s or t_f_max_s,
            'delta_E_J': delta_E_J, 'vs_ESC_pct': delta_E_J - ESC_J,  # ESC 100 J: J = %
            'CL_min': CL[0], 'CL_max': CL[1], 'success': success,
            'status': 'Solve_Succeeded' if success else 'Infeasible_Problem_Detected'}


def _outcomes(rows):
    verdicts = caption_verdicts(rows, ['r'], ESC_T_F_S, ESC_J, BOX)
    return [v.outcome for v in verdicts]


def test_rows_as_the_caption_describes_them_reproduce_every_statement() -> None:
    rows = [_row(1.0, 90.0), _row(2.0, 120.0, CL=(-0.1, 1.4)), _row(ESC_T_F_S, 104.9),
            _row(6.0, -10.0, t_f_s=3.5)]
    assert _outcomes(rows) == ['reproduced'] * 4
    assert tally(caption_verdicts(rows, ['r'], ESC_T_F_S, ESC_J, BOX), ['r']) == [
        'r: 4 of 4 caption statements reproduced']


@pytest.mark.parametrize('rows, expected', [
    ([_row(1.0, 100.5)], 'not reproduced'),                       # 1 s gains more
    ([_row(1.0, 90.0, success=False)], 'not reproduced'),          # a failed solve
    ([_row(2.0, 120.0, CL=(0.0, 1.5))], 'not reproduced'),         # C_L on its box
    ([_row(2.0, 120.0, CL=(0.0, 1.6))], 'reproduced'),             # C_L above 1.5 only
    ([_row(ESC_T_F_S, 105.5)], 'not reproduced'),                  # 5.5% above the ESC
    ([_row(ESC_T_F_S, 95.5)], 'reproduced'),                       # 4.5% below
    ([_row(6.0, -10.0)], 'not reproduced'),                        # a loss, but at 6 s
    ([_row(6.0, 50.0, t_f_s=3.4)], 'not reproduced'),              # near 3.4 s, no loss
    ([_row(6.0, 50.0, success=False)], 'reproduced'),              # the solver breaks
])
def test_each_statement_has_its_own_test(rows, expected) -> None:
    outcomes = [o for o in _outcomes(rows) if o != 'not run']
    assert outcomes == [expected]


def test_a_bound_not_solved_is_not_run() -> None:
    verdicts = caption_verdicts([_row(1.0, 90.0)], ['r'], ESC_T_F_S, ESC_J, BOX)
    assert [v.outcome for v in verdicts] == ['reproduced', 'not run', 'not run', 'not run']
    assert verdicts[1].line() == ('[not run] t_f_max = 2 s gains more than the ESC with C_L '
                                  'outside [0, 1.5], r: no solve at t_f_max = 2 s')

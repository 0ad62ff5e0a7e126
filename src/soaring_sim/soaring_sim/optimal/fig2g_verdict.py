"""The four statements of the Fig. 2(g) caption, held against each reading's table rows.

1. t_f_max = 1 s: the optimum gains less than the ESC;
2. t_f_max = 2 s: it gains more than the ESC with C_L outside the physical [CL_min, CL_max];
3. t_f_max = t_f_ESC: its gain is within ``ESC_MATCH_PCT`` (5%) of the ESC's;
4. t_f_max = 6 s: the solver breaks, or returns a net loss (delta_E < 0) with t_f within
   ``T_F_CRASH_TOL_S`` of t_f_Crash = 3.4 s.

Statements 1-3 also need IPOPT's success (a failed solve reproduces no gain). A statement whose
t_f_max was not solved is 'not run'.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

ESC_MATCH_PCT = 5.0
T_F_CRASH_S = 3.4
T_F_CRASH_TOL_S = 0.34
"""10% of t_f_Crash."""
CL_TOL = 1e-6
"""C_L counts as outside its box only beyond this (IPOPT stays ~1e-8 inside its bounds)."""
Row = dict[str, Any]


@dataclass(frozen=True, kw_only=True)
class Verdict:
    """One caption statement against one reading's row."""

    statement: str
    reading: str
    outcome: str
    """'reproduced', 'not reproduced' or 'not run'."""
    figure: str

    def line(self) -> str:
        return f'[{self.outcome}] {self.statement}, {self.reading}: {self.figure}'


def _figure(row: Row, esc_delta_E_J: float) -> str:
    return (f'delta_E {row["delta_E_J"]:.1f} J vs ESC {esc_delta_E_J:.1f} J '
            f'({row["vs_ESC_pct"]:+.1f}%), t_f {row["t_f_s"]:.3f} s, C_L '
            f'{row["CL_min"]:.3f}..{row["CL_max"]:.3f}, {row["status"]}')


def _statements(esc_delta_E_J: float, CL_box: tuple[float, float]
                ) -> list[tuple[str, str, Callable[[Row], bool]]]:
    """(t_f_max key, statement, test of a row) for the four statements."""
    lo, hi = CL_box
    return [
        ('1', 't_f_max = 1 s gains less than the ESC',
         lambda r: r['success'] and r['delta_E_J'] < esc_delta_E_J),
        ('2', f't_f_max = 2 s gains more than the ESC with C_L outside [{lo:g}, {hi:g}]',
         lambda r: r['success'] and r['delta_E_J'] > esc_delta_E_J
         and (r['CL_min'] < lo - CL_TOL or r['CL_max'] > hi + CL_TOL)),
        ('ESC', f't_f_max = t_f_ESC gains within {ESC_MATCH_PCT:g}% of the ESC',
         lambda r: r['success'] and abs(r['vs_ESC_pct']) <= ESC_MATCH_PCT),
        ('6', f't_f_max = 6 s breaks, or loses energy with t_f near {T_F_CRASH_S:g} s',
         lambda r: not r['success']
         or (r['delta_E_J'] < 0.0 and abs(r['t_f_s'] - T_F_CRASH_S) <= T_F_CRASH_TOL_S)),
    ]


def _find(rows: Sequence[Row], reading: str, t_f_max_s: float) -> Row | None:
    for row in rows:
        if (row['reading'] == reading and isinstance(row['t_f_max_s'], float)
                and math.isclose(row['t_f_max_s'], t_f_max_s, rel_tol=1e-12)):
            return row
    return None


def caption_verdicts(rows: Sequence[Row], readings: Sequence[str], esc_t_f_s: float,
                     esc_delta_E_J: float, CL_box: tuple[float, float]) -> list[Verdict]:
    """Each caption statement against each reading's row at that t_f_max (s); ``CL_box`` is
    the physical (CL_min, CL_max), ``esc_delta_E_J`` the ESC's gain in J."""
    verdicts = []
    for key, statement, test in _statements(esc_delta_E_J, CL_box):
        t_f_max = esc_t_f_s if key == 'ESC' else float(key)
        for reading in readings:
            row = _find(rows, reading, t_f_max)
            if row is None:
                verdicts.append(Verdict(statement=statement, reading=reading, outcome='not run',
                                        figure=f'no solve at t_f_max = {t_f_max:.4g} s'))
                continue
            outcome = 'reproduced' if test(row) else 'not reproduced'
            verdicts.append(Verdict(statement=statement, reading=reading, outcome=outcome,
                                    figure=_figure(row, esc_delta_E_J)))
    return verdicts


def tally(verdicts: Sequence[Verdict], readings: Sequence[str]) -> list[str]:
    """One line per reading: how many caption statements it reproduces."""
    lines = []
    for reading in readings:
        mine = [v for v in verdicts if v.reading == reading]
        hits = sum(v.outcome == 'reproduced' for v in mine)
        lines.append(f'{reading}: {hits} of {len(mine)} caption statements reproduced')
    return lines

"""Three readings of how the paper's GPOPS-II runs of Fig. 2g were posed.

The caption: "When the optimal control solver has a too short final bound t_f_max = 1, the
obtained Delta E is lower than the ESC one, when it is set to high t_f_max = 6 s, the optimal
solver breaks and returns a negative net-energy results with t_f = t_f_Crash = 3.4 s [...]. The
optimal control curve with t_f_max = 2 yields a higher Delta E but using unfeasible values of
C_L_max and C_L_min." The main text: a GPOPS-II user "would be forced to feed a guess to the
numerical optimization solver, which might influence the optimization itself".

- ``caption`` (the default of ``fig2g``): what that procedure implies. t_f free in
  [T_F_MIN_S, t_f_max]; the guess a user would write down without an ESC climb at hand, a
  straight line over the whole [0, t_f_max] (``climb_ocp.straight_guess``); no box on C_L (the
  2 s optimum left [0, 1.5] on both sides, which a box at the physical limits forbids, and the
  caption's point (i), "no need to provide a guess for the bounds", says the bounds were the
  user's guess); a local solver (IPOPT).
- ``esc-warm``: the problem this project solved first: t_f free, warm start from the ESC climb,
  C_L in the physical [CL_min, CL_max] of the config.
- ``fixed-tf``: the caption reading with t_f = t_f_max exactly (t_f_max read as "the final
  time" rather than its bound).

Every reading keeps the rest of the problem (``climb_ocp``): |dC_L/dt| <= 10 /s, n <= 3,
gamma >= 0 and gamma(t_f) = 0, z >= h0, V_a >= V_min.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from soaring_sim.core.config import ClimbConfig

T_F_MIN_S = 0.05
"""The lower bound of a free final time (s)."""


@dataclass(frozen=True, kw_only=True)
class Reading:
    """One way to pose the Fig. 2g problem: final time, initial guess and C_L box."""

    name: str
    t_f: Literal['free', 'fixed']
    """'free': t_f in [T_F_MIN_S, t_f_max]; 'fixed': t_f = t_f_max."""
    guess: Literal['straight', 'esc']
    """'straight': ``climb_ocp.straight_guess`` over [0, t_f_max]; 'esc': the ESC climb."""
    CL_box: Literal['none', 'physical']
    """'none': C_L unbounded; 'physical': C_L in [config.CL_min, config.CL_max]."""
    summary: str

    def CL_bounds(self, config: ClimbConfig) -> tuple[float, float]:
        """The (lower, upper) bound on the state C_L under this reading."""
        if self.CL_box == 'physical':
            return float(config.CL_min), float(config.CL_max)
        return -math.inf, math.inf


CAPTION = Reading(name='caption', t_f='free', guess='straight', CL_box='none',
                  summary='t_f free, straight-line guess over [0, t_f_max], C_L unbounded')
ESC_WARM = Reading(name='esc-warm', t_f='free', guess='esc', CL_box='physical',
                   summary='t_f free, ESC-climb warm start, C_L in [CL_min, CL_max]')
FIXED_TF = Reading(name='fixed-tf', t_f='fixed', guess='straight', CL_box='none',
                   summary='t_f = t_f_max, straight-line guess over [0, t_f_max], C_L unbounded')
READINGS: dict[str, Reading] = {r.name: r for r in (CAPTION, ESC_WARM, FIXED_TF)}
DEFAULT_READING = CAPTION.name


def get_reading(name: str | Reading) -> Reading:
    """The reading of that name (a ``Reading`` is returned as is); ValueError if unknown."""
    if isinstance(name, Reading):
        return name
    try:
        return READINGS[name]
    except KeyError:
        raise ValueError(f'unknown reading {name!r}; choose from '
                         f'{", ".join(READINGS)}') from None

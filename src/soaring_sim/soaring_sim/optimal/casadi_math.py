"""The CasADi math namespace of ``soaring_sim.core.model``: the same equations on symbols."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import casadi as ca

from soaring_sim.core.model import MathNamespace


def _stack_state(rows: Sequence[Any], like: Any) -> ca.SX | ca.MX:
    return ca.vertcat(*rows)


CASADI_MATH = MathNamespace(sin=ca.sin, cos=ca.cos, log=ca.log, sqrt=ca.sqrt, maximum=ca.fmax,
                            asarray=lambda value: value, stack_state=_stack_state)
"""sin, cos, log, sqrt, fmax and a vertcat stack: ``state_derivative(x_sym, ..., xp=CASADI_MATH)``
returns an 8 x 1 CasADi expression of a symbolic state ``x_sym`` (8 x 1)."""

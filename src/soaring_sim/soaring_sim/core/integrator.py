"""Fixed-step classical Runge-Kutta integration with a zero-order hold on the input."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from soaring_sim.core.model import FloatArray

Derivative = Callable[[FloatArray, Any], FloatArray]


def rk4_step(f: Derivative, x: FloatArray, dt_s: float, held: Any = None) -> FloatArray:
    """One RK4 step of xdot = f(x, held); ``held`` is what the caller freezes for the step
    (the input), handed to every evaluation of ``f`` (an argument, not a closure: the compiled
    engine inlines this function, which numba cannot do through a closure or *args)."""
    k1 = f(x, held)
    k2 = f(x + 0.5 * dt_s * k1, held)
    k3 = f(x + 0.5 * dt_s * k2, held)
    k4 = f(x + dt_s * k3, held)
    return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

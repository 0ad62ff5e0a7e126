"""Fixed-step classical Runge-Kutta integration with a zero-order hold on the input."""

from __future__ import annotations

from collections.abc import Callable

from soaring_sim.core.model import FloatArray

Derivative = Callable[[FloatArray], FloatArray]


def rk4_step(f: Derivative, x: FloatArray, dt_s: float) -> FloatArray:
    """One RK4 step of xdot = f(x); the caller freezes the input inside ``f`` for the step."""
    k1 = f(x)
    k2 = f(x + 0.5 * dt_s * k1)
    k3 = f(x + 0.5 * dt_s * k2)
    k4 = f(x + dt_s * k3)
    return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

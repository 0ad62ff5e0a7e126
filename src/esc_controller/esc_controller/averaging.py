"""What the law does on average, and how to read the gradient its dither sees.

The law dC_L/dt = sqrt(omega) (a1 J sin(omega t + theta) + a2 cos(omega t + theta)) is, in the
Lie-bracket view (Duerr et al. 2013, Automatica 49:1538; Scheinker 2024 for a review), a fast
oscillation of C_L about a slowly moving mean C_L_bar:

- the dither: C_L swings by ``dither_amplitude`` = a2 / sqrt(omega) about C_L_bar, at a peak
  rate of ``dither_peak_rate`` = sqrt(omega) a2 (both O(1/sqrt(omega)) and O(sqrt(omega)));
- the drift: dC_L_bar/dt = (a1 a2 / 2) g, ``averaged_lift_rate``, where g is the in-phase part of
  J's response to the dither: dJ/dC_L for a static map, Re H(j omega) dJ/dC_L for a map seen
  through a linear lag H (``lag_in_phase_gain``); whatever omega and theta;
- the level term: the J-weighted dither integrates J's own level, not its gradient, into a
  bounded offset of mean a1 J cos(theta) / sqrt(omega) (``level_offset``); averaging lets it go
  only as omega grows, and a constant added to J moves it while the drift ignores it.

``demodulate`` measures g (and the quadrature part) from a flown J(t): the tool that tells
whether the dither of a climb sees the gradient that matters for it.
"""

from __future__ import annotations

import math

import numpy as np

from .law import FloatArray, dither_pair


def dither_amplitude(omega_radps: float | FloatArray, a2: float | FloatArray) -> FloatArray:
    """The swing of C_L about its mean under the dither alone: a2 / sqrt(omega) (1)."""
    return np.asarray(a2) / np.sqrt(omega_radps)


def dither_peak_rate(omega_radps: float | FloatArray, a2: float | FloatArray) -> FloatArray:
    """The dither's largest dC_L/dt: sqrt(omega) a2 (1/s)."""
    return np.sqrt(omega_radps) * np.asarray(a2)


def averaged_lift_rate(gradient: float | FloatArray, a1: float | FloatArray,
                       a2: float | FloatArray) -> FloatArray:
    """dC_L_bar/dt of the averaged law (1/s): (a1 a2 / 2) times the in-phase ``gradient`` of J
    the dither sees (units of J per unit C_L)."""
    return 0.5 * np.asarray(a1) * np.asarray(a2) * np.asarray(gradient)


def lag_in_phase_gain(omega_radps: float | FloatArray, tau_s: float | FloatArray) -> FloatArray:
    """Re H(j omega) of a first-order lag H = 1 / (1 + tau s): the share of a static gradient a
    dither at ``omega`` sees in phase through it, 1 / (1 + (omega tau)^2)."""
    return 1.0 / (1.0 + (np.asarray(omega_radps) * np.asarray(tau_s)) ** 2)


def level_offset(J_level: float | FloatArray, a1: float | FloatArray,
                 omega_radps: float | FloatArray, phase_deg: float = 0.0) -> FloatArray:
    """The mean C_L offset (1) the J-weighted dither makes of a steady level ``J_level``:
    sqrt(omega) a1 J integrates sin(omega t + theta) from 0 to a mean of a1 J cos(theta) /
    sqrt(omega)."""
    return (np.asarray(a1) * np.asarray(J_level) * math.cos(math.radians(phase_deg))
            / np.sqrt(omega_radps))


def demodulate(t_s: FloatArray, response: FloatArray, omega_radps: float,
               phase_deg: float = 0.0) -> tuple[float, float]:
    """(in-phase, quadrature) parts of ``response`` against the dither's C_L swing
    sin(omega t + theta) over the whole dither periods of ``t_s`` (all of it when shorter than
    one): response ~ I sin(omega t + theta) + Q cos(omega t + theta). A response lagging the
    swing by 90 deg has I = 0 and Q < 0. Divide by the swing's amplitude for a gradient."""
    t = np.asarray(t_s, dtype=np.float64)
    y = np.asarray(response, dtype=np.float64)
    span = t[-1] - t[0]
    period = 2.0 * math.pi / omega_radps
    if span > period:
        keep = t <= t[0] + period * math.floor(span / period + 1e-9)
        t, y = t[keep], y[keep]
        span = t[-1] - t[0]
    phase = omega_radps * t + math.radians(phase_deg)
    in_phase = 2.0 * float(np.trapezoid(y * np.sin(phase), t)) / span
    quadrature = 2.0 * float(np.trapezoid(y * np.cos(phase), t)) / span
    return in_phase, quadrature


def dither_turns(t_s: FloatArray | float, omega_radps: float | FloatArray) -> FloatArray:
    """How many dither periods have passed at time ``t_s``: omega t / (2 pi)."""
    return t_s * omega_radps / (2.0 * np.pi)


def demodulation_step(sums: tuple, J: FloatArray | float, t_s: FloatArray | float,
                      t_next_s: FloatArray | float, dt_s: float,
                      omega_radps: float | FloatArray,
                      phase_deg: float | FloatArray) -> tuple:
    """One command step of the running demodulation of J against the dither's C_L swing
    sin(omega t + theta), as the ESC's own J-weighted term weighs it.

    ``sums`` = (total, whole, whole_s, periods): the sum of J sin(omega t + theta) dt over the
    steps so far, its value and the time at the end of the last whole dither period, and the
    whole periods counted (all 0 at the start). The step from ``t_s`` to ``t_next_s`` adds
    J(t_s) sin(omega t_s + theta) dt_s (the command's sample, held over the step). Scalars
    or arrays alike (the batch engines run it per climb)."""
    total, whole, whole_s, periods = sums
    u21, _ = dither_pair(t_s, omega_radps, phase_deg)
    total = total + J * u21 * dt_s
    crossed = dither_turns(t_next_s, omega_radps) >= periods + 1.0
    return (total, np.where(crossed, total, whole), np.where(crossed, t_next_s, whole_s),
            np.where(crossed, periods + 1.0, periods))


def demodulated_in_phase(sums: tuple, t_f_s: FloatArray | float) -> FloatArray:
    """The in-phase part I of J (``demodulate``'s) from the running ``sums`` of a climb that
    lasted ``t_f_s``: 2 / T times the sum over the whole dither periods flown (over the whole
    climb when it is shorter than one period). Divide by the swing a2 / sqrt(omega) for the
    gradient the dither sees (units of J per unit C_L)."""
    total, whole, whole_s, _ = sums
    span = np.where(whole_s > 0.0, whole_s, t_f_s)
    return 2.0 * np.where(whole_s > 0.0, whole, total) / span


def trajectory_in_phase(t_s: FloatArray, J: FloatArray, dt_s: float, omega_radps: float,
                        phase_deg: float) -> float:
    """``demodulated_in_phase`` of one flown climb: its states' times ``t_s`` and the J
    answered at each (a non-finite J held at the last finite one, as the ESC holds it)."""
    held = np.asarray(J, dtype=np.float64).copy()
    last = 0.0
    for i, value in enumerate(held):
        last = value if math.isfinite(value) else last
        held[i] = last
    sums: tuple = (0.0, 0.0, 0.0, 0.0)
    for k in range(len(t_s) - 1):
        sums = tuple(float(v) for v in demodulation_step(
            sums, float(held[k]), float(t_s[k]), float(t_s[k + 1]), dt_s, omega_radps,
            phase_deg))
    return float(demodulated_in_phase(sums, float(t_s[-1])))

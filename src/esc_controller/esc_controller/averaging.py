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

from .law import FloatArray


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

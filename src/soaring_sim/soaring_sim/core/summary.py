"""The short summary of a climb, from its state stream (graph bag or in-process trajectory)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from soaring_sim.core.model import FloatArray


def climb_summary(*, t_s: FloatArray, E_J: FloatArray, C_L: FloatArray, n: FloatArray,
                  x_m: FloatArray, y_m: FloatArray) -> dict[str, Any]:
    """t_f, energy gain, C_L range, peak load factor, step count and distances travelled."""
    return {
        't_f_s': float(t_s[-1] - t_s[0]),
        'delta_E_J': float(E_J[-1] - E_J[0]),
        'CL_min': float(np.min(C_L)),
        'CL_max': float(np.max(C_L)),
        'n_max': float(np.max(n)),
        'steps': int(len(t_s) - 1),
        'across_wind_m': float(x_m[-1] - x_m[0]),
        'upwind_m': float(y_m[-1] - y_m[0]),
    }


def climb_summary_of(columns: Mapping[str, FloatArray]) -> dict[str, Any]:
    """climb_summary of named state columns (``t`` in s, then the /bird/state names)."""
    return climb_summary(t_s=columns['t'], E_J=columns['E'], C_L=columns['C_L'], n=columns['n'],
                         x_m=columns['x'], y_m=columns['y'])


def format_summary(summary: dict[str, Any]) -> str:
    """A few aligned lines for the terminal."""
    width = max(len(k) for k in summary)
    lines = []
    for key, value in summary.items():
        text = f'{value:.4g}' if isinstance(value, float) else str(value)
        lines.append(f'  {key:<{width}}  {text}')
    return '\n'.join(lines)

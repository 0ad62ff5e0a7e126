"""Figure of one climb: 3D path, total energy E(t) and lift coefficient C_L(t)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d.axes3d import Axes3D

from soaring_sim.core.model import FloatArray

MARGIN = 0.05
"""Room around the path on each axis, as a fraction of its largest extent."""


def equal_scale_3d(ax: Axes3D, x_m: FloatArray, y_m: FloatArray, z_m: FloatArray) -> None:
    """One metre is as long on every axis of ``ax``: each axis spans its data plus the same
    margin (MARGIN of the largest extent, so a flat direction keeps some depth), and the box
    takes the proportions of those spans."""
    data = [np.asarray(v, dtype=float) for v in (x_m, y_m, z_m)]
    lows = np.array([np.min(v) for v in data])
    highs = np.array([np.max(v) for v in data])
    pad = MARGIN * max(float(np.max(highs - lows)), 1.0)
    for set_lim, low, high in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), lows, highs,
                                  strict=True):
        set_lim(low - pad, high + pad)
    ax.set_box_aspect(tuple(highs - lows + 2 * pad), zoom=0.85)  # room for the labels
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))


def plot_climb(path: Path, *, title: str, t_s: FloatArray, x_m: FloatArray, y_m: FloatArray,
               z_m: FloatArray, E_J: FloatArray, C_L: FloatArray) -> Path:
    """Write a PNG with the path in 3D (wind toward -y; the three axes on one scale,
    ``equal_scale_3d``) beside E(t) and C_L(t)."""
    fig = Figure(figsize=(11, 4.5), constrained_layout=True)
    grid = fig.add_gridspec(2, 2, width_ratios=[1.2, 1])
    ax3d = fig.add_subplot(grid[:, 0], projection='3d')
    ax3d.plot(x_m, y_m, z_m, color='tab:blue')
    ax3d.scatter([x_m[0]], [y_m[0]], [z_m[0]], color='tab:green', label='start')
    ax3d.scatter([x_m[-1]], [y_m[-1]], [z_m[-1]], color='tab:red', label='end')
    ax3d.set_xlabel('x, across wind (m)')
    ax3d.set_ylabel('y, upwind (m)')
    ax3d.set_zlabel('z (m)')
    equal_scale_3d(ax3d, x_m, y_m, z_m)
    ax3d.set_title('path (equal scales)', fontsize=9)
    ax3d.legend(loc='upper left')
    ax_e = fig.add_subplot(grid[0, 1])
    ax_e.plot(t_s, E_J, color='tab:orange')
    ax_e.set_ylabel('E (J)')
    ax_e.set_title(f'energy gain {E_J[-1] - E_J[0]:.1f} J')
    ax_c = fig.add_subplot(grid[1, 1], sharex=ax_e)
    ax_c.plot(t_s, C_L, color='tab:purple')
    ax_c.set_ylabel('$C_L$')
    ax_c.set_xlabel('t (s)')
    for ax in (ax_e, ax_c):
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    return path

"""The figure of one flight of cycles: the whole path and its last cycles in 3-D on equal
scales; the energy at each cycle's start over the whole flight; and, over the last cycles, the
energy with the cycles' boundaries, C_L and the bank against time."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from soaring_sim.graph.climb_figure import equal_scale_3d
from soaring_sim.soar.record import FlownFlight

PATH_POINTS = 20000
"""A 3-D path is drawn through at most this many states (a 600 s flight has 480,000)."""
LAST_CYCLES_SHOWN = 3


def _path(ax, c: dict, span: slice, title: str) -> None:  # noqa: ANN001
    x, y, z = (c[k][span] for k in ('x', 'y', 'z'))
    every = max(1, len(x) // PATH_POINTS)
    ax.plot(x[::every], y[::every], z[::every], color='tab:blue', lw=0.6)
    ax.scatter([x[0]], [y[0]], [z[0]], color='tab:green', label='start')
    ax.scatter([x[-1]], [y[-1]], [z[-1]], color='tab:red', label='end')
    ax.set_xlabel('x, across wind (m)')
    ax.set_ylabel('y, upwind (m)')
    ax.set_zlabel('z (m)')
    equal_scale_3d(ax, x, y, z)
    ax.set_title(title, fontsize=9)


def plot_flight(path: Path, flight: FlownFlight, *, title: str) -> Figure:
    """Write the flight's figure to ``path`` (PNG) and return it."""
    c = flight.columns
    t = c['t']
    rows = flight.rows()
    shown = rows[-LAST_CYCLES_SHOWN - 1:-1] if len(rows) > LAST_CYCLES_SHOWN else rows
    first = int(np.searchsorted(t, shown[0]['t_start_s']))
    last = int(np.searchsorted(t, shown[-1]['t_end_s'], side='right'))
    span = slice(first, max(last, first + 2))
    fig = Figure(figsize=(16.5, 7.5), constrained_layout=True)
    grid = fig.add_gridspec(4, 3, width_ratios=[1, 1, 1.2], wspace=0.08)
    whole = fig.add_subplot(grid[:, 0], projection='3d')
    _path(whole, c, slice(None), 'the whole path (equal scales; the wind blows toward -y)')
    whole.legend(loc='upper left')
    zoom = fig.add_subplot(grid[:, 1], projection='3d')
    _path(zoom, c, span, f'cycles {shown[0]["cycle"]}-{shown[-1]["cycle"]} (equal scales)')
    complete = [r for r in rows if r['complete']]
    ax_c = fig.add_subplot(grid[0, 2])
    ax_c.plot([r['t_start_s'] for r in rows], [r['E_start_J'] for r in rows], '.-',
              color='tab:orange', ms=3, lw=0.8)
    ax_c.set_ylabel('E at a cycle\'s start (J)', fontsize=8)
    ax_c.set_title(f'{len(complete)} cycles complete, energy gain '
                   f'{c["E"][-1] - c["E"][0]:+.0f} J over the flight', fontsize=10)
    ax_e = fig.add_subplot(grid[1, 2])
    ts = t[span]
    ax_e.plot(ts, c['E'][span], color='tab:orange', lw=0.8)
    ax_e.set_ylabel('E (J)')
    ax_l = fig.add_subplot(grid[2, 2], sharex=ax_e)
    ax_l.plot(ts, c['C_L'][span], color='tab:purple', lw=0.8)
    ax_l.set_ylabel('$C_L$')
    ax_p = fig.add_subplot(grid[3, 2], sharex=ax_e)
    ax_p.plot(ts, np.degrees(c['phi'][span]), color='tab:green', lw=0.8, label='bank')
    ax_p.plot(ts, np.degrees(flight.phi_target[span]), color='black', lw=0.5, ls='--',
              label='guidance target')
    ax_p.set_ylabel('bank (deg)')
    ax_p.set_xlabel('t (s)')
    ax_p.legend(loc='lower right', fontsize=8, ncols=2)
    for ax in (ax_e, ax_l, ax_p):
        for r in shown[1:]:
            ax.axvline(r['t_start_s'], color='0.6', lw=0.6, ls=':', zorder=0)
    ax_e.set_title('the cycles drawn at the middle (dotted: where each begins)', fontsize=9)
    for ax in (ax_c, ax_e, ax_l, ax_p):
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    return fig

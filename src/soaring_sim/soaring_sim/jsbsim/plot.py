"""The comparison figure: the same climb flown by the point mass and by the JSBSim aircraft."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from soaring_sim.core.climb import Trajectory
from soaring_sim.jsbsim.compare import inner_loop_of

PANELS = [('t (s)', 'E - E0 (J)'), ('t (s)', 'C_L: target (dashed), flown'),
          ('t (s)', 'alpha, elevator (deg)'), ('t (s)', 'load factor n'),
          ('y upwind (m)', 'z (m)'), ('x across wind (m)', 'y upwind (m)')]


def plot_comparison(flights: dict[str, Trajectory], path: Path) -> Path:
    """Energy, C_L target against flown, alpha and elevator, load factor, and the path."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(11, 10))
    for name, tr in flights.items():
        inner, t = inner_loop_of(tr), tr.t_s
        E = tr.column('E')
        axes[0, 0].plot(t, E - E[0], label=name)
        line, = axes[0, 1].plot(t, inner['C_L_target'], '--', label=f'{name} target')
        axes[0, 1].plot(t, inner['C_L_flown'], color=line.get_color(), label=f'{name} flown')
        if 'alpha_rad' in inner:
            axes[1, 0].plot(t, np.degrees(inner['alpha_rad']), label=f'{name} alpha')
            axes[1, 0].plot(t, np.degrees(inner['elevator_rad']), label=f'{name} elevator')
        axes[1, 1].plot(t, tr.column('n'), label=name)
        axes[2, 0].plot(tr.x[:, 1], tr.x[:, 2], label=name)
        axes[2, 1].plot(tr.x[:, 0], tr.x[:, 1], label=name)
    for ax, (x_label, y_label) in zip(axes.flat, PANELS, strict=True):
        ax.set_xlabel(x_label)
        ax.set_ylabel(y_label)
        ax.grid(True)
        ax.legend(fontsize=7)
    fig.suptitle('The same climb and ESC: point mass against JSBSim')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path

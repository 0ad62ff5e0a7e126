"""The comparison figure: the same climb flown by the point mass and by the JSBSim aircraft;
the energy panel shows each vehicle's three flights (ESC, dither alone, constant C_L), the
others the ESC flights."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from soaring_sim.core.ablation import PART_LABELS
from soaring_sim.jsbsim.compare import Flights, inner_loop_of

PANELS = [('t (s)', 'E - E0 (J)'), ('t (s)', 'C_L: target (dashed), flown'),
          ('t (s)', 'alpha, elevator (deg)'), ('t (s)', 'load factor n'),
          ('y upwind (m)', 'z (m)'), ('x across wind (m)', 'y upwind (m)')]
PART_STYLES = {'esc': '-', 'dither': '--', 'constant': ':'}
"""Line style of each part's energy curve."""


def plot_comparison(flights: Flights, path: Path) -> Path:
    """Energy of all flights; C_L target against flown, alpha and elevator, load factor, and
    the path of the ESC flights."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(11, 10))
    for colour, (name, parts) in zip(('tab:blue', 'tab:orange'), flights.items(), strict=False):
        for part, tr in parts.items():
            E = tr.column('E')
            axes[0, 0].plot(tr.t_s, E - E[0], PART_STYLES[part], color=colour,
                            label=f'{name} {PART_LABELS[part]}: {E[-1] - E[0]:.1f} J')
        tr = parts['esc']
        inner, t = inner_loop_of(tr), tr.t_s
        axes[0, 1].plot(t, inner['C_L_target'], '--', color=colour, label=f'{name} target')
        axes[0, 1].plot(t, inner['C_L_flown'], color=colour, label=f'{name} flown')
        if 'alpha_rad' in inner:
            axes[1, 0].plot(t, np.degrees(inner['alpha_rad']), label=f'{name} alpha')
            axes[1, 0].plot(t, np.degrees(inner['elevator_rad']), label=f'{name} elevator')
        axes[1, 1].plot(t, tr.column('n'), color=colour, label=name)
        axes[2, 0].plot(tr.x[:, 1], tr.x[:, 2], color=colour, label=name)
        axes[2, 1].plot(tr.x[:, 0], tr.x[:, 1], color=colour, label=name)
    for ax, (x_label, y_label) in zip(axes.flat, PANELS, strict=True):
        ax.set_xlabel(x_label)
        ax.set_ylabel(y_label)
        ax.grid(True)
        ax.legend(fontsize=7)
    axes[0, 0].set_title('ESC (solid), dither alone (dashed), constant C_L (dotted)',
                         fontsize=9)
    fig.suptitle('The same climb and ESC: point mass against JSBSim (other panels: the ESC '
                 'flights)')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path

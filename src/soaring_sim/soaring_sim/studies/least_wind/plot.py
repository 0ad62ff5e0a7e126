"""least_wind.png: per species, how long each controller's flight held and its energy per
cycle against VW_ref, the optimum's least wind marked."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from soaring_sim.figures import ABLATION_STYLES, fit_lines, mark_clipped

CONTROLLER_STYLES = {**ABLATION_STYLES, 'roll-esc': '-.', 'both': (0, (6, 1, 1, 1)),
                     'schedule': (0, (1, 3))}
CONTROLLER_COLORS = {'constant': 'tab:blue', 'esc': 'tab:red', 'dither': 'tab:orange',
                     'roll-esc': 'tab:green', 'both': 'tab:purple', 'schedule': 'tab:gray'}
ENERGY_LIMITS_J = (-150.0, 25.0)


def plot_least_wind(path: Path, rows: Sequence[dict[str, Any]], table: Sequence[dict[str, Any]],
                    *, horizon_s: float) -> Figure:
    """Write the figure to ``path`` from the flown ``rows`` (scan and bisection) and the
    least-wind ``table``; return it."""
    species = list(dict.fromkeys(r['species'] for r in rows))
    controllers = list(dict.fromkeys(r['controller'] for r in rows))
    fig = Figure(figsize=(4.6 * len(species), 7.0), constrained_layout=True)
    axes = fig.subplots(2, len(species), squeeze=False, sharex='col')
    for j, s in enumerate(species):
        ax_t, ax_e = axes[0, j], axes[1, j]
        for c in controllers:
            mine = sorted((r for r in rows if (r['species'], r['controller']) == (s, c)),
                          key=lambda r: r['VW_ref_mps'])
            v = np.array([r['VW_ref_mps'] for r in mine])
            style = {'color': CONTROLLER_COLORS.get(c, 'black'),
                     'ls': CONTROLLER_STYLES.get(c, '-'), 'lw': 1.2}
            ax_t.plot(v, [r['t_f_s'] for r in mine], label=c, **style)
            energy = np.array([r['dE_per_cycle_J'] for r in mine], dtype=float)
            ax_e.plot(v, energy, **style)
            ax_e.set_ylim(*ENERGY_LIMITS_J)
            mark_clipped(ax_e, v[np.isfinite(energy)], energy[np.isfinite(energy)],
                         color=style['color'])
        optimum = next(r for r in table if r['species'] == s)
        for ax in (ax_t, ax_e):
            ax.axvline(optimum['optimum_VW_ref_mps'], color='black', lw=1.0)
            ax.axvline(optimum['optimum_fixed_CL_VW_ref_mps'], color='black', lw=1.0, ls='--')
            ax.grid(alpha=0.3)
        for r in (r for r in table if r['species'] == s and r['least_VW_ref_mps'] is not None):
            ax_t.plot([r['least_VW_ref_mps']], [horizon_s], marker='o', ms=5,
                      color=CONTROLLER_COLORS.get(r['controller'], 'black'))
        ax_t.set_title(f'{s}: optimum {optimum["optimum_VW_ref_mps"]:.2f} m/s (solid),\n'
                       f'C_L held {optimum["optimum_fixed_CL_VW_ref_mps"]:.2f} (dashed)',
                       fontsize=9)
        ax_t.set_ylabel('flight held (s)')
        ax_e.set_ylabel('energy per cycle, last 10 (J)')
        ax_e.set_xlabel('$V_{W,ref}$ (m/s)')
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc='outside lower center', ncols=min(len(labels), 3), fontsize=9,
               title=f'controller (a dot at {horizon_s:g} s: its least wind)', title_fontsize=9)
    fig.suptitle(fit_lines('The least wind that sustains soaring: each controller against the '
                           'periodic optimum (triangles: beyond the axis)',
                           fig.get_figwidth(), 11.0), fontsize=11)
    fig.savefig(path, dpi=110)
    return fig

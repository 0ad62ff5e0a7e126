"""The Fig. 2 (a-f) layout: 3D paths per species on top, total energy E(t) below.

Each species has its own colour family; J_edot runs take the darker shades and J_Wdot runs the
lighter ones, and within each the shade deepens with the roll angle.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from soaring_sim.core.ablation import Adaptation  # noqa: E402
from soaring_sim.core.config import ClimbConfig  # noqa: E402
from soaring_sim.studies.fig2.study import Fig2Run  # noqa: E402

SPECIES_COLORMAPS = {'WAN': 'Blues', 'BBA': 'Greens', 'GHA': 'Oranges'}
SHADE_RANGE = {'edot': (0.65, 1.0), 'wdot': (0.3, 0.6)}
OBJECTIVE_LABEL = {'edot': r'$J_{\dot e}$', 'wdot': r'$J_{\dot W}$'}


def _shade(run: Fig2Run, phis: Sequence[float]) -> tuple[float, float, float, float]:
    lo, hi = SHADE_RANGE[run.config.objective]
    rank = sorted(phis).index(run.config.phi_deg)
    level = lo + (hi - lo) * (rank / max(1, len(phis) - 1))
    cmap = plt.get_cmap(SPECIES_COLORMAPS.get(run.config.species, 'Greys'))
    return cmap(level)


def plot_fig2(runs: Sequence[Fig2Run], path: Path) -> Path:
    """Write the figure; one column per species in the order first flown."""
    species = list(dict.fromkeys(run.config.species for run in runs))
    fig = plt.figure(figsize=(5.2 * len(species), 9.0), constrained_layout=True)
    grid = fig.add_gridspec(2, len(species), height_ratios=[1.5, 1])
    letters = 'abcdefghi'
    for col, name in enumerate(species):
        mine = [r for r in runs if r.config.species == name]
        phis = sorted({r.config.phi_deg for r in mine})
        ax3d = fig.add_subplot(grid[0, col], projection='3d')
        ax_e = fig.add_subplot(grid[1, col])
        for run in mine:
            c = run.columns
            color = _shade(run, phis)
            label = f'{OBJECTIVE_LABEL[run.config.objective]}, $\\phi$={run.config.phi_deg:g}°'
            ax3d.plot(c['x'], c['y'], c['z'], color=color, lw=1.4)
            ax_e.plot(c['t'], c['E'], color=color, lw=1.4, label=label)
        ax3d.set_title(f'({letters[col]}) {name}')
        ax3d.set_xlabel('x, across wind (m)')
        ax3d.set_ylabel('y, upwind (m)')
        ax3d.set_zlabel('z (m)')
        ax3d.view_init(elev=22, azim=-125)
        gains = [r.columns['E'][-1] - r.columns['E'][0] for r in mine]
        ax_e.set_title(f'({letters[len(species) + col]}) {name}: '
                       f'$\\Delta E$ {np.min(gains):.0f}-{np.max(gains):.0f} J')
        ax_e.set_xlabel('t (s)')
        ax_e.set_ylabel('E (J)')
        ax_e.grid(alpha=0.3)
        ax_e.legend(fontsize=7, ncol=2, loc='lower right')
    fig.suptitle('Windward climbs under one ESC tuning (darker: J_edot, lighter: J_Wdot)')
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_fig2_adaptation(configs: Sequence[ClimbConfig], tests: Sequence[Adaptation],
                         path: Path) -> Path:
    """delta_E against C_L0 per species (columns) and objective (rows): the ESC solid, its
    dither alone dotted, constant C_L dashed (black, once per panel), shade by roll angle."""
    species = list(dict.fromkeys(c.species for c in configs))
    objectives = list(dict.fromkeys(c.objective for c in configs))
    fig, axes = plt.subplots(len(objectives), len(species), squeeze=False,
                             figsize=(5.0 * len(species), 4.0 * len(objectives)),
                             constrained_layout=True)
    for r, objective in enumerate(objectives):
        for c, name in enumerate(species):
            ax = axes[r, c]
            mine = [(cf, t) for cf, t in zip(configs, tests, strict=True)
                    if cf.species == name and cf.objective == objective]
            phis = [cf.phi_deg for cf, _ in mine]
            cmap = plt.get_cmap(SPECIES_COLORMAPS.get(name, 'Greys'))
            low = 0.0
            for cf, test in mine:
                rank = sorted(phis).index(cf.phi_deg) / max(1, len(phis) - 1)
                color = cmap(0.45 + 0.55 * rank)
                ax.plot(test.CL0, test.esc_J, 'o-', color=color,
                        label=f'phi {cf.phi_deg:g}: ratio {test.ratio:.2f}')
                ax.plot(test.CL0, test.dither_J, ':', color=color)
                ax.plot(test.CL0, test.constant_J, '--', color='k', lw=0.8, alpha=0.5)
                low = min(low, float(np.min(test.esc_J)))
            ax.set_ylim(max(low - 10.0, -150.0), None)
            ax.set_title(f'{name} {OBJECTIVE_LABEL[objective]}: ESC (solid), dither alone '
                         '(dotted), constant C_L (dashed)', fontsize=9)
            ax.set_xlabel('C_L0')
            ax.set_ylabel('delta_E (J)')
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    fig.suptitle('Adaptation: each Fig. 2 climb from C_L0 = 0.5 ... 1.5')
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path

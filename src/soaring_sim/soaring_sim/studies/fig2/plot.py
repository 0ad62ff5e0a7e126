"""The Fig. 2 (a-f) layout: 3D paths per species on top, total energy E(t) below.

Each species has its own colour family whose shade deepens with the roll angle (the same shades
for both objectives); the line style tells the objective: J_edot solid, J_Wdot dashed. The 3D
panels name each roll angle at the end of its path.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from soaring_sim.core.adaptation import Adaptation
from soaring_sim.core.config import ClimbConfig
from soaring_sim.figures import ABLATION_STYLES, ABLATION_TEXT, fit_lines, mark_clipped
from soaring_sim.studies.fig2.study import Fig2Run

SPECIES_COLORMAPS = {'WAN': 'Blues', 'BBA': 'Greens', 'GHA': 'Oranges'}
SHADE_RANGE = (0.4, 1.0)
"""Colormap levels of the smallest and the largest roll angle."""
OBJECTIVE_STYLE = {'edot': '-', 'wdot': '--'}
OBJECTIVE_LABEL = {'edot': r'$J_{\dot e}$', 'wdot': r'$J_{\dot W}$'}
ADAPTATION_FLOOR_J = -150.0
"""The adaptation panels' lowest y: a climb from a poor C_L0 can lose over a thousand joules,
which would flatten the rest; such values are marked on the axis edge."""

Color = tuple[float, float, float, float]


def _shade(species: str, phi: float, phis: Sequence[float]) -> Color:
    """The colour of roll angle ``phi`` among ``phis`` in the colour family of ``species``."""
    lo, hi = SHADE_RANGE
    level = lo + (hi - lo) * (sorted(phis).index(phi) / max(1, len(phis) - 1))
    return colormaps[SPECIES_COLORMAPS.get(species, 'Greys')](level)


def _legend_handles(species: str, phis: Sequence[float],
                    objectives: Sequence[str]) -> list[Line2D]:
    """One entry per roll angle (its shade) and one per objective (its line style)."""
    handles = [Line2D([], [], color=_shade(species, p, phis), lw=2.5, label=f'$\\phi$ = {p:g}°')
               for p in phis]
    handles += [Line2D([], [], color='0.3', ls=OBJECTIVE_STYLE[o], lw=1.4,
                       label=f'{OBJECTIVE_LABEL[o]} ({"solid" if o == "edot" else "dashed"})')
                for o in objectives]
    return handles


def plot_fig2(runs: Sequence[Fig2Run], path: Path) -> Path:
    """Write the figure; one column per species in the order first flown. Shade: roll angle
    (also written at the end of each path in 3D); line style: objective."""
    species = list(dict.fromkeys(run.config.species for run in runs))
    fig = Figure(figsize=(5.2 * len(species), 9.0), constrained_layout=True)
    grid = fig.add_gridspec(2, len(species), height_ratios=[1.5, 1])
    letters = 'abcdefghi'
    for col, name in enumerate(species):
        mine = [r for r in runs if r.config.species == name]
        phis = sorted({r.config.phi_deg for r in mine})
        objectives = list(dict.fromkeys(r.config.objective for r in mine))
        ax3d = fig.add_subplot(grid[0, col], projection='3d')
        ax_e = fig.add_subplot(grid[1, col])
        named: set[float] = set()
        for run in mine:
            c = run.columns
            phi = run.config.phi_deg
            style = {'color': _shade(name, phi, phis), 'lw': 1.4,
                     'ls': OBJECTIVE_STYLE[run.config.objective]}
            ax3d.plot(c['x'], c['y'], c['z'], **style)
            ax_e.plot(c['t'], c['E'], **style)
            if phi not in named:  # name the bank once, just above the path's end
                named.add(phi)
                lift = 0.06 * float(np.ptp(c['z']))
                ax3d.text(c['x'][-1], c['y'][-1], c['z'][-1] + lift, f'{phi:g}°', fontsize=8,
                          color='0.15', ha='center', va='bottom')
        ax3d.set_title(f'({letters[col]}) {name}')
        ax3d.set_xlabel('x, across wind (m)')
        ax3d.set_ylabel('y, upwind (m)')
        ax3d.zaxis.set_rotate_label(False)  # else mplot3d turns it upside down at this view
        ax3d.set_zlabel('z (m)', rotation=90)
        ax3d.view_init(elev=22, azim=-125)
        gains = [r.columns['E'][-1] - r.columns['E'][0] for r in mine]
        ax_e.set_title(f'({letters[len(species) + col]}) {name}: '
                       f'$\\Delta E$ {np.min(gains):.0f}-{np.max(gains):.0f} J')
        ax_e.set_xlabel('t (s)')
        ax_e.set_ylabel('E (J)')
        ax_e.grid(alpha=0.3)
        ax_e.legend(handles=_legend_handles(name, phis, objectives), fontsize=7, ncol=2,
                    loc='lower right', title='shade: roll angle; line: objective',
                    title_fontsize=7)
    # two lines: one species' column is narrower than the whole key on one line
    fig.suptitle('Windward climbs under one ESC tuning\n(shade: roll angle $\\phi$; '
                 'solid: $J_{\\dot e}$, dashed: $J_{\\dot W}$)')
    fig.savefig(path, dpi=120)
    return path


def plot_fig2_adaptation(configs: Sequence[ClimbConfig], tests: Sequence[Adaptation],
                         path: Path) -> Path:
    """delta_E against C_L0 per species (columns) and objective (rows), each part of the
    ablation in its line style (soaring_sim.figures: the ESC solid, its dither alone dotted,
    constant C_L dashed), each in the shade of its roll angle; each panel's y range holds its
    ESC and dither-alone gains (down to ADAPTATION_FLOOR_J at most), constant-C_L gains below
    it (a poor start flown without the ESC falls hundreds of joules) marked on its edge."""
    species = list(dict.fromkeys(c.species for c in configs))
    objectives = list(dict.fromkeys(c.objective for c in configs))
    fig = Figure(figsize=(5.0 * len(species), 4.0 * len(objectives)), constrained_layout=True)
    axes = fig.subplots(len(objectives), len(species), squeeze=False)
    clipped = 0
    for r, objective in enumerate(objectives):
        for c, name in enumerate(species):
            ax = axes[r, c]
            mine = [(cf, t) for cf, t in zip(configs, tests, strict=True)
                    if cf.species == name and cf.objective == objective]
            phis = sorted(cf.phi_deg for cf, _ in mine)
            cmap = colormaps[SPECIES_COLORMAPS.get(name, 'Greys')]
            series = []
            for cf, test in mine:
                color = cmap(0.45 + 0.55 * phis.index(cf.phi_deg) / max(1, len(phis) - 1))
                for part, J in (('esc', test.esc_J), ('dither', test.dither_J),
                                ('constant', test.constant_J)):
                    extra = {'marker': 'o', 'label': f'phi {cf.phi_deg:g}: ratio '
                             f'{test.ratio():.2f}'} if part == 'esc' else {'lw': 1.0}
                    ax.plot(test.CL0, J, ABLATION_STYLES[part], color=color, **extra)
                    series.append((test.CL0, np.asarray(J, dtype=float), color, part))
            ax.set_ylim(*_adaptation_range([J for _, J, _, part in series if part != 'constant']))
            clipped += sum(mark_clipped(ax, x, J, color=color) for x, J, color, _ in series)
            ax.set_title(f'{name} {OBJECTIVE_LABEL[objective]}', fontsize=10)
            ax.set_xlabel('$C_{L0}$')
            ax.set_ylabel(r'$\Delta E$ (J)')
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7, loc='lower right')
    note = f'; triangles: {clipped} values below the axis' if clipped else ''
    fig.suptitle(fit_lines('Adaptation: each Fig. 2 climb from $C_{L0}$ = 0.5 ... 1.5\n'
                           f'({ABLATION_TEXT}; shade: roll angle{note})',
                           fig.get_figwidth()))
    fig.savefig(path, dpi=100)
    return path


def _adaptation_range(series: Sequence[np.ndarray]) -> tuple[float, float]:
    """A panel's y range: ``series``, with 6% head room, down to ADAPTATION_FLOOR_J at most."""
    values = np.concatenate([J[np.isfinite(J)] for J in series])
    bottom = max(float(values.min()), ADAPTATION_FLOOR_J)
    top = float(values.max())
    pad = 0.06 * max(top - bottom, 1.0)
    return max(bottom - pad, ADAPTATION_FLOOR_J), top + pad

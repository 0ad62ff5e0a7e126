"""The cycle-scale ESC study's figures: learning curves, the maps with the ESC's paths, and
the change of the wind."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib import colormaps
from matplotlib.figure import Figure


def plot_learning(path: Path, report: dict[str, Any]) -> None:
    """Per species: energy at each cycle's start, the C_L estimate and the top bank estimate
    against the cycle, one line per start and phase (colour: the start), the grid's best as a
    dashed line."""
    species = list(report['species'])
    fig = Figure(figsize=(5.2 * len(species), 9.5))
    axes = fig.subplots(3, len(species), squeeze=False, sharex=True)
    for col, s in enumerate(species):
        entry = report['species'][s]
        CL_best, bank_best, E_best = entry['grid']['best']
        starts = list(dict.fromkeys((r['start_CL'], r['start_bank_deg'])
                                    for r in entry['adaptation']))
        colours = colormaps['viridis'](np.linspace(0, 0.9, len(starts)))
        for r in entry['adaptation']:
            c = colours[starts.index((r['start_CL'], r['start_bank_deg']))]
            style = '-' if r['sustains'] else ':'
            axes[0, col].plot(r['energy_J'], style, color=c, lw=0.8, alpha=0.8)
            axes[1, col].plot(r['CL_hat'], style, color=c, lw=0.8, alpha=0.8)
            axes[2, col].plot(r['bank_hat_deg'], style, color=c, lw=0.8, alpha=0.8)
        for j, start in enumerate(starts):
            axes[1, col].plot([], [], color=colours[j],
                              label=f'start {start[0]:g} / {start[1]:g} deg')
        axes[0, col].axhline(E_best, color='k', ls='--', lw=1, label='grid best, held')
        axes[1, col].axhline(CL_best, color='k', ls='--', lw=1)
        axes[2, col].axhline(bank_best, color='k', ls='--', lw=1)
        axes[0, col].set_title(f'{s}: the cycle ESC from poor starts, every phase')
        axes[0, col].set_ylabel('E at the cycle\'s start (J)')
        axes[1, col].set_ylabel('C_L estimate')
        axes[2, col].set_ylabel('top bank estimate (deg)')
        axes[2, col].set_xlabel('cycle')
        axes[0, col].legend(loc='lower right', fontsize=8)
        axes[1, col].legend(loc='upper right', fontsize=7)
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
    fig.text(0.5, 0.005, 'dotted: the flight struck the sea', ha='center', fontsize=8)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    fig.savefig(path, dpi=110)


def plot_maps(path: Path, report: dict[str, Any]) -> None:
    """Per species: the held flights' settled energy on the grid (blank: does not sustain),
    the grid's best, and the ESC's estimates cycle by cycle from each start (phase 0)."""
    species = list(report['species'])
    fig = Figure(figsize=(5.5 * len(species), 4.8))
    axes = fig.subplots(1, len(species), squeeze=False)
    for col, s in enumerate(species):
        ax = axes[0, col]
        g = report['species'][s]['grid']
        E = np.array(g['energy_J'], dtype=float)
        mesh = ax.pcolormesh(g['bank_axis_deg'], g['CL_axis'], E, shading='nearest',
                             cmap='magma')
        fig.colorbar(mesh, ax=ax, label='settled energy, held (J)')
        CL_best, bank_best, _ = g['best']
        ax.plot(bank_best, CL_best, 'c*', ms=14, label='grid best')
        first = True
        for r in report['species'][s]['adaptation']:
            if r['phase_deg'] != report['plan']['phases_deg'][0]:
                continue
            ax.plot(r['bank_hat_deg'], r['CL_hat'], 'w-', lw=0.9,
                    label='the ESC\'s path (phase 0)' if first else None)
            ax.plot(r['bank_hat_deg'][-1], r['CL_hat'][-1], 'wo', ms=4)
            first = False
        ax.set_xlabel('top bank (deg)')
        ax.set_ylabel('held C_L')
        ax.set_title(f'{s}: the map held from the start, and where the ESC goes')
        ax.legend(loc='lower left', fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def plot_wind(path: Path, wind: dict[str, Any]) -> None:
    """Energy at each cycle's start through the wind's step and ramp: the ESC at each phase,
    the old best held, the new wind's best held as a line."""
    fig = Figure(figsize=(12, 4.5))
    axes = fig.subplots(1, 2, squeeze=False)
    for ax, (kind, v) in zip(axes[0], wind['kinds'].items(), strict=True):
        for r in v['rows']:
            ax.plot(r['energy_J'], lw=0.8, label=f'ESC, phase {r["phase_deg"]:g}'
                    + ('' if r['end_reason'] == 'time_limit' else f' ({r["end_reason"]})'))
        ax.plot(v['rows'][0]['held_energy_J'], 'k-', lw=1.4, label='old best, held')
        ax.axhline(v['E_best_after_J'], color='k', ls='--', lw=1, label='new wind\'s best, held')
        if v['rows'][0]['change_cycle'] is not None:
            ax.axvline(v['rows'][0]['change_cycle'], color='grey', ls=':', lw=1)
        ax.set_title(f'VW_ref {wind["VW_before_mps"]:g} -> {wind["VW_after_mps"]:g} m/s, '
                     f'{kind} at {wind["change_s"]:.0f} s')
        ax.set_xlabel('cycle')
        ax.set_ylabel('E at the cycle\'s start (J)')
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)

"""The seeking study's figures: maps over (a1, a2) at several omega, every tuning's energy
against its feedback share and its adaptation, J's response to the dither against omega, and
the featured climb from every C_L0."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from soaring_sim.core.ablation import DEFAULT_FLOORS, Adaptation, Floors
from soaring_sim.studies.seeking.response import ClimbGradient, Response
from soaring_sim.studies.seeking.study import OBJECTIVES, Study, measures

if TYPE_CHECKING:
    from matplotlib.figure import Figure

MAP_OMEGAS = (1.0, 2.83, 4.0, 8.0, 32.0)
"""Dither frequencies of the maps (the nearest grid values)."""
J_NAME = {'edot': 'J_edot', 'wdot': 'J_Wdot'}
J_UNIT = {'edot': 'm/s', 'wdot': 'm/s^2'}


def _figure(**kwargs: Any) -> Figure:
    """A matplotlib Figure for a file (the Agg canvas, no pyplot, the caller's backend kept);
    matplotlib loads only when a figure is drawn."""
    from matplotlib.figure import Figure
    return Figure(constrained_layout=True, **kwargs)


def _nearest(values: Sequence[float], targets: Sequence[float]) -> list[float]:
    chosen = []
    for target in targets:
        value = min(values, key=lambda v: abs(math.log(v / target)))
        if value not in chosen:
            chosen.append(value)
    return chosen


def plot_maps(study: Study, objective: str, path: Path, floors: Floors = DEFAULT_FLOORS,
              omegas: Sequence[float] = MAP_OMEGAS) -> Path:
    """delta_E at the Fig. 2 state, the feedback share there and from C_L0 = 0.5, over
    (a1, a2), one column per omega; seeking tunings ringed."""
    from matplotlib.colors import SymLogNorm, TwoSlopeNorm
    m = measures(study, objective, floors)
    f = study.featured
    a1s = np.array(study.axes['a1'].values)
    a2s = np.array(study.axes['a2'].values)
    chosen = _nearest(study.axes['omega_radps'].values, omegas)
    fig = _figure(figsize=(3.3 * len(chosen), 9.0))
    axes = fig.subplots(3, len(chosen), squeeze=False)
    panels = (('delta_E (J) at the Fig. 2 state', m.delta_E_J[:, f], 'viridis', None),
              ('feedback share at the Fig. 2 state', m.share[:, f], 'RdBu', 'share'),
              ('feedback share from C_L0 = 0.5', m.poor_share[:, f], 'RdBu', 'share'))
    for row, (title, values, cmap, kind) in enumerate(panels):
        finite = values[np.isfinite(values)]
        if kind == 'share':
            norm = SymLogNorm(linthresh=0.1, vmin=-10.0, vmax=10.0)
        else:
            norm = TwoSlopeNorm(vcenter=0.0, vmin=min(-1.0, float(np.percentile(finite, 2))),
                                vmax=max(1.0, float(finite.max())))
        for col, omega in enumerate(chosen):
            ax = axes[row, col]
            grid = np.full((len(a2s), len(a1s)), np.nan)
            ringed: dict[bool, list[tuple[float, float]]] = {True: [], False: []}
            for i in np.flatnonzero(np.isclose(study.tunings[:, 0], omega)):
                j = int(np.argmin(np.abs(np.log(a1s / study.tunings[i, 1]))))
                k = int(np.argmin(np.abs(np.log(a2s / study.tunings[i, 2]))))
                grid[k, j] = values[i]
                if m.floored[i, f]:
                    ringed[bool(m.seeks[i, f])].append((a1s[j], a2s[k]))
            mesh = ax.pcolormesh(_edges(a1s), _edges(a2s), grid, cmap=cmap, norm=norm)
            for seeks, points in ringed.items():
                if points:
                    ax.scatter([p[0] for p in points], [p[1] for p in points], s=22,
                               facecolors='none', edgecolors='k' if seeks else '0.55',
                               lw=1.0)
            ax.set_xscale('log')
            ax.set_yscale('log')
            ax.set_title(f'omega {omega:.3g} rad/s', fontsize=9)
            ax.set_xlabel(f'a1 (1/({J_UNIT[objective]}))')
            if col == 0:
                ax.set_ylabel(f'{title}\na2')
        fig.colorbar(mesh, ax=axes[row, :].tolist(), shrink=0.85)
    fig.suptitle(f'{J_NAME[objective]}, featured climb (WAN, phi = 10 deg): rings seek '
                 f'(adaptation >= {floors.adaptation_floor:g}, share from C_L0 0.5 >= '
                 f'{floors.share_floor:+.0%}, dither swing a2/sqrt(omega) <= '
                 f'{floors.dither_swing_max:g}); grey rings pass the two floors with a larger '
                 'swing')
    fig.savefig(path, dpi=100)
    return path


def _edges(values: np.ndarray) -> np.ndarray:
    """Cell edges of log-spaced centres."""
    logs = np.log(values)
    half = np.diff(logs) / 2 if len(values) > 1 else np.array([0.35])
    inner = logs[:-1] + half
    return np.exp(np.concatenate([[logs[0] - half[0]], inner, [logs[-1] + half[-1]]]))


def plot_scatter(study: Study, path: Path, floors: Floors = DEFAULT_FLOORS,
                 marks: Mapping[str, Mapping[str, float]] | None = None) -> Path:
    """Per objective: delta_E at the Fig. 2 state against the feedback share there, and the
    adaptation ratio against delta_E; colour = omega, black rings = seeks; ``marks`` names
    tunings to point at (label -> gains)."""
    from matplotlib.colors import LogNorm
    f = study.featured
    fig = _figure(figsize=(12, 9))
    axes = fig.subplots(2, 2)
    omega = study.tunings[:, 0]
    for row, objective in enumerate(OBJECTIVES):
        m = measures(study, objective, floors)
        keep = m.complete[:, f]
        share = np.clip(m.share[:, f], -10, 10)
        ratio = np.clip(m.ratio[:, f], -2, 1)
        for ax, (x, y, xlabel, ylabel) in zip(axes[row], (
                (share, m.delta_E_J[:, f], 'feedback share at the Fig. 2 state (symlog, '
                 'clipped to +-10)', 'delta_E (J) at the Fig. 2 state'),
                (m.delta_E_J[:, f], ratio, 'delta_E (J) at the Fig. 2 state',
                 'adaptation ratio, worst / best over C_L0 0.5-1.5 (clipped at -2)')), strict=True):
            points = ax.scatter(x[keep], y[keep], c=omega[keep], s=6, cmap='plasma',
                                norm=LogNorm(vmin=omega.min(), vmax=omega.max()))
            seek = keep & m.seeks[:, f]
            wide = keep & m.floored[:, f] & ~m.seeks[:, f]
            ax.scatter(x[seek], y[seek], s=40, facecolors='none', edgecolors='k', lw=1.0,
                       label=f'seeks ({int(seek.sum())})')
            ax.scatter(x[wide], y[wide], s=40, facecolors='none', edgecolors='0.55', lw=1.0,
                       label=f'both floors, swing > {floors.dither_swing_max:g} '
                             f'({int(wide.sum())})')
            for label, gains in (marks or {}).items():
                i = _index_of(study, gains)
                if i is not None:
                    ax.annotate(label, (x[i], y[i]), fontsize=8, xytext=(6, 6),
                                textcoords='offset points', arrowprops={'arrowstyle': '-'})
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3)
            ax.set_title(f'{J_NAME[objective]}: {int(keep.sum())} complete featured climbs')
            ax.legend(fontsize=8, loc='lower left')
        if row == 0:
            fig.colorbar(points, ax=axes[:, 1].tolist(), label='omega (rad/s)', shrink=0.6)
        axes[row, 1].axhline(floors.adaptation_floor, color='k', lw=0.8, ls=':')
        axes[row, 0].axvline(0.0, color='k', lw=0.8, ls=':')
        axes[row, 0].set_xscale('symlog', linthresh=0.1)
    fig.suptitle('Every tuning of the seeking study on the featured climb (WAN, phi = 10 deg)')
    fig.savefig(path, dpi=100)
    return path


def _index_of(study: Study, gains: Mapping[str, float]) -> int | None:
    target = np.array([gains['omega_radps'], gains['a1'], gains['a2']])
    hits = np.flatnonzero(np.all(np.isclose(study.tunings, target, rtol=1e-6), axis=1))
    return int(hits[0]) if len(hits) else None


def plot_response(responses: Sequence[Response], gradient: ClimbGradient,
                  constant_CL0: Sequence[float], constant_J: Sequence[float], path: Path) -> Path:
    """J's in-phase and quadrature response to the dither against omega (J_edot and J_Wdot),
    the gradient that matters as a mean energy rate, and constant-C_L delta_E against C_L0."""
    omega = np.array([r.omega_radps for r in responses])
    fig = _figure(figsize=(16, 4.8))
    axes = fig.subplots(1, 3)
    for ax, objective in zip(axes[:2], OBJECTIVES, strict=True):
        parts = np.array([r.parts[objective] for r in responses])
        ax.semilogx(omega, parts[:, 0], 'o-', label='in phase (what the averaged law climbs)')
        ax.semilogx(omega, parts[:, 1], 's--', label='quadrature (averaged away)')
        if objective == 'edot':
            ax.axhline(gradient.mean_edot_per_CL, color='tab:red', lw=1.2,
                       label=f'gradient that matters: (d dE/d C_L0) / (m g t_f) = '
                             f'{gradient.mean_edot_per_CL:+.3f}')
        ax.axhline(0.0, color='k', lw=0.6)
        periods = np.array([r.periods for r in responses])
        for w, p in zip(omega[::3], periods[::3], strict=True):
            ax.annotate(f'{p:.1f}', (w, 0.0), fontsize=7, xytext=(0, -14),
                        textcoords='offset points', ha='center', color='0.4')
        ax.set_xlabel('omega (rad/s)  [grey: dither periods in the climb]')
        ax.set_ylabel(f'dJ / dC_L seen by the dither ({J_UNIT[objective]} per unit C_L)')
        ax.set_title(f'{J_NAME[objective]} on the featured climb, C_L swing 0.02')
        ax.grid(alpha=0.3, which='both')
        ax.legend(fontsize=8)
    ax = axes[2]
    ax.plot(constant_CL0, constant_J, 'o-', color='tab:green')
    slope = gradient.dE_dCL0_J
    x = np.array([gradient.CL0 - 0.15, gradient.CL0 + 0.15])
    y0 = float(np.interp(gradient.CL0, constant_CL0, constant_J))
    ax.plot(x, y0 + slope * (x - gradient.CL0), color='tab:red',
            label=f'd delta_E / d C_L0 = {slope:+.1f} J at C_L0 {gradient.CL0:g}')
    ax.set_ylim(max(min(constant_J), -150.0), max(constant_J) * 1.15)
    ax.set_xlabel('C_L held at C_L0')
    ax.set_ylabel('delta_E (J)')
    ax.set_title('the gradient that matters: constant C_L')
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=100)
    return path


def plot_adaptation(groups: Mapping[str, Mapping[str, Adaptation]], path: Path) -> Path:
    """delta_E of the featured climb against C_L0, one panel per starting state (title ->
    label -> test): each tuning's ESC solid, its dither alone dotted, constant C_L dashed."""
    from matplotlib import rcParams
    colors = rcParams['axes.prop_cycle'].by_key()['color']
    fig = _figure(figsize=(7.0 * len(groups), 5.6))
    axes = fig.subplots(1, len(groups), squeeze=False)
    for ax, (title, curves) in zip(axes[0], groups.items(), strict=True):
        low = 0.0
        for (label, curve), color in zip(curves.items(), colors, strict=False):
            ax.plot(curve.CL0, curve.esc_J, 'o-', color=color,
                    label=f'{label}: ratio {curve.ratio:.2f}, share from 0.5 '
                          f'{curve.poor_start_share:+.0%}')
            ax.plot(curve.CL0, curve.dither_J, ':', color=color)
            low = min(low, float(np.min(curve.esc_J)))
        first = next(iter(curves.values()))
        ax.plot(first.CL0, first.constant_J, 'k--', label='constant C_L')
        ax.set_ylim(max(-150.0, low - 20.0), None)
        ax.set_xlabel('C_L0')
        ax.set_ylabel('delta_E (J)')
        ax.set_title(f'featured climb (WAN, phi 10 deg), {title}\nsolid: ESC, dotted: its '
                     'dither alone', fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc='lower right')
    fig.savefig(path, dpi=100)
    return path


__all__ = ['plot_adaptation', 'plot_maps', 'plot_response', 'plot_scatter']

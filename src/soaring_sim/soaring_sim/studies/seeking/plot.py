"""The seeking study's figures: how many tunings seek at each dither phase, maps over (a1, a2)
of the gap closure at one phase and at every phase, every tuning's closure at its best and its
worst phase, J's response to the dither against omega, and the featured climb from every C_L0.

Values beyond an axis are drawn at its edge as open triangles (soaring_sim.figures.mark_clipped),
so nothing plotted leaves the axes unmarked; the ablation's line styles are the project's."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from soaring_sim.core.adaptation import Adaptation
from soaring_sim.core.seeking_criteria import Floors
from soaring_sim.figures import ABLATION_STYLES, mark_clipped
from soaring_sim.studies.seeking.answers import ObjectiveAnswer, gains_text
from soaring_sim.studies.seeking.response import ClimbGradient, Response
from soaring_sim.studies.seeking.study import OBJECTIVES, Measures, Study

if TYPE_CHECKING:
    from matplotlib.figure import Figure

MAP_OMEGAS = (1.0, 2.83, 4.0, 8.0, 32.0)
"""Dither frequencies of the maps (the nearest grid values)."""
J_NAME = {'edot': 'J_edot', 'wdot': 'J_Wdot'}
J_UNIT = {'edot': 'm/s', 'wdot': 'm/s^2'}
J_COLOR = {'edot': 'tab:blue', 'wdot': 'tab:orange'}
CLOSURE_RANGE = (-1.5, 1.5)
"""The gap closures' axis range (values beyond it are marked at the edge)."""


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


def plot_phases(study: Study, answers: Mapping[str, ObjectiveAnswer],
                final: Mapping[str, Measures], path: Path, floors: Floors) -> Path:
    """Tunings that seek on the featured climb at each phase; the nearest misses' least gap
    closure against the phase; how many phases tunings pass at."""
    fig = _figure(figsize=(15, 4.8))
    axes = fig.subplots(1, 3)
    phases = np.array(study.phases)
    width = 0.8 * (np.min(np.diff(phases)) if len(phases) > 1 else 45.0) / len(OBJECTIVES)
    ax = axes[0]
    for j, (objective, a) in enumerate(answers.items()):
        counts = list(a.seeking_per_phase.values())
        ax.bar(phases + (j - 0.5) * width, counts, width, color=J_COLOR[objective],
               label=f'{J_NAME[objective]}: {a.seeking} at every phase (with the bias probe)')
    ax.set_xticks(phases)
    ax.set_xlabel('dither phase (deg)')
    ax.set_ylabel(f'tunings passing every criterion (of {len(study.tunings):,})')
    ax.set_title('featured climb: seeking tunings per dither phase', fontsize=10)
    ax.legend(fontsize=8, loc='upper left')
    ax.grid(alpha=0.3, axis='y')
    ax = axes[1]
    ax.set_ylim(*CLOSURE_RANGE)
    for objective, a in answers.items():
        if a.nearest_miss is None:
            continue
        y = np.array(a.nearest_miss.worst_closure)
        ax.plot(phases, y, 'o-', color=J_COLOR[objective],
                label=f'{J_NAME[objective]} nearest miss: {gains_text(a.nearest_miss.gains)}')
        mark_clipped(ax, phases, y, color=J_COLOR[objective])
    ax.axhline(floors.closure_floor, color='k', lw=0.8, ls=':',
               label=f'closure floor {floors.closure_floor:g}')
    ax.axhline(0.0, color='k', lw=0.5)
    ax.set_xticks(phases)
    ax.set_xlabel('dither phase (deg)')
    ax.set_ylabel('least gap closure over the poor starts')
    ax.set_title('the tuning nearest to seeking at every phase (triangles: below the axis)',
                 fontsize=10)
    ax.legend(fontsize=7, loc='upper left')
    ax.grid(alpha=0.3)
    ax = axes[2]
    f = study.featured
    bins = np.arange(len(phases) + 2) - 0.5
    for j, objective in enumerate(OBJECTIVES):
        passed = final[objective].seeks_at_phase[:, :, f].sum(axis=1)
        counts, _ = np.histogram(passed, bins=bins)
        ax.bar(np.arange(len(phases) + 1) + (j - 0.5) * 0.4, np.maximum(counts, 0.8), 0.4,
               color=J_COLOR[objective], label=J_NAME[objective])
    ax.set_yscale('log')
    ax.set_ylim(0.7, None)
    ax.set_xticks(np.arange(len(phases) + 1))
    ax.set_xlabel(f'phases (of {len(phases)}) at which a tuning passes every criterion')
    ax.set_ylabel('tunings (log; a bar at the bottom: none)')
    ax.set_title('featured climb: how phase-robust the tunings are', fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis='y')
    fig.savefig(path, dpi=100)
    return path


def plot_maps(study: Study, objective: str, m: Measures, path: Path, floors: Floors,
              omegas: Sequence[float] = MAP_OMEGAS) -> Path:
    """Over (a1, a2), one column per omega: the least gap closure at phase 0 and over every
    phase, and the phases at which it closes the gap from every poor start; rings: seeks at
    every phase."""
    from matplotlib.colors import BoundaryNorm, TwoSlopeNorm
    f = study.featured
    a1s = np.array(study.axes['a1'].values)
    a2s = np.array(study.axes['a2'].values)
    chosen = _nearest(study.axes['omega_radps'].values, omegas)
    fig = _figure(figsize=(3.4 * len(chosen) + 1.5, 10.0))
    axes = fig.subplots(3, len(chosen), squeeze=False)
    first = study.phases.index(0.0) if 0.0 in study.phases else 0
    closure = np.clip(m.worst_closure[:, :, f], *CLOSURE_RANGE)
    closing = m.checks['closes'][:, :, f].sum(axis=1).astype(float)
    panels = ((f'least gap closure, phase {study.phases[first]:g} deg', closure[:, first]),
              ('least gap closure over every phase', np.nanmin(closure, axis=1)),
              (f'phases closing the gap (>= {floors.closure_floor:g})', closing))
    for row, (title, values) in enumerate(panels):
        if row < 2:
            norm, cmap, ticks = TwoSlopeNorm(vcenter=0.0, vmin=CLOSURE_RANGE[0],
                                             vmax=CLOSURE_RANGE[1]), 'RdBu', None
        else:
            edges = np.arange(len(study.phases) + 2) - 0.5
            norm, cmap, ticks = BoundaryNorm(edges, 256), 'viridis', range(len(study.phases) + 1)
        for col, omega in enumerate(chosen):
            ax = axes[row, col]
            grid = np.full((len(a2s), len(a1s)), np.nan)
            rings = []
            for i in np.flatnonzero(np.isclose(study.tunings[:, 0], omega)):
                j = int(np.argmin(np.abs(np.log(a1s / study.tunings[i, 1]))))
                k = int(np.argmin(np.abs(np.log(a2s / study.tunings[i, 2]))))
                grid[k, j] = values[i]
                if m.seeks[i, f]:
                    rings.append((a1s[j], a2s[k]))
            mesh = ax.pcolormesh(_edges(a1s), _edges(a2s), grid, cmap=cmap, norm=norm)
            if rings:
                ax.scatter(*zip(*rings, strict=True), s=22, facecolors='none', edgecolors='k')
            ax.set_xscale('log')
            ax.set_yscale('log')
            ax.set_title(f'omega {omega:.3g} rad/s', fontsize=9)
            ax.set_xlabel(f'a1 (1/({J_UNIT[objective]}))', fontsize=8)
            if col == 0:
                ax.set_ylabel(f'{title}\na2', fontsize=8)
        bar = fig.colorbar(mesh, ax=axes[row, :].tolist(), shrink=0.85, ticks=ticks)
        bar.set_label(title if row == 2 else f'{title} (clipped to +-{CLOSURE_RANGE[1]:g})',
                      fontsize=8)
    fig.suptitle(f'{J_NAME[objective]}, featured climb (WAN, phi 10 deg): closure = '
                 f'(dE_ESC - dE_start) / (dE_best - dE_start) from the poor starts;\nrings: '
                 f'passes every criterion at every phase ({int(m.seeks[:, f].sum())} tunings)',
                 fontsize=10)
    fig.savefig(path, dpi=100)
    return path


def _edges(values: np.ndarray) -> np.ndarray:
    """Cell edges of log-spaced centres."""
    logs = np.log(values)
    half = np.diff(logs) / 2 if len(values) > 1 else np.array([0.35])
    inner = logs[:-1] + half
    return np.exp(np.concatenate([[logs[0] - half[0]], inner, [logs[-1] + half[-1]]]))


def plot_scatter(study: Study, final: Mapping[str, Measures], path: Path,
                 floors: Floors) -> Path:
    """Per objective: every tuning's least gap closure at its best phase against that at its
    worst; a phase-robust seeker lies above the floor on both axes. Colour: omega."""
    from matplotlib.colors import LogNorm
    f = study.featured
    fig = _figure(figsize=(12, 5.4))
    axes = fig.subplots(1, 2)
    omega = study.tunings[:, 0]
    low, high = CLOSURE_RANGE
    for ax, objective in zip(axes, OBJECTIVES, strict=True):
        m = final[objective]
        closure = np.where(np.isnan(m.worst_closure[:, :, f]), -np.inf, m.worst_closure[:, :, f])
        best, worst = closure.max(axis=1), closure.min(axis=1)
        keep = np.isfinite(best) & np.isfinite(worst)
        x, y = np.clip(best[keep], low, high), np.clip(worst[keep], low, high)
        edge = (best[keep] < low) | (best[keep] > high) | (worst[keep] < low) | \
            (worst[keep] > high)
        points = ax.scatter(x[~edge], y[~edge], c=omega[keep][~edge], s=7, cmap='plasma',
                            norm=LogNorm(vmin=omega.min(), vmax=omega.max()))
        ax.scatter(x[edge], y[edge], c=omega[keep][edge], s=14, marker='^', cmap='plasma',
                   norm=LogNorm(vmin=omega.min(), vmax=omega.max()),
                   label=f'beyond +-{high:g}, drawn at the edge ({int(edge.sum())})')
        ax.axvline(floors.closure_floor, color='k', lw=0.8, ls=':')
        ax.axhline(floors.closure_floor, color='k', lw=0.8, ls=':',
                   label=f'closure floor {floors.closure_floor:g}')
        ax.plot([low, high], [low, high], color='0.6', lw=0.6)
        ax.set_xlim(low - 0.05, high + 0.05)
        ax.set_ylim(low - 0.05, high + 0.05)
        ax.set_xlabel('least gap closure at its best phase')
        ax.set_ylabel('least gap closure at its worst phase')
        ax.set_title(f'{J_NAME[objective]}: {int(keep.sum()):,} tunings with a poor start '
                     f'at every phase', fontsize=10)
        ax.legend(fontsize=8, loc='upper left')
        ax.grid(alpha=0.3)
    fig.colorbar(points, ax=axes.tolist(), label='omega (rad/s)', shrink=0.8)
    fig.suptitle('Featured climb (WAN, phi 10 deg): what one phase shows against what every '
                 'phase shows', fontsize=11)
    fig.savefig(path, dpi=100)
    return path


def plot_response(responses: Sequence[Response], gradient: ClimbGradient,
                  constant_CL0: Sequence[float], constant_J: Sequence[float], path: Path) -> Path:
    """J's in-phase and quadrature response to the dither against omega (J_edot and J_Wdot),
    the gradient that matters as a mean energy rate, and constant-C_L delta_E against C_L0."""
    omega = np.array([r.omega_radps for r in responses])
    periods = np.array([r.periods for r in responses])
    fig = _figure(figsize=(16, 5.6))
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
        top = ax.secondary_xaxis('top', functions=(
            lambda w: w * gradient.t_f_s / (2 * math.pi),
            lambda p: np.maximum(p, 1e-9) * 2 * math.pi / gradient.t_f_s))
        top.set_xlabel('dither periods in the climb', fontsize=8)
        ax.set_xlabel('omega (rad/s)')
        ax.set_ylabel(f'dJ / dC_L seen by the dither ({J_UNIT[objective]} per unit C_L)')
        ax.set_title(f'{J_NAME[objective]} on the featured climb, C_L swing 0.02', fontsize=10)
        ax.grid(alpha=0.3, which='both')
        span = np.ptp(parts) or 1.0
        ax.set_ylim(parts.min() - 0.1 * span, parts.max() + 0.55 * span)
        ax.legend(fontsize=7, loc='upper right')
    del periods
    ax = axes[2]
    CL0, J = np.asarray(constant_CL0, dtype=float), np.asarray(constant_J, dtype=float)
    slope = gradient.dE_dCL0_J
    x = np.array([gradient.CL0 - 0.15, gradient.CL0 + 0.15])
    y0 = float(np.interp(gradient.CL0, CL0, J))
    ax.set_ylim(max(float(J.min()), -150.0) - 10.0, float(J.max()) * 1.3)
    ax.plot(CL0, J, 'o' + ABLATION_STYLES['constant'], color='tab:green', label='constant C_L')
    mark_clipped(ax, CL0, J, color='tab:green')
    ax.plot(x, y0 + slope * (x - gradient.CL0), color='tab:red',
            label=f'd delta_E / d C_L0 = {slope:+.1f} J at C_L0 {gradient.CL0:g} (step +-0.05)')
    ax.set_xlabel('C_L held at C_L0')
    ax.set_ylabel('delta_E (J)')
    ax.set_title('the gradient that matters: constant C_L (triangles: below the axis)',
                 fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc='upper left')
    fig.savefig(path, dpi=100)
    return path


def plot_adaptation(groups: Mapping[str, Mapping[str, Adaptation]], path: Path,
                    floors: Floors) -> Path:
    """delta_E of the featured climb against C_L0, one panel per starting state (title ->
    label -> test): each tuning's ESC solid, its dither alone dotted, constant C_L dashed;
    values below the axis marked at its edge."""
    from matplotlib import rcParams
    colors = rcParams['axes.prop_cycle'].by_key()['color']
    fig = _figure(figsize=(7.5 * len(groups), 6.4))
    axes = fig.subplots(1, len(groups), squeeze=False)
    for ax, (title, curves) in zip(axes[0], groups.items(), strict=True):
        tops = [float(np.max(c.esc_J)) for c in curves.values()]
        first = next(iter(curves.values()))
        ax.set_ylim(-150.0, max(*tops, float(np.max(first.constant_J))) * 1.1)
        for (label, curve), color in zip(curves.items(), colors, strict=False):
            ax.plot(curve.CL0, curve.esc_J, 'o' + ABLATION_STYLES['esc'], color=color,
                    label=f'{label}: ratio {curve.ratio(floors):.2f}, least closure '
                          f'{curve.worst_closure(floors):+.2f}')
            ax.plot(curve.CL0, curve.dither_J, ABLATION_STYLES['dither'], color=color)
            mark_clipped(ax, curve.CL0, curve.esc_J, color=color)
            mark_clipped(ax, curve.CL0, curve.dither_J, color=color)
        ax.plot(first.CL0, first.constant_J, 'k' + ABLATION_STYLES['constant'],
                label='constant C_L')
        mark_clipped(ax, first.CL0, first.constant_J, color='k')
        ax.plot([first.best_CL], [first.best_J], 'k*', ms=10,
                label=f'best constant C_L {first.best_CL:.3g}: {first.best_J:.1f} J')
        ax.set_xlabel('C_L0')
        ax.set_ylabel('delta_E (J)')
        ax.set_title(f'featured climb (WAN, phi 10 deg), {title}\nsolid: ESC, dotted: its '
                     'dither alone, dashed: constant C_L; triangles: below -150 J', fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc='upper center', bbox_to_anchor=(0.5, -0.12), ncol=1)
    fig.savefig(path, dpi=100)
    return path


def draw_all(study: Study, final: Mapping[str, Measures], answers: Mapping[str, ObjectiveAnswer],
             responses: Sequence[Response], gradient: ClimbGradient,
             groups: Mapping[str, Mapping[str, Adaptation]], floors: Floors,
             out: Path) -> list[str]:
    """Every figure of the study into ``out``; their file names."""
    names = []
    plot_phases(study, answers, final, out / 'seeking_phases.png', floors)
    names.append('seeking_phases.png')
    for objective in OBJECTIVES:
        name = f'seeking_maps_{objective}.png'
        plot_maps(study, objective, final[objective], out / name, floors)
        names.append(name)
    plot_scatter(study, final, out / 'seeking_scatter.png', floors)
    f = study.featured
    plot_response(responses, gradient, study.starts, study.constant.delta_E_J[0, 0, f],
                  out / 'seeking_response.png')
    plot_adaptation(groups, out / 'seeking_adaptation.png', floors)
    return names + ['seeking_scatter.png', 'seeking_response.png', 'seeking_adaptation.png']


__all__ = ['draw_all', 'plot_adaptation', 'plot_maps', 'plot_phases',
           'plot_response', 'plot_scatter']

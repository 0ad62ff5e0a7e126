"""Figures in the layouts of the paper's Fig. 3 (Richardson) and Fig. 4 (Pennycuick)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from . import pennycuick, richardson
from .datasets import Dataset
from .metrics import Line, common_edges

COLORS = ['black', 'tab:blue', 'tab:orange', 'tab:green', 'tab:red', 'tab:purple']
STEP_STYLES = ['-', '--', '-.']
"""Line style of each dataset's histogram outline (in turn), beside its colour."""
TITLE_CHARS = 70
"""A histogram's title (its means) wraps at this many characters."""


def _line(ax, line: Line, x: np.ndarray, color: str, label: str) -> None:
    xs = np.linspace(np.min(x), np.max(x), 2)
    ax.plot(xs, line.slope * xs + line.intercept, color=color, lw=2, label=label)


def plot_fig3(datasets: list[Dataset], path: Path,
              widths: dict[str, float] | None = None) -> Path:
    """Scatter of V_g vs V_wf (one resampling) with mean regression lines; densities of V_a,
    V_g and VW_ref with mean lines, on bins of ``widths`` (m/s per variable; default
    ``richardson.HISTOGRAM_BIN_MPS``). ``datasets[0]`` is the reference, drawn as a pale
    filled histogram; every dataset has its outline (own colour and line style) and a dotted
    mean line whose value its panel's title gives; one legend for the three histograms, below
    the figure, so that none covers a histogram."""
    fig = Figure(figsize=(13, 6.5), constrained_layout=True)
    grid = fig.add_gridspec(3, 2, width_ratios=[1.4, 1])
    ax = fig.add_subplot(grid[:, 0])
    everything = np.concatenate([d.columns['V_wf'] for d in datasets])
    for i, d in enumerate(datasets):
        one = d.resample(d.resamples[0])
        ax.scatter(one['V_wf'], one['V_g'], s=5, alpha=0.35, color=COLORS[i % len(COLORS)])
        line = richardson.regression(d)
        _line(ax, line, everything, COLORS[i % len(COLORS)],
              f'{d.name}: V_g = {line.slope:.3f} V_wf + {line.intercept:.2f}')
    ax.set_xlabel('wind in the direction of flight V_wf (m/s)')
    ax.set_ylabel('ground speed V_g (m/s)')
    ax.set_title('(a) V_g against V_wf')
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    handles = [Patch(facecolor=COLORS[0], alpha=0.15, edgecolor=COLORS[0],
                     label=f'{datasets[0].name} (reference, filled)')]
    handles += [Line2D([], [], color=COLORS[i % len(COLORS)], lw=1.6,
                       ls=STEP_STYLES[i % len(STEP_STYLES)], label=d.name)
                for i, d in enumerate(datasets)]
    handles.append(Line2D([], [], color='0.3', ls=':', lw=1.5, label='mean (dotted)'))
    for row, (name, width) in enumerate((widths or richardson.HISTOGRAM_BIN_MPS).items()):
        axh = fig.add_subplot(grid[row, 1])
        means = []
        edges = common_edges(datasets[0].columns[name],
                             np.concatenate([d.columns[name] for d in datasets]), width)
        for i, d in enumerate(datasets):
            color = COLORS[i % len(COLORS)]
            one = d.resample(d.resamples[0])[name]
            if i == 0:
                axh.hist(one, bins=edges, density=True, color=color, alpha=0.15)
            axh.hist(one, bins=edges, density=True, histtype='step', color=color, lw=1.6,
                     ls=STEP_STYLES[i % len(STEP_STYLES)], label=d.name)
            mean = d.mean(name)
            axh.axvline(mean, color=color, ls=':', lw=1.5, label=f'{d.name} mean')
            means.append(f'{d.name} {mean:.2f}')
        axh.set_xlabel(f'{name} (m/s)')
        axh.set_ylabel('density')
        axh.set_title(textwrap.fill(f'({"bcd"[row]}) {name}, means: {", ".join(means)} m/s',
                                    TITLE_CHARS), fontsize=9)
    fig.legend(handles=handles, loc='outside lower center', ncol=len(handles), fontsize=8)
    fig.savefig(path, dpi=110)
    return path


def plot_fig4(datasets: list[Dataset], reference_lines: dict[str, Line], path: Path) -> Path:
    """Per species: V_a against V_g - V_a for each dataset, with its line and the reference's."""
    species = sorted({s for d in datasets for s in d.columns['species'].tolist()}
                     | set(reference_lines))
    species = [s for s in species if s]
    fig = Figure(figsize=(5 * max(1, len(species)), 4.5), constrained_layout=True)
    axes = fig.subplots(1, max(1, len(species)), squeeze=False)
    for ax, name in zip(axes[0], species, strict=False):
        xs_all = []
        for i, d in enumerate(datasets):
            mine = d.of_species(name)
            if len(mine) < 2:
                continue
            one = mine.resample(mine.resamples[0])
            x = one['V_g'] - one['V_a']
            xs_all.append(x)
            color = COLORS[(i + 1) % len(COLORS)]
            ax.scatter(x, one['V_a'], s=5, alpha=0.35, color=color)
            line = pennycuick.regression(mine)
            _line(ax, line, x, color, f'{d.name}: {line.slope:.3f} x + {line.intercept:.2f}')
        if name in reference_lines and xs_all:
            ref = reference_lines[name]
            _line(ax, ref, np.concatenate(xs_all), 'black',
                  f'reference: {ref.slope:.3f} x + {ref.intercept:.2f}')
        ax.set_title(name)
        ax.set_xlabel('V_g - V_a (m/s)')
        ax.set_ylabel('airspeed V_a (m/s)')
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.savefig(path, dpi=110)
    return path

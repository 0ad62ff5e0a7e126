"""The calibration's sensitivity figure: delta_E at phi = 10 deg against each ESC gain, for
each species and objective, the chosen value marked."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from matplotlib.figure import Figure

from soaring_common import progress
from soaring_sim.core.config import ClimbConfig
from soaring_sim.studies.calibration.study import sensitivity

SWEEPS = {'omega_radps': (5.0, 10.0, 20.0, 40.0, 80.0, 160.0),
          'a1': (0.05, 0.1, 0.2, 0.4, 0.8, 1.6), 'a2': (0.01, 0.03, 0.1, 0.3, 1.0, 3.0)}
"""The values each gain takes (the others at ``base``'s)."""
LINE_STYLE = {'edot': '-', 'wdot': '--'}
SPECIES_COLOR = {'WAN': 'tab:blue', 'BBA': 'tab:green', 'GHA': 'tab:orange'}


def plot_sensitivity(base: ClimbConfig, states: Mapping[str, Mapping[str, float]],
                     path: Path) -> Path:
    """delta_E at phi = 10 deg against each gain, the chosen value marked; written to ``path``."""
    fig = Figure(figsize=(5 * len(SWEEPS), 4.2), constrained_layout=True)
    axes = fig.subplots(1, len(SWEEPS))
    sweeps = progress.bar(SWEEPS.items(), desc='soaring calibrate: sensitivity sweeps',
                          unit='sweep')
    for (name, values), ax in zip(sweeps, axes, strict=False):  # sweeps first: its bar ends
        gains = sensitivity(base, name, values, states=states)
        for (species, objective), series in gains.items():
            ax.plot(values, series, LINE_STYLE[objective], color=SPECIES_COLOR[species],
                    label=f'{species} J_{objective}', marker='.')
        ax.axvline(getattr(base, name), color='k', lw=0.8, ls=':', label='chosen')
        ax.set_xscale('log')
        ax.set_xlabel(name)
        ax.set_ylabel('delta_E (J) at phi = 10 deg')
        ax.grid(alpha=0.3, which='both')
    axes[0].legend(fontsize=8)
    fig.suptitle('Energy gain of the windward climb against the ESC tuning')
    fig.savefig(path, dpi=110)
    return path

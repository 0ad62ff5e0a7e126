"""The calibration's sensitivity figure: delta_E at phi = 10 deg against each ESC gain, for
each species and objective, over a sweep that brackets the chosen value (factors of 2 from an
eighth to eight times it), the chosen value marked; the axes carry the gains' units, and the
title says the state each species flies from and the gains held."""

from __future__ import annotations

import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from soaring_common import progress
from soaring_sim.core.config import CLIMB_SETTINGS, ClimbConfig
from soaring_sim.studies.calibration.study import sensitivity
from soaring_sim.studies.fig2.study import SPECIES

GAINS = ('omega_radps', 'a1', 'a2')
FACTORS = tuple(2.0 ** k for k in range(-3, 4))
"""Each gain's sweep: the chosen value times these (1/8 ... 8: it brackets the chosen value)."""
LINE_STYLE = {'edot': '-', 'wdot': '--'}
SPECIES_COLOR = {'WAN': 'tab:blue', 'BBA': 'tab:green', 'GHA': 'tab:orange'}
PHI_DEG = 10.0
TITLE_CHARS = 150
"""The title's lines wrap at this many characters (the figure is 15 in wide)."""
STATE_TEXT = (('VW_ref_mps', 'VW_ref', 'm/s'), ('z0_m', 'z0', 'm'), ('V0_mps', 'V0', 'm/s'),
              ('CL0', 'C_L0', ''))


def sweep_values(chosen: float) -> np.ndarray:
    """The values a gain takes around its ``chosen`` one (``FACTORS``)."""
    return chosen * np.asarray(FACTORS)


def unit_label(name: str) -> str:
    """'omega_radps (rad/s)', 'a2 (no unit)': the gain and the unit its setting declares."""
    return f'{name} ({CLIMB_SETTINGS[name].unit or "no unit"})'


def state_text(base: ClimbConfig, states: Mapping[str, Mapping[str, float]],
               species: Sequence[str]) -> str:
    """Where the sweeps fly from: each species' grid state, the roll angle, the gains held."""
    parts = []
    for name in species:
        state = {**{k: getattr(base, k) for k, _, _ in STATE_TEXT}, **states.get(name, {})}
        values = ', '.join(f'{label} {state[k]:g}{" " + unit if unit else ""}'
                           for k, label, unit in STATE_TEXT)
        parts.append(f'{name} {values}')
    held = ', '.join(f'{g} {getattr(base, g):g}' for g in GAINS)
    return (f'from each species\' state ({"; ".join(parts)}) at phi = {PHI_DEG:g} deg; each '
            f'gain swept with the others at the chosen tuning ({held})')


def plot_sensitivity(base: ClimbConfig, states: Mapping[str, Mapping[str, float]],
                     path: Path, species: Sequence[str] = SPECIES) -> Path:
    """delta_E at phi = 10 deg against each gain, the chosen value marked; written to ``path``."""
    fig = Figure(figsize=(5 * len(GAINS), 4.6), constrained_layout=True)
    axes = fig.subplots(1, len(GAINS))
    sweeps = progress.bar(GAINS, desc='soaring calibrate: sensitivity sweeps', unit='sweep')
    for name, ax in zip(sweeps, axes, strict=False):  # sweeps first: its bar ends
        values = sweep_values(getattr(base, name))
        gains = sensitivity(base, name, values, species=species, phi_deg=PHI_DEG,
                            states=states)
        for (bird, objective), series in gains.items():
            ax.plot(values, series, LINE_STYLE[objective], color=SPECIES_COLOR.get(bird, 'k'),
                    label=f'{bird} J_{objective}', marker='.')
        ax.axvline(getattr(base, name), color='k', lw=0.8, ls=':', label='chosen')
        ax.set_xscale('log')
        ax.set_xlabel(unit_label(name))
        ax.set_ylabel(f'delta_E (J) at phi = {PHI_DEG:g} deg')
        ax.grid(alpha=0.3, which='both')
    axes[0].legend(fontsize=8)
    fig.suptitle(textwrap.fill('Energy gain of the windward climb against the ESC tuning, '
                               + state_text(base, states, species), TITLE_CHARS), fontsize=10)
    fig.savefig(path, dpi=110)
    return path

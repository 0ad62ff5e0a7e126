"""fig2.png drawn for one species (docs/commands.md's ``--species WAN``) and for three: no text
leaves the canvas, nothing plotted lies outside its axes unmarked (tests/figure_checks.py)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from figure_checks import check_figure
from soaring_sim.core.config import ClimbConfig
from soaring_sim.studies.fig2.study import Fig2Run


def _runs(species: list[str]) -> list[Fig2Run]:
    """Climbs of the Fig. 2 shape (a rise in E, a path across wind and up) per species,
    objective and bank."""
    t = np.linspace(0.0, 3.5, 50)
    return [Fig2Run(config=dataclasses.replace(ClimbConfig(), species=s, objective=o,
                                               phi_deg=phi),
                    columns={'t': t, 'E': 1870.0 + (110.0 - 2.0 * phi) * np.sin(t / 2.3),
                             'x': -phi * t / 3.5, 'y': 20.0 * t / 3.5, 'z': 2.0 + 16.0 * t / 3.5},
                    end_reason='climb_end')
            for s in species for o in ('edot', 'wdot') for phi in (0.0, 10.0, 20.0)]


@pytest.mark.parametrize('species', [['WAN'], ['WAN', 'BBA', 'GHA']], ids=['one', 'three'])
def test_fig2_stays_on_its_canvas(species: list[str], tmp_path: Path, kept_figures) -> None:
    from soaring_sim.studies.fig2.plot import plot_fig2

    plot_fig2(_runs(species), tmp_path / 'fig2.png')
    (figure,) = kept_figures
    check_figure(figure)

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


def test_fig2_adaptation_marks_what_it_cannot_show(tmp_path: Path, kept_figures) -> None:
    """WAN's featured climbs from C_L0 = 0.5 ... 1.5: with constant C_L the start at 0.5 loses
    over a thousand joules; the axis holds the ESC and dither-alone gains (its top near their
    highest, not stretched by the fall), the fall is a triangle on the edge, and each roll
    angle keeps its shade in every part, each part its one line style."""
    from soaring_sim.core.paper_reading import DEFAULT_REGIME, esc_regime
    from soaring_sim.core.seeking_criteria import Floors
    from soaring_sim.studies.fig2.command import species_states
    from soaring_sim.studies.fig2.mechanism import adaptation_tables
    from soaring_sim.studies.fig2.plot import plot_fig2_adaptation
    from soaring_sim.studies.fig2.study import plan

    regime = esc_regime(DEFAULT_REGIME)
    base = dataclasses.replace(ClimbConfig(), **regime.gains)
    configs = plan(base, species=['WAN'], objectives=['edot'], phi_deg=[0.0, 20.0],
                   states=species_states(['WAN'], set(), regime.name))
    tests, _, _ = adaptation_tables(configs, Floors())
    plot_fig2_adaptation(configs, tests, tmp_path / 'fig2_adaptation.png')
    (figure,) = kept_figures
    check_figure(figure)
    (ax,) = figure.axes
    shown = np.concatenate([np.concatenate([t.esc_J, t.dither_J]) for t in tests])
    low, high = ax.get_ylim()
    assert shown.max() < high < shown.max() + 0.1 * (shown.max() - shown.min()) + 1.0
    assert min(min(t.constant_J) for t in tests) < low  # the fall, marked on the edge
    lines = ax.get_lines()
    assert [line.get_linestyle() for line in lines] == ['-', ':', '--'] * 2  # per roll angle
    assert lines[0].get_color() == lines[1].get_color() == lines[2].get_color()
    assert lines[0].get_color() != lines[3].get_color()

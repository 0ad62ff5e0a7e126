"""Every figure of the seeking study, drawn from a small study flown at a coarse step: no text
leaves the canvas, nothing plotted lies outside its axes unmarked (tests/figure_checks.py), and
the phase figure's bars are the study's own counts."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from figure_checks import check_figure
from soaring_sim.core.seeking_criteria import Floors
from soaring_sim.studies.seeking.analysis import analyse
from soaring_sim.studies.seeking.grid import Axis
from soaring_sim.studies.seeking.study import run


def _axis(name: str, values: tuple[float, ...]) -> Axis:
    return Axis(name=name, values=values, ratio=values[1] / values[0], lowest=1e-9,
                highest=1e9, limit_reason='')


def test_every_seeking_figure_stays_on_its_canvas(tmp_path: Path, kept_figures) -> None:
    axes = {'omega_radps': _axis('omega_radps', (2.0, 8.0)), 'a1': _axis('a1', (0.05, 0.8)),
            'a2': _axis('a2', (0.32, 2.56))}
    study = run(axes, climbs=[('WAN', 10.0)], phases=(0.0, 90.0, 180.0, 270.0),
                engine='vector', widen=False, overrides={'dt_s': 0.01})
    report = analyse(study, Floors(), out=tmp_path, optimum=False, figures=True)
    assert sorted(report['figures']) == sorted(p.name for p in tmp_path.glob('*.png'))
    assert len(kept_figures) == len(report['figures']) == 6
    for figure in kept_figures:
        check_figure(figure)
    phases = kept_figures[0]
    bars = [round(p.get_height()) for p in phases.axes[0].patches]
    counts = [n for o in ('edot', 'wdot')
              for n in report['answers'][o]['seeking_per_phase'].values()]
    assert bars == counts
    assert np.all(np.isfinite([p.get_height() for p in phases.axes[2].patches]))

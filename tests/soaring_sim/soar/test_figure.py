"""soar.png of a short in-process flight, checked on its canvas."""

from __future__ import annotations

from pathlib import Path

from figure_checks import check_figure
from soaring_sim.core.config import config_from_mapping
from soaring_sim.core.loop import fly_point_mass
from soaring_sim.soar.controllers import controller_settings
from soaring_sim.soar.defaults import SOAR_DEFAULTS
from soaring_sim.soar.figure import plot_flight
from soaring_sim.soar.record import from_trajectory


def test_the_flights_figure_stays_on_its_canvas(tmp_path: Path) -> None:
    config = config_from_mapping(dict(SOAR_DEFAULTS) | controller_settings('constant')
                                 | {'t_max_s': 30.0, 'dt_s': 0.01})
    flight = from_trajectory(fly_point_mass(config))
    figure = plot_flight(tmp_path / 'soar.png', flight, title='WAN, constant, 30 s')
    assert (tmp_path / 'soar.png').stat().st_size > 0
    check_figure(figure)
    texts = ' '.join(t.get_text() for ax in figure.axes for t in ax.texts + [ax.title])
    assert 'cycles complete' in texts

"""The Fig. 2g figures of every reading: no text leaves the canvas, nothing plotted lies
outside its axes unmarked (tests/figure_checks.py), the legend lies on no curve (below both
panels), and the titles write every symbol in math text, as the legend does."""

from __future__ import annotations

import re

from figure_checks import check_figure
from soaring_sim.optimal.command import main


def test_every_reading_figure_is_readable(tmp_path, kept_figures, capsys) -> None:
    assert main(['--out', str(tmp_path), '--t-f-max-s', '1', '6', '--no-species',
                 '--intervals', '8']) == 0
    capsys.readouterr()
    assert len(kept_figures) == 3  # caption, esc-warm, fixed-tf
    for figure in kept_figures:
        check_figure(figure)
        renderer = figure.canvas.get_renderer()
        (legend,) = figure.legends
        assert all(ax.get_legend() is None for ax in figure.axes)
        box = legend.get_window_extent(renderer)
        assert all(not box.overlaps(ax.get_window_extent(renderer)) for ax in figure.axes)
        title = figure.axes[0].get_title()
        outside_math = re.sub(r'\$[^$]*\$', '', title)
        assert not re.search(r't_f|C_L|CL_', outside_math), title

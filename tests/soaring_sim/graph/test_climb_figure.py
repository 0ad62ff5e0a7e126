"""climb.png: the 3D path on one scale for all three axes, beside E(t) and C_L(t)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from mpl_toolkits.mplot3d.axes3d import Axes3D

from figure_checks import check_figure
from soaring_sim.graph.climb_figure import plot_climb


def _metres_per_box_unit(ax: Axes3D) -> np.ndarray:
    """Each axis' span of data (m) over its edge of the box: equal when the scales are."""
    spans = [high - low for low, high in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
    return np.array(spans) / np.asarray(ax.get_box_aspect())


@pytest.mark.parametrize('drift_m', [-10.0, 0.0])  # a banked climb; a straight one (no x range)
def test_the_3d_path_has_one_scale_on_every_axis(drift_m: float, tmp_path: Path,
                                                 kept_figures: list) -> None:
    t = np.linspace(0.0, 3.5, 200)
    x, y, z = drift_m * (t / 3.5) ** 2, 20.0 * np.sin(t / 3.5 * np.pi / 2), 2.0 + 15.0 * t / 3.5
    path = plot_climb(tmp_path / 'climb.png', title='t', t_s=t, x_m=x, y_m=y, z_m=z,
                      E_J=1870.0 + 30.0 * t, C_L=1.0 + 0.3 * np.sin(10.0 * t))
    png = path.read_bytes()
    assert png[:8] == b'\x89PNG\r\n\x1a\n' and len(png) > 10_000
    (fig,) = kept_figures
    check_figure(fig)
    ax3d = next(ax for ax in fig.axes if ax.name == '3d')
    scale = _metres_per_box_unit(ax3d)
    assert scale == pytest.approx(np.full(3, scale[0]), rel=1e-9)
    for (low, high), values in zip((ax3d.get_xlim(), ax3d.get_ylim(), ax3d.get_zlim()),
                                   (x, y, z), strict=True):
        assert low < values.min() <= values.max() < high
    assert min(np.asarray(ax3d.get_box_aspect())) > 0.0

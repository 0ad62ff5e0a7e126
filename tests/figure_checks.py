"""Checks every figure's test applies, on the matplotlib Figure the code saved (read back from
its artists, drawn on the Agg canvas): no text leaves the canvas (the figure's tight bounding
box, matplotlib's, inside the figure's own), and nothing plotted lies outside its axes unless
a mark sits on the axes' edge at that place (soaring_sim.figures.mark_clipped's triangles)."""

from __future__ import annotations

import numpy as np
from matplotlib.collections import PathCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

TOLERANCE_PX = 1.0
CLIPPED_GID = 'clipped'
"""The gid of the marks of values beyond an axis (soaring_sim.figures.mark_clipped's; typed
here)."""


def check_figure(figure: Figure) -> None:
    """Both checks below."""
    check_text_on_canvas(figure)
    check_nothing_outside_unmarked(figure)


def check_text_on_canvas(figure: Figure) -> None:
    """The tight bounding box of everything drawn lies within the canvas; when it does not,
    name the texts that leave it."""
    renderer = _drawn(figure)
    tight = figure.get_tightbbox(renderer).transformed(figure.dpi_scale_trans)
    canvas = figure.bbox
    if _inside(tight, canvas):
        return
    leaving = [repr(text.get_text())[:60] for text in figure.texts
               if text.get_visible() and text.get_text().strip()
               and not _inside(text.get_window_extent(renderer), canvas)]
    leaving += [f'axes {ax.get_title()!r}' for ax in figure.axes
                if ax.get_visible() and not _inside(ax.get_tightbbox(renderer), canvas)]
    raise AssertionError(f'drawn beyond the canvas {canvas.bounds}: {tight.bounds}; leaving '
                         f'it: {leaving}')


def check_nothing_outside_unmarked(figure: Figure) -> None:
    """Every point of every line and scatter of every 2D axes lies inside the axes, or a
    clipped mark of that axes sits at its x on the edge it crosses (in display pixels)."""
    _drawn(figure)
    for ax in figure.axes:
        if ax.name != 'rectilinear':  # 3D axes scale to their data; colorbars hold no data
            continue
        box = ax.bbox
        marks = np.concatenate([_display(a) for a in _artists(ax) if a.get_gid() == CLIPPED_GID]
                               or [np.empty((0, 2))])
        for artist in _artists(ax):
            if artist.get_gid() == CLIPPED_GID:
                continue
            points = _display(artist)
            outside = ((points[:, 0] < box.x0 - TOLERANCE_PX)
                       | (points[:, 0] > box.x1 + TOLERANCE_PX)
                       | (points[:, 1] < box.y0 - TOLERANCE_PX)
                       | (points[:, 1] > box.y1 + TOLERANCE_PX))
            for x, y in points[outside]:
                edge = box.y0 if y < box.y0 else box.y1
                hit = (np.abs(marks[:, 0] - x) < TOLERANCE_PX) & (
                    np.abs(marks[:, 1] - edge) < TOLERANCE_PX)
                assert hit.any(), (f'{ax.get_title()!r}: {artist.get_label()!r} has a point '
                                   f'outside the axes with no mark at its edge')


def _drawn(figure: Figure):
    """The figure drawn on an Agg canvas (as savefig draws it), and its renderer."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = figure.canvas if isinstance(figure.canvas, FigureCanvasAgg) else FigureCanvasAgg(
        figure)
    canvas.draw()
    return canvas.get_renderer()


def _inside(box, canvas) -> bool:
    return (box.x0 >= canvas.x0 - TOLERANCE_PX and box.y0 >= canvas.y0 - TOLERANCE_PX
            and box.x1 <= canvas.x1 + TOLERANCE_PX and box.y1 <= canvas.y1 + TOLERANCE_PX)


def _artists(ax) -> list:
    """The axes' lines and collections (scatters) that are drawn."""
    return [a for a in [*ax.lines, *ax.collections]
            if a.get_visible() and isinstance(a, (Line2D, PathCollection))]


def _display(artist) -> np.ndarray:
    """The finite points of a line or a scatter, in display pixels."""
    if isinstance(artist, Line2D):
        points = np.asarray(artist.get_xydata(), dtype=float)
        transform = artist.get_transform()
    else:
        points = np.asarray(artist.get_offsets(), dtype=float).reshape(-1, 2)
        transform = artist.get_offset_transform()
    points = points[np.isfinite(points).all(axis=1)]
    return transform.transform(points) if len(points) else np.empty((0, 2))

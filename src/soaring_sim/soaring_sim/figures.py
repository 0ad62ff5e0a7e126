"""What every figure of the project shares: one line style per part of the ablation (the ESC,
its dither alone, constant C_L), the same in every figure, and values beyond an axis drawn at
its edge as open triangles, so that nothing plotted leaves the axes unmarked.

matplotlib loads only when a mark is drawn (the axes it is given are matplotlib's).
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from matplotlib.axes import Axes

ABLATION_STYLES = {'esc': '-', 'dither': ':', 'constant': '--'}
"""Line style of each part of the ablation, in every figure: the ESC solid, its dither alone
dotted, constant C_L dashed."""
ABLATION_TEXT = 'ESC solid, dither alone dotted, constant $C_L$ dashed'
"""``ABLATION_STYLES`` in words, for a title or a legend's."""
CLIPPED_GID = 'clipped'
"""The gid of the marks of values beyond an axis (what a figure's test looks for)."""


def mark_clipped(ax: Axes, x: Sequence[float], y: Sequence[float], *, color: Any) -> int:
    """Open triangles on the y limits of ``ax`` (set them first) where ``y`` lies beyond,
    pointing out of the axes; the number of values marked."""
    low, high = sorted(ax.get_ylim())
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    marked = 0
    for beyond, edge, marker in ((y < low, low, 'v'), (y > high, high, '^')):
        if beyond.any():
            ax.scatter(x[beyond], np.full(int(beyond.sum()), edge), marker=marker, s=36,
                       facecolors='none', edgecolors=[color], clip_on=False, zorder=5,
                       gid=CLIPPED_GID)
            marked += int(beyond.sum())
    return marked


def clipped_note(count: int, low: float, unit: str) -> str:
    """A legend or title note for ``count`` values marked below ``low`` ('' when none)."""
    return f'triangles: {count} below {low:g} {unit}' if count else ''


CHARACTER_WIDTH_EM = 0.5
"""A character's mean width in ems of matplotlib's default font (DejaVu Sans, about 0.55 for
prose; 0.5 allows for math text, whose source is longer than what it draws)."""


def fit_lines(text: str, width_in: float, fontsize_pt: float = 12.0) -> str:
    """Each line of ``text`` wrapped at white space to fit ``width_in`` inches of a figure at
    ``fontsize_pt`` (a title that must stay on a narrow figure's canvas)."""
    chars = max(20, int(width_in * 72.0 / (CHARACTER_WIDTH_EM * fontsize_pt)))
    return '\n'.join(textwrap.fill(line, chars) for line in text.split('\n'))

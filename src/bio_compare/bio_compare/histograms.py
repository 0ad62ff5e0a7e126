"""How the Richardson comparison bins its histograms and which L2 distance it takes: the paper
gives neither (docs/paper-reading.md), so both are settings, declared once here.

``BIN_WIDTH_MPS`` holds the bin width of each variable's histogram (edges on multiples of the
width, ``metrics.common_edges``), ``L2`` the reading of the paper's "L_2 distance"
(``metrics.L2_DEFINITIONS``); ``Histograms`` is one choice of both, ``compare`` takes it from
``--bin-width-mps`` and ``--l2``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from soaring_common.settings import Setting

from .metrics import L2_DEFINITIONS

BIN_WIDTH_MPS: dict[str, Setting] = {
    'V_a': Setting(name='V_a', kind=float, default=1.0, unit='m/s', low=0.0, low_open=True,
                   doc='bin width of the airspeed histogram'),
    'V_g': Setting(name='V_g', kind=float, default=1.0, unit='m/s', low=0.0, low_open=True,
                   doc='bin width of the ground speed histogram'),
    'VW_ref': Setting(name='VW_ref', kind=float, default=2.0, unit='m/s', low=0.0,
                      low_open=True, doc='bin width of the reference wind histogram (the '
                      'sweep\'s 2 m/s VW_ref step)'),
}
"""Histogram bin widths, by variable (the order of the paper's Fig. 3 b-d)."""
L2 = Setting(name='l2', kind=str, default='density', choices=tuple(L2_DEFINITIONS),
             doc='which L2 distance between two histograms (metrics.L2_DEFINITIONS)')
"""The reading of the paper's "L_2 distance"."""


def default_widths() -> dict[str, float]:
    """The default bin width of each variable, m/s."""
    return {name: s.default for name, s in BIN_WIDTH_MPS.items()}


@dataclass(frozen=True, kw_only=True)
class Histograms:
    """One reading of the histograms: bin width per variable (m/s) and the L2 definition."""

    widths: Mapping[str, float] = field(default_factory=default_widths)
    l2: str = L2.default

    def __post_init__(self) -> None:
        object.__setattr__(self, 'widths', checked_widths(self.widths))
        object.__setattr__(self, 'l2', L2.check(self.l2))

    def describe(self) -> str:
        """One line: the widths and the L2 definition, as the command prints them."""
        bins = ', '.join(f'{n} {w:g}' for n, w in self.widths.items())
        return f'histograms: bins {bins} m/s; L2 {self.l2}: {L2_DEFINITIONS[self.l2][1]}'


def checked_widths(values: Mapping[str, Any]) -> dict[str, float]:
    """Every variable's bin width in m/s: ``values`` checked by their settings, the variables
    not in it at their defaults; ValueError in one line on an unknown name or a width not > 0."""
    unknown = sorted(set(values) - set(BIN_WIDTH_MPS))
    if unknown:
        raise ValueError(f'no histogram of {", ".join(unknown)} '
                         f'(the variables: {", ".join(BIN_WIDTH_MPS)})')
    return default_widths() | {n: BIN_WIDTH_MPS[n].check(v, f'bin width of {n}')
                               for n, v in values.items()}


def parse_widths(text: str) -> dict[str, float]:
    """``--bin-width-mps``: ``NAME=MPS`` items separated by commas (``V_a=1,VW_ref=2``; a
    variable not named keeps its default) or one width in m/s for every variable (``0.5``);
    ValueError in one line on an unknown name, a repeated one or a width not > 0."""
    items = [item.strip() for item in text.split(',') if item.strip()]
    if not items:
        raise ValueError('no bin width given')
    names = ', '.join(BIN_WIDTH_MPS)
    if len(items) == 1 and '=' not in items[0]:
        try:
            float(items[0])
        except ValueError:
            raise ValueError(f'{items[0]!r} is neither a width in m/s nor NAME=MPS '
                             f'(names: {names})') from None
        return {n: s.check(items[0], 'bin width') for n, s in BIN_WIDTH_MPS.items()}
    values: dict[str, str] = {}
    for item in items:
        name, sep, value = (part.strip() for part in item.partition('='))
        if not sep or not name or not value:
            raise ValueError(f'{item!r} is not NAME=MPS (names: {names})')
        if name in values:
            raise ValueError(f'bin width of {name} given twice')
        values[name] = value
    return checked_widths(values)

"""The settings of reading a Movebank track into field samples, each with its source.

Their table in docs/comparison.md is ``settings_table()`` (a test holds the page to it).
"""

from __future__ import annotations

from dataclasses import dataclass

from soaring_common.settings import Setting, declared, markdown_table

MAX_GAP = Setting(
    name='max_gap_s', kind=float, default=60.0, unit='s', low=0.0, low_open=True,
    doc='longest time between two fixes that still gives a ground velocity (a longer chord '
        'averages over many dynamic-soaring cycles); the project\'s choice')
GROUND_SPEED_FROM = Setting(
    name='ground_speed_from', kind=str, default='fixes', choices=('fixes', 'logger'),
    doc='V_g from the distance between consecutive fixes (Richardson et al. 2018; default) '
        'or the logger\'s ground-speed column (direction from the fixes either way)')
WATER_SPEED = Setting(
    name='water_speed_below_mps', kind=float, default=3.0, unit='m/s', low=0.0,
    doc='a step slower over the ground is a bird on the water, left out (a sitting albatross '
        'drifts at 1-2 m/s, a flying one rarely falls below 5); the project\'s choice')
WIND_U = Setting(name='wind_u_column', kind=str, default='',
                 doc='the eastward wind column; empty: the Env-DATA annotation "... Wind '
                     '(H m above Ground U Component)" of the file')
WIND_V = Setting(name='wind_v_column', kind=str, default='',
                 doc='the northward wind column (empty: as wind_u_column)')
WIND_HEIGHT = Setting(name='wind_height_m', kind=float, default=None, nullable=True, unit='m',
                      low=0.0, low_open=True,
                      doc='height of the annotated wind; none: the H of its column name')
Z_REF = Setting(name='z_ref_m', kind=float, default=10.0, unit='m', low=0.0, low_open=True,
                doc='reference height of VW_ref: the paper\'s supplement, for the comparison '
                    'with Richardson et al. (z_ref = 10 m)')
H0 = Setting(name='h0_m', kind=float, default=0.03, unit='m', low=0.0, low_open=True,
             doc='roughness height of the log profile W(z) = VW_ref ln(z/h0)/ln(z_ref/h0) '
                 'that scales the annotated wind: the paper\'s supplement (h0 = 0.03 m)')
LEEWAY_FACTOR = Setting(
    name='leeway_factor', kind=float, default=0.51, low=0.0,
    doc='air velocity = ground velocity - leeway_factor W(leeway_height_m) in the wind\'s '
        'direction: Richardson et al. (2018)\'s fit of the wind-induced leeway')
LEEWAY_HEIGHT = Setting(
    name='leeway_height_m', kind=float, default=5.0, unit='m', low=0.0, low_open=True,
    doc='the height of the wind in the leeway (Richardson et al. 2018: 5 m)')
DIRECTION = Setting(
    name='direction_filter', kind=str, default='upwind', choices=('upwind', 'all'),
    doc='upwind: the paper\'s subset, flying upwind or across-wind while facing the wind (in '
        'the wind\'s frame, as the ESC samples are cut: 0 < psi < 180 deg and dy/dt > 0); '
        'all: every flight step')


@dataclass(frozen=True, kw_only=True)
class MovebankSettings:
    """How fixes become field samples (``--field-set NAME=VALUE`` of ``soaring compare``)."""

    max_gap_s: float = MAX_GAP.field()
    ground_speed_from: str = GROUND_SPEED_FROM.field()
    water_speed_below_mps: float = WATER_SPEED.field()
    wind_u_column: str = WIND_U.field()
    wind_v_column: str = WIND_V.field()
    wind_height_m: float | None = WIND_HEIGHT.field()
    z_ref_m: float = Z_REF.field()
    h0_m: float = H0.field()
    leeway_factor: float = LEEWAY_FACTOR.field()
    leeway_height_m: float = LEEWAY_HEIGHT.field()
    direction_filter: str = DIRECTION.field()


SETTINGS = declared(MovebankSettings)
"""The declarations by name (for checking ``--field-set`` and for the docs)."""


def settings_table() -> str:
    """The Markdown table of the settings, as docs/comparison.md shows it."""
    return markdown_table(SETTINGS.values())

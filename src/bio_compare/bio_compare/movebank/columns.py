"""Movebank column names, spelled either way, and the wind annotation found among them.

Movebank's web export names columns with '-' (``location-long``, ``individual-local-identifier``)
and its environmental annotation (Env-DATA) with spaces and brackets (``ECMWF ERA5 SL Wind (10 m
above Ground U Component)``); R's ``move`` package and ``read.csv`` turn every other character
into '.' (``location.long``, ``ECMWF.ERA5.SL.Wind..10.m.above.Ground.U.Component.``). A name is
matched by its *key*: lower case, every run of other characters one '-'.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

from ..field_data import FieldDataError

TIMESTAMP = 'timestamp'
LONGITUDE = 'location-long'
LATITUDE = 'location-lat'
INDIVIDUAL = ('individual-local-identifier', 'tag-local-identifier')
"""The track's key: the individual, else the tag (Movebank's attribute dictionary)."""
HEIGHTS = ('height-above-ellipsoid', 'height-above-msl', 'height-above-ground-level',
           'height-raw')
"""Height columns: read and reported, not used (V_g is horizontal, as Richardson et al. take
it)."""
GROUND_SPEED = 'ground-speed'
VISIBLE = 'visible'
"""Movebank's outlier flag: ``false`` rows were marked as outliers in Movebank."""
TAXON = 'individual-taxon-canonical-name'
ACTIVITY = ('behavioural-classification', 'behavioral-classification', 'activity')
"""A per-fix activity label; a fix labelled as on the water (``ON_WATER_LABELS``) is left out."""
ON_WATER_LABELS = frozenset({'sitting', 'on water', 'on-water', 'water', 'wet', 'resting',
                             'swimming', 'floating'})
SPECIES_OF_TAXON = {'diomedea exulans': 'WAN', 'thalassarche melanophris': 'BBA',
                    'thalassarche melanophrys': 'BBA', 'thalassarche chrysostoma': 'GHA'}
"""The paper's species codes of the taxa it compares (Pennycuick 1982; Richardson et al. 2018)."""
_WIND = re.compile(r'wind-(?P<height>\d+)-m-above-ground-(?P<component>[uv])-component')


def key(name: str) -> str:
    """The spelling-free key of a column name: 'location.long' and 'location-long' give
    'location-long'."""
    return re.sub(r'[^a-z0-9]+', '-', name.lower()).strip('-')


@dataclass(frozen=True, kw_only=True)
class WindColumns:
    """The annotation's u (eastward) and v (northward) wind columns and their height."""

    u: str
    v: str
    height_m: float


class Columns:
    """The columns of one Movebank file, found by key."""

    def __init__(self, names: Iterable[str], source: str) -> None:
        self.names = list(names)
        self.source = source
        self._by_key: dict[str, str] = {}
        for name in self.names:
            self._by_key.setdefault(key(name), name)

    def find(self, *keys: str) -> str | None:
        """The file's name of the first of ``keys`` it has, or None."""
        return next((self._by_key[k] for k in keys if k in self._by_key), None)

    def require(self, *keys: str) -> str:
        """The file's name of the first of ``keys``; FieldDataError naming it if none."""
        found = self.find(*keys)
        if found is None:
            spelled = ' or '.join(repr(k) for k in keys)
            raise FieldDataError(f'{self.source}: missing column {spelled} (a Movebank export '
                                 "has it; '-' or '.' in the name are both read)")
        return found

    def named(self, name: str) -> str:
        """A column the user named (any spelling); FieldDataError if the file has none."""
        found = self.find(key(name))
        if found is None:
            raise FieldDataError(f'{self.source}: no column {name!r}')
        return found

    def wind(self, u_name: str = '', v_name: str = '',
             height_m: float | None = None) -> WindColumns | None:
        """The wind annotation: the named u/v columns (with ``height_m``, else the height in
        their names), or the one u/v pair of an Env-DATA name such as 'ECMWF ERA5 SL Wind
        (10 m above Ground U Component)'. None when the file has no wind; FieldDataError when
        it is ambiguous or half there."""
        if u_name or v_name:
            if not (u_name and v_name):
                raise FieldDataError('name both wind columns (wind_u_column and wind_v_column)')
            u, v = self.named(u_name), self.named(v_name)
            height = height_m if height_m is not None else _height_in(u, v, self.source)
            return WindColumns(u=u, v=v, height_m=height)
        pairs: dict[tuple[str, str], dict[str, str]] = {}
        for name in self.names:
            match = _WIND.search(key(name))
            if match:
                stem = key(name)[:match.start()] + match.group('height')
                pairs.setdefault((stem, match.group('height')), {})[match.group('component')] \
                    = name
        if not pairs:
            return None
        whole = {k: p for k, p in pairs.items() if set(p) == {'u', 'v'}}
        if not whole:
            raise FieldDataError(f'{self.source}: the wind annotation has only a '
                                 f'{next(iter(next(iter(pairs.values()))))} component column')
        if len(whole) > 1:
            found = ', '.join(p['u'] for p in whole.values())
            raise FieldDataError(f'{self.source}: several wind annotations ({found}); choose '
                                 'one with wind_u_column= and wind_v_column=')
        (_, height), pair = next(iter(whole.items()))
        return WindColumns(u=pair['u'], v=pair['v'],
                           height_m=height_m if height_m is not None else float(height))


def _height_in(u: str, v: str, source: str) -> float:
    match = _WIND.search(key(u)) or _WIND.search(key(v))
    if match is None:
        raise FieldDataError(f'{source}: the height of wind columns {u!r}, {v!r} is not in '
                             'their names; give it with wind_height_m=')
    return float(match.group('height'))

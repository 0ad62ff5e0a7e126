"""A Movebank CSV (plain or gzip) as one track of fixes per individual, in time order, with
every row left out counted by why."""

from __future__ import annotations

import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ..field_data import FieldDataError
from .columns import (
    ACTIVITY,
    GROUND_SPEED,
    HEIGHTS,
    INDIVIDUAL,
    LATITUDE,
    LONGITUDE,
    ON_WATER_LABELS,
    SPECIES_OF_TAXON,
    TAXON,
    TIMESTAMP,
    VISIBLE,
    Columns,
    WindColumns,
)

FIX_DROPS = ('no position', 'bad timestamp', 'marked outlier', 'duplicate', 'out of order')
"""Why a row is not a fix of its track, in the order checked: no finite longitude and latitude
in range; a timestamp that is not a date; ``visible`` false (marked as an outlier in
Movebank); the time of the fix before it in the file (same individual); earlier than it."""


@dataclass(frozen=True, kw_only=True)
class Track:
    """One individual's fixes, in time order: times in s (UTC, from the epoch), positions in
    deg, the annotated wind (m/s, NaN where missing), the logger's ground speed (m/s; NaN
    without the column) and whether an activity label says the bird is on the water."""

    individual: str
    species: str
    t_s: np.ndarray
    lon_deg: np.ndarray
    lat_deg: np.ndarray
    u_mps: np.ndarray
    v_mps: np.ndarray
    logger_speed_mps: np.ndarray
    on_water_label: np.ndarray

    def __len__(self) -> int:
        return len(self.t_s)


@dataclass(frozen=True, kw_only=True)
class TrackFile:
    """The tracks of one file, what was read from it, and the rows dropped by reason."""

    source: str
    rows: int
    tracks: list[Track]
    wind: WindColumns | None
    used: dict[str, str] = field(default_factory=dict)
    """What each role was read from: 'timestamp' -> the file's column name, ..."""
    dropped: dict[str, int] = field(default_factory=dict)


def read_tracks(path: Path, *, wind_u_column: str = '', wind_v_column: str = '',
                wind_height_m: float | None = None) -> TrackFile:
    """Read a Movebank export; FieldDataError in one line for a missing file, a file that is
    not CSV, a missing column (named) or a file with no fix left."""
    path = Path(path)
    frame = _read_csv(path)
    cols = Columns(frame.columns, str(path))
    used = {'timestamp': cols.require(TIMESTAMP), 'longitude': cols.require(LONGITUDE),
            'latitude': cols.require(LATITUDE), 'individual': cols.require(*INDIVIDUAL)}
    optional = {'height': cols.find(*HEIGHTS), 'ground speed': cols.find(GROUND_SPEED),
                'visible': cols.find(VISIBLE), 'taxon': cols.find(TAXON),
                'activity': cols.find(*ACTIVITY)}
    used |= {role: name for role, name in optional.items() if name is not None}
    wind = cols.wind(wind_u_column, wind_v_column, wind_height_m)
    if wind is not None:
        used |= {'wind u': wind.u, 'wind v': wind.v}
    if frame.empty:
        raise FieldDataError(f'{path} has no data rows')
    table, dropped = _fixes(frame, used)
    if table.empty:
        raise FieldDataError(f'{path}: no fix left of its {len(frame):,} rows ('
                             + ', '.join(f'{why} {n:,}' for why, n in dropped.items() if n) + ')')
    tracks = [_track(str(name), rows) for name, rows in table.groupby('individual', sort=True)]
    return TrackFile(source=str(path), rows=len(frame), tracks=tracks, wind=wind, used=used,
                     dropped=dropped)


def _read_csv(path: Path) -> pd.DataFrame:
    if not path.is_file():
        raise FieldDataError(f'no such Movebank file: {path}')
    try:
        return pd.read_csv(path, dtype=str, keep_default_na=False, compression='infer')
    except pd.errors.EmptyDataError:
        raise FieldDataError(f'{path} is empty (no header)') from None
    except (OSError, EOFError, zlib.error, UnicodeDecodeError, ValueError) as exc:
        reason = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise FieldDataError(f'cannot read {path} as a Movebank CSV: {reason}') from None


def _numbers(column: pd.Series) -> np.ndarray:
    return pd.to_numeric(column.str.strip(), errors='coerce').to_numpy(dtype=np.float64)


def _fixes(frame: pd.DataFrame, used: dict[str, str]) -> tuple[pd.DataFrame, dict[str, int]]:
    """The rows that are fixes, as a table of typed columns, and the others counted."""
    lon, lat = _numbers(frame[used['longitude']]), _numbers(frame[used['latitude']])
    when = pd.to_datetime(frame[used['timestamp']].str.strip(), utc=True, format='ISO8601',
                          errors='coerce')
    t_s = ((when - pd.Timestamp(0, tz='UTC')) / pd.Timedelta(seconds=1)).to_numpy(np.float64)
    table = pd.DataFrame({
        'individual': frame[used['individual']].str.strip(), 't_s': t_s, 'lon': lon, 'lat': lat,
        'u': _numbers(frame[used['wind u']]) if 'wind u' in used else np.nan,
        'v': _numbers(frame[used['wind v']]) if 'wind v' in used else np.nan,
        'logger_speed': _numbers(frame[used['ground speed']]) if 'ground speed' in used
        else np.nan,
        'water': frame[used['activity']].str.strip().str.lower().isin(ON_WATER_LABELS)
        if 'activity' in used else False,
        'species': frame[used['taxon']].str.strip().map(
            lambda taxon: SPECIES_OF_TAXON.get(taxon.lower(), taxon))
        if 'taxon' in used else ''})
    positioned = (np.isfinite(lon) & np.isfinite(lat) & (np.abs(lon) <= 180.0)
                  & (np.abs(lat) <= 90.0))
    timed = np.isfinite(t_s)
    visible = (frame[used['visible']].str.strip().str.lower() != 'false').to_numpy() \
        if 'visible' in used else np.ones(len(frame), dtype=bool)
    dropped = dict.fromkeys(FIX_DROPS, 0)
    dropped['no position'] = int((~positioned).sum())
    dropped['bad timestamp'] = int((positioned & ~timed).sum())
    dropped['marked outlier'] = int((positioned & timed & ~visible).sum())
    table = table[positioned & timed & visible]
    latest_before = table.groupby('individual', sort=False)['t_s'].transform(
        lambda t: t.cummax().shift(1, fill_value=-np.inf))
    dropped['duplicate'] = int((table['t_s'] == latest_before).sum())
    dropped['out of order'] = int((table['t_s'] < latest_before).sum())
    return table[table['t_s'] > latest_before], dropped


def _track(individual: str, rows: pd.DataFrame) -> Track:
    species = sorted(set(rows['species']) - {''})
    return Track(individual=individual, species=species[0] if species else '',
                 t_s=rows['t_s'].to_numpy(), lon_deg=rows['lon'].to_numpy(),
                 lat_deg=rows['lat'].to_numpy(), u_mps=rows['u'].to_numpy(np.float64),
                 v_mps=rows['v'].to_numpy(np.float64),
                 logger_speed_mps=rows['logger_speed'].to_numpy(np.float64),
                 on_water_label=rows['water'].to_numpy(bool))

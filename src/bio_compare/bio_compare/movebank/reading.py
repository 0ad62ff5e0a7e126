"""A Movebank file into the field samples of the comparison, with a summary of what was read
and what was left out at each stage."""

from __future__ import annotations

from collections import Counter
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..field_data import FieldDataError, FieldSamples
from .settings import MovebankSettings
from .steps import track_steps
from .tracks import read_tracks


@dataclass(frozen=True, kw_only=True)
class MovebankField:
    """The field samples (V_a, V_g, V_wf, VW_ref in m/s, species) and the summary of how they
    were made (``summary``: JSON-ready; ``lines``: the same in words)."""

    samples: FieldSamples
    summary: dict[str, Any]

    @property
    def lines(self) -> list[str]:
        return summary_lines(self.summary)


def read_movebank(path: Path, settings: MovebankSettings | None = None) -> MovebankField:
    """The field samples of a Movebank export; FieldDataError in one line when the file cannot
    be read, lacks a column, has no wind annotation or leaves no flight."""
    settings = settings or MovebankSettings()
    tracks = read_tracks(path, wind_u_column=settings.wind_u_column,
                         wind_v_column=settings.wind_v_column,
                         wind_height_m=settings.wind_height_m)
    if tracks.wind is None:
        raise FieldDataError(f'{path}: no wind annotation (a Movebank Env-DATA pair such as '
                             '"ECMWF ERA5 SL Wind (10 m above Ground U Component)" and its V '
                             'Component, or name the columns with wind_u_column= and '
                             'wind_v_column=)')
    steps = track_steps(tracks.tracks, tracks.wind.height_m, settings)
    flight = len(steps.columns['V_g'])
    keep = steps.columns['upwind'] if settings.direction_filter == 'upwind' \
        else np.ones(flight, dtype=bool)
    fixes = sum(len(t) for t in tracks.tracks)
    summary = {
        'source': str(path), 'rows': tracks.rows, 'columns': tracks.used,
        'wind_height_m': tracks.wind.height_m, 'settings': asdict(settings),
        'tracks': len(tracks.tracks), 'fixes': fixes, 'fixes_dropped': tracks.dropped,
        'steps': steps.steps, 'steps_dropped': steps.dropped, 'flight_steps': flight,
        'subset': int(keep.sum()), 'per_track': _per_track(tracks.tracks, steps.columns, keep)}
    if flight == 0:
        raise FieldDataError(f'{path}: no flight left: of its {steps.steps:,} steps between '
                             f'fixes, left out: {_counted(steps.dropped)}')
    if not keep.any():
        raise FieldDataError(f'{path}: none of its {flight:,} flight steps is in the paper\'s '
                             'subset (upwind or across-wind facing the wind); '
                             'direction_filter=all keeps them all')
    columns = {name: steps.columns[name][keep] for name in ('V_a', 'V_g', 'V_wf', 'VW_ref')}
    columns['species'] = steps.columns['species'][keep]
    return MovebankField(samples=FieldSamples(columns=columns, source=str(path)),
                         summary=summary)


def _per_track(tracks, columns: dict[str, np.ndarray], keep: np.ndarray) -> list[dict]:
    flight = Counter(columns['individual'].tolist())
    kept = Counter(columns['individual'][keep].tolist())
    return [{'individual': t.individual, 'species': t.species, 'fixes': len(t),
             'flight_steps': flight[t.individual], 'samples': kept[t.individual]}
            for t in tracks]


def _counted(counts: dict[str, int]) -> str:
    shown = [f'{why} {n:,}' for why, n in counts.items() if n]
    return ', '.join(shown) if shown else 'none'


def summary_lines(summary: dict[str, Any]) -> list[str]:
    """What was read and left out, stage by stage, in words."""
    s, used = summary['settings'], summary['columns']
    lines = [f'movebank {summary["source"]}: {summary["rows"]:,} rows, {summary["tracks"]} '
             f'tracks, wind {used["wind u"]!r} / {used["wind v"]!r} at '
             f'{summary["wind_height_m"]:g} m']
    if 'height' in used:
        lines.append(f'  height column {used["height"]!r} read, not used (V_g is horizontal, '
                     'as Richardson et al. 2018 take it)')
    lines.append(f'  fixes: {summary["fixes"]:,} kept; left out: '
                 f'{_counted(summary["fixes_dropped"])}')
    lines.append(f'  steps between fixes: {summary["steps"]:,}; left out: '
                 f'{_counted(summary["steps_dropped"])} (gap > {s["max_gap_s"]:g} s, on the '
                 f'water below {s["water_speed_below_mps"]:g} m/s or labelled)')
    lines.append(f'  flight steps: {summary["flight_steps"]:,}; in the paper\'s subset '
                 f'(direction_filter {s["direction_filter"]}): {summary["subset"]:,}')
    return lines

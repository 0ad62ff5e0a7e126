"""The field reference of ``soaring compare --field``: a samples CSV (``PATH``) or a Movebank
export (``movebank:PATH``), as a dataset, with what was read and left out on the way."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from soaring_common.settings import check_mapping

from . import richardson
from .datasets import Dataset, field_dataset
from .field_data import read_samples
from .movebank import SETTINGS, MovebankSettings, read_movebank

MOVEBANK_PREFIX = 'movebank:'


@dataclass(frozen=True, kw_only=True)
class FieldReference:
    """The field dataset, the summary (JSON-ready; empty for a samples CSV) and its lines."""

    dataset: Dataset
    summary: dict[str, Any] = field(default_factory=dict)
    lines: list[str] = field(default_factory=list)
    tracks: list[dict[str, Any]] = field(default_factory=list)


def movebank_settings(values: dict[str, Any]) -> MovebankSettings:
    """``--field-set`` values checked by their declarations (ValueError in one line)."""
    return MovebankSettings(**check_mapping(SETTINGS, values, where='--field-set '))


def read_field(spec: str, style: str, settings: MovebankSettings,
               vwref_below_mps: float | None) -> FieldReference:
    """The field dataset of ``spec``, cut at VW_ref < ``vwref_below_mps`` in the richardson
    style (None: no cut); ValueError/FieldDataError in one line."""
    lines: list[str] = []
    summary: dict[str, Any] = {}
    tracks: list[dict[str, Any]] = []
    if spec.startswith(MOVEBANK_PREFIX):
        read = read_movebank(Path(spec[len(MOVEBANK_PREFIX):]), settings)
        samples, lines = read.samples, read.lines
        summary = {k: v for k, v in read.summary.items() if k != 'per_track'}
        tracks = read.summary['per_track']
    else:
        samples = read_samples(Path(spec), style)
    dataset = field_dataset(samples)
    if style == 'richardson' and vwref_below_mps is not None:
        kept = richardson.below_reference_wind(dataset, vwref_below_mps)
        lines.append(f'field samples: {len(kept):,} of {len(dataset):,} with VW_ref < '
                     f'{vwref_below_mps:g} m/s')
        summary['VW_ref_below_mps'], summary['samples'] = vwref_below_mps, len(kept)
        if len(kept) < 2:
            raise ValueError(f'{spec}: fewer than 2 samples with VW_ref < '
                             f'{vwref_below_mps:g} m/s')
        dataset = kept
    summary.setdefault('samples', len(dataset))
    return FieldReference(dataset=dataset, summary=summary, lines=lines, tracks=tracks)

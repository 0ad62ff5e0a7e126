"""Reading a Movebank export: tracks per individual in time order, every row left out
counted (against the generator's own count of what it spoiled), and one-line refusals."""

from __future__ import annotations

import gzip
import re
from pathlib import Path

import numpy as np
import pytest
from movebank_tracks import generate, write

from bio_compare.field_data import FieldDataError
from bio_compare.movebank import read_movebank
from bio_compare.movebank.tracks import read_tracks


def test_every_spoiled_row_is_counted_and_tracks_are_in_time_order(tmp_path: Path) -> None:
    truth = write(tmp_path / 'tracks.csv.gz')
    tracks = read_tracks(tmp_path / 'tracks.csv.gz')
    assert tracks.dropped == {'bad timestamp': 0} | truth.drops
    assert [t.individual for t in tracks.tracks] == ['WAN-01', 'WAN-02', 'WAN-03', 'WAN-04']
    assert {t.species for t in tracks.tracks} == {'WAN'}  # Diomedea exulans
    assert tracks.used['latitude'] == 'location.lat'  # the column spelled with '.'
    for track in tracks.tracks:
        assert np.all(np.diff(track.t_s) > 0)
    steps = sum(len(t) - 1 for t in tracks.tracks)
    assert steps == len(truth.rows)  # the kept fixes are exactly the generator's


def test_plain_and_gzip_read_alike(tmp_path: Path) -> None:
    text, _ = generate(birds=2, legs=2, steps_per_leg=20)
    (tmp_path / 'a.csv').write_text(text)
    (tmp_path / 'a.csv.gz').write_bytes(gzip.compress(text.encode()))
    plain, packed = read_movebank(tmp_path / 'a.csv'), read_movebank(tmp_path / 'a.csv.gz')
    for name in ('V_a', 'V_g', 'V_wf', 'VW_ref'):
        assert np.array_equal(plain.samples.columns[name], packed.samples.columns[name])


def _lines(text: str, keep: int) -> str:
    return '\n'.join(text.splitlines()[:keep]) + '\n'


@pytest.mark.parametrize('spoil, message', [
    (lambda t: t.replace('location-long', 'longitude', 1),
     "missing column 'location-long'"),
    (lambda t: t.replace('individual-local-identifier', 'bird', 1)
     .replace('tag-local-identifier', 'tag', 1),
     "missing column 'individual-local-identifier' or 'tag-local-identifier'"),
    (lambda t: _lines(t, 1), 'has no data rows'),
    (lambda t: '', 'is empty (no header)'),
])
def test_bad_files_get_one_line(tmp_path: Path, spoil, message: str) -> None:
    text, _ = generate(birds=1, legs=1, steps_per_leg=10, spoil=False)
    path = tmp_path / 'bad.csv'
    path.write_text(spoil(text))
    with pytest.raises(FieldDataError, match=re.escape(message)) as err:
        read_movebank(path)
    assert '\n' not in str(err.value)


def test_files_that_are_not_movebank_csv(tmp_path: Path) -> None:
    text, _ = generate(birds=1, legs=1, steps_per_leg=10, spoil=False)
    packed = gzip.compress(text.encode())
    (tmp_path / 'cut.csv.gz').write_bytes(packed[:len(packed) // 2])
    (tmp_path / 'noise.csv').write_bytes(bytes(range(256)) * 4)
    for name in ('cut.csv.gz', 'noise.csv'):
        with pytest.raises(FieldDataError, match='cannot read .* as a Movebank CSV|missing'):
            read_movebank(tmp_path / name)
    with pytest.raises(FieldDataError, match='no such Movebank file'):
        read_movebank(tmp_path / 'absent.csv')


def test_no_fix_no_wind_and_no_flight_say_why(tmp_path: Path) -> None:
    text, _ = generate(birds=1, legs=1, steps_per_leg=10, spoil=False)
    header, *rows = text.splitlines()
    cells = [r.split(',') for r in rows]
    no_fix = tmp_path / 'no_fix.csv'
    no_fix.write_text('\n'.join([header] + [','.join(c[:3] + ['', ''] + c[5:]) for c in cells]))
    n = len(cells)
    with pytest.raises(FieldDataError, match=rf'no fix left of its {n} rows \(no position {n}\)'):
        read_movebank(no_fix)
    no_wind = tmp_path / 'no_wind.csv'
    no_wind.write_text('\n'.join([','.join(header.split(',')[:10])]
                                 + [','.join(c[:10]) for c in cells]))
    with pytest.raises(FieldDataError, match='no wind annotation'):
        read_movebank(no_wind)
    bare = read_tracks(no_wind)  # the tracks themselves read without the annotation
    assert bare.wind is None and len(bare.tracks[0]) == n
    sitting = tmp_path / 'sitting.csv'
    sitting.write_text('\n'.join([header] + [','.join(c[:6] + ['sitting'] + c[7:])
                                             for c in cells]))
    with pytest.raises(FieldDataError, match=f'no flight left: .*on the water {n - 1}'):
        read_movebank(sitting)

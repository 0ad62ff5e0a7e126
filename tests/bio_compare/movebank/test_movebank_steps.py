"""The Movebank reader recovers the generator's V_g, V_wf, V_a and VW_ref (tests/bio_compare/
movebank/movebank_tracks.py: a known kinematic model in a known wind), counts every step it
leaves out, and matches a case worked by hand."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from movebank_tracks import write

from bio_compare.movebank import MovebankSettings, read_movebank
from bio_compare.movebank.steps import track_steps
from bio_compare.movebank.tracks import read_tracks

TOLERANCE = 0.01
"""The issue's 1%. The method's own limit here is ~0.07%: positions printed to 1e-7 deg (1 cm)
over steps of 20 m and more."""


@pytest.mark.parametrize('height_m', [10.0, 100.0])
def test_the_true_quantities_are_recovered(tmp_path: Path, height_m: float) -> None:
    truth = write(tmp_path / 'tracks.csv.gz', annotation_height_m=height_m)
    tracks = read_tracks(tmp_path / 'tracks.csv.gz')
    assert tracks.wind.height_m == height_m
    steps = track_steps(tracks.tracks, tracks.wind.height_m, MovebankSettings())
    flight = truth.flight()
    assert len(steps.columns['V_g']) == len(flight)
    for name in ('V_g', 'V_a', 'VW_ref'):
        true = np.array([r[name] for r in flight])
        assert np.max(np.abs(steps.columns[name] - true) / true) < TOLERANCE, name
    # V_wf crosses zero (across-wind): its error is held to 1% of the wind speed
    true_wf = np.array([r['V_wf'] for r in flight])
    VW_ref = np.array([r['VW_ref'] for r in flight])
    assert np.max(np.abs(steps.columns['V_wf'] - true_wf) / VW_ref) < TOLERANCE
    assert np.abs(true_wf).max() > 10.0 and (true_wf > 0).any() and (true_wf < 0).any()
    # the paper's subset: moving upwind and facing the wind, step for step
    upwind = np.array([r['upwind'] for r in flight])
    assert 0.2 < upwind.mean() < 0.5
    assert np.array_equal(steps.columns['upwind'], upwind)
    kinds = [r['kind'] for r in truth.rows]
    assert steps.dropped == {'gap': kinds.count('gap'), 'no ground speed': 0,
                             'on the water': kinds.count('sitting'),
                             'no wind': kinds.count('no wind'), 'calm': 0}


def test_a_step_worked_by_hand(tmp_path: Path) -> None:
    """Two fixes on the equator 0.001 deg of longitude apart, 10 s: 0.001 deg of the WGS84
    equator (a = 6378137 m) is 111.3195 m, so V_g = 11.13195 m/s eastward. The wind blows
    west at 8 m/s at 10 m: VW_ref = 8 (z_ref = 10 m), V_wf = -8 (a headwind, flying straight
    upwind). W(5 m) = 8 ln(5/0.03)/ln(10/0.03) = 7.04544 m/s, so the leeway is 0.51 of it
    toward the west, and V_a = 11.13195 + 3.59317 = 14.72512 m/s."""
    csv = tmp_path / 'two.csv'
    csv.write_text('timestamp,location-long,location-lat,individual-local-identifier,'
                   'u10,v10\n'
                   '2020-01-01 00:00:00.000,0.0,0.0,bird,-8,0\n'
                   '2020-01-01 00:00:10.000,0.001,0.0,bird,-8,0\n')
    read = read_movebank(csv, MovebankSettings(wind_u_column='u10', wind_v_column='v10',
                                               wind_height_m=10.0))
    c = read.samples.columns
    V_g = 6378137.0 * math.radians(0.001) / 10.0
    W5 = 8.0 * math.log(5 / 0.03) / math.log(10 / 0.03)
    assert c['V_g'][0] == pytest.approx(V_g, rel=1e-9)
    assert c['VW_ref'][0] == pytest.approx(8.0, rel=1e-12)
    assert c['V_wf'][0] == pytest.approx(-8.0, rel=1e-9)
    assert c['V_a'][0] == pytest.approx(V_g + 0.51 * W5, rel=1e-9)
    assert (V_g, W5) == pytest.approx((11.131949, 7.045440), abs=1e-6)


def test_the_settings_change_what_they_say(tmp_path: Path) -> None:
    """A longer max gap keeps the gap steps (then too slow: on the water); no leeway gives
    V_a = V_g; all directions keep every flight step; the logger's speed column is used."""
    truth = write(tmp_path / 'tracks.csv', steps_per_leg=40)
    default = read_movebank(tmp_path / 'tracks.csv').summary
    wide = read_movebank(tmp_path / 'tracks.csv', MovebankSettings(max_gap_s=1e4)).summary
    assert wide['steps_dropped']['gap'] == 0
    assert wide['steps_dropped']['on the water'] == (default['steps_dropped']['on the water']
                                                     + default['steps_dropped']['gap'])
    plain = read_movebank(tmp_path / 'tracks.csv',
                          MovebankSettings(leeway_factor=0.0, direction_filter='all'))
    assert np.allclose(plain.samples.columns['V_a'], plain.samples.columns['V_g'])
    assert len(plain.samples) == len(truth.flight())

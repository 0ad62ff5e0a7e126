"""Every definition of the sampled ground speed and wind along the flight, on known answers."""

from __future__ import annotations

import numpy as np
import pytest

from soaring_sim.core.sample_quantities import (
    DEFAULT_GROUND_SPEED,
    DEFAULT_WIND_ALONG,
    ground_speed,
    ground_speed_3d_mps,
    horizontal_ground_speed_mps,
    wind_along_flight,
    wind_along_heading_mps,
    wind_along_track_mps,
)


def test_a_3_4_track_gives_ground_speed_5_and_four_fifths_of_the_headwind() -> None:
    assert horizontal_ground_speed_mps(3.0, 4.0) == pytest.approx(5.0)
    assert ground_speed_3d_mps(3.0, 4.0, 12.0) == pytest.approx(13.0)
    assert wind_along_track_mps(3.0, 4.0, 10.0) == pytest.approx(-8.0)  # -VW_ref 4/5


@pytest.mark.parametrize(('xdot', 'ydot', 'expected'), [
    (0.0, 7.0, -10.0),   # straight upwind over the ground: all headwind
    (0.0, -7.0, 10.0),   # straight downwind: all tailwind
    (7.0, 0.0, 0.0),     # across the wind
    (-3.0, -4.0, 8.0),   # 4/5 downwind
    (0.0, 0.0, 0.0),     # no motion over the ground: no track, no wind along it
])
def test_the_wind_along_the_track_is_the_cosine_to_the_wind(xdot: float, ydot: float,
                                                             expected: float) -> None:
    assert wind_along_track_mps(xdot, ydot, 10.0) == pytest.approx(expected, abs=1e-12)


def test_the_wind_along_the_heading_is_minus_VW_ref_sin_psi() -> None:
    psi = np.radians([90.0, 0.0, 270.0, 30.0])
    np.testing.assert_allclose(wind_along_heading_mps(psi, 6.0), [-6.0, 0.0, 6.0, -3.0],
                               atol=1e-12)


def test_definitions_by_name_on_stored_columns() -> None:
    columns = {'xdot': np.array([3.0, 0.0]), 'ydot': np.array([4.0, 2.0]),
               'zdot': np.array([12.0, 0.0]), 'psi_deg': np.array([90.0, 180.0]),
               'VW_ref_mps': np.array([10.0, 5.0])}
    assert (DEFAULT_GROUND_SPEED, DEFAULT_WIND_ALONG) == ('horizontal', 'track')
    np.testing.assert_allclose(ground_speed(columns), [5.0, 2.0])
    np.testing.assert_allclose(ground_speed(columns, '3d'), [13.0, 2.0])
    np.testing.assert_allclose(wind_along_flight(columns), [-8.0, -5.0])
    np.testing.assert_allclose(wind_along_flight(columns, 'heading'), [-10.0, 0.0], atol=1e-12)
    with pytest.raises(ValueError, match=r"unknown ground speed 'gps'"):
        ground_speed(columns, 'gps')
    with pytest.raises(ValueError, match=r"unknown wind along the flight 'course'"):
        wind_along_flight(columns, 'course')


@pytest.mark.parametrize('name', ['zzz', '2d', 'a', 'track', 'Horizontal'])
def test_only_the_named_ground_speeds_are_known(name: str) -> None:
    """A name that sorts before, between or after the known ones is refused, not taken for
    a neighbour (and names are not case-folded)."""
    columns = {'xdot': np.array([3.0]), 'ydot': np.array([4.0]), 'zdot': np.array([12.0])}
    with pytest.raises(ValueError, match='unknown ground speed'):
        ground_speed(columns, name)


@pytest.mark.parametrize('name', ['zzz', 'a', 'horizontal', 'tracks', 'Track'])
def test_only_the_named_winds_along_the_flight_are_known(name: str) -> None:
    columns = {'xdot': np.array([3.0]), 'ydot': np.array([4.0]), 'psi_deg': np.array([90.0]),
               'VW_ref_mps': np.array([10.0])}
    with pytest.raises(ValueError, match='unknown wind along the flight'):
        wind_along_flight(columns, name)


def test_a_slow_track_has_its_direction_too() -> None:
    """At 0.5 m/s over the ground (below 1 m/s) straight upwind, the wind along the track is
    still the whole headwind: only a bird at rest has no track."""
    assert wind_along_track_mps(0.0, 0.5, 10.0) == pytest.approx(-10.0)
    assert wind_along_track_mps(0.3, -0.4, 10.0) == pytest.approx(8.0)


def test_a_definition_given_as_a_new_string_is_still_known() -> None:
    """Names compared by value, not identity: a name built at run time (as argparse gives
    one) reads as its literal."""
    columns = {'xdot': np.array([3.0]), 'ydot': np.array([4.0]), 'zdot': np.array([12.0]),
               'psi_deg': np.array([90.0]), 'VW_ref_mps': np.array([10.0])}
    built = {n: ''.join(list(n)) for n in ('horizontal', '3d', 'track', 'heading')}
    assert all(built[n] is not n for n in built)
    np.testing.assert_allclose(ground_speed(columns, built['horizontal']), [5.0])
    np.testing.assert_allclose(ground_speed(columns, built['3d']), [13.0])
    np.testing.assert_allclose(wind_along_flight(columns, built['track']), [-8.0])
    np.testing.assert_allclose(wind_along_flight(columns, built['heading']), [-10.0])

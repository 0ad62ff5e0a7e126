"""The sampled quantities of the ESC dataset, each definition with its source.

A sampled instant is stored (``/sweep/sample`` of a sweep bag, see soaring_sim.sweep.bag) with
what every definition below needs: the inertial velocity (xdot, ydot, zdot) in m/s, the
air-relative heading ``psi_deg`` (deg; psi = 90 deg flies straight upwind), the reference wind
``VW_ref_mps`` (m/s) and the wind W at the bird's height (m/s). The wind blows toward -y.

Ground speed V_g (``GROUND_SPEEDS``):

- ``'horizontal'`` (default): sqrt(xdot^2 + ydot^2), the speed over the ground. Richardson,
  Wakefield & Phillips (2018, Movement Ecology 6:3), whose data the paper compares with, take
  ground speed from GPS fixes as the magnitude of the horizontal ground velocity (their Fig. 7:
  "ground speed (magnitude of ground velocity) and flight direction relative to the wind
  direction", plotted as its across-wind and upwind components). Pennycuick's (1982)
  ornithodolite ground speed is horizontal too, so V_g - V_a uses it by default.
- ``'3d'``: sqrt(xdot^2 + ydot^2 + zdot^2), the norm of the inertial velocity (the ``V_g`` the
  model publishes on ``/bird/state``, soaring_sim.core.model.ground_speed_mps).

Wind in the direction of flight V_wf (``WIND_ALONG``), tailwind positive:

- ``'track'`` (default): VW_ref times the cosine of the angle between the horizontal ground
  velocity (the flight direction of a GPS track) and the direction the wind blows toward,
  as Richardson et al. (2018) relate the flight direction to the wind direction: with the wind
  toward -y, V_wf = -VW_ref ydot / sqrt(xdot^2 + ydot^2).
- ``'heading'``: VW_ref times the cosine of the angle between the air-relative heading and the
  wind, V_wf = -VW_ref sin(psi) (the project's earlier definition).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

GROUND_SPEEDS = ('horizontal', '3d')
"""Definitions of V_g (see the module docstring); the first is the default."""
WIND_ALONG = ('track', 'heading')
"""Definitions of V_wf (see the module docstring); the first is the default."""
DEFAULT_GROUND_SPEED = GROUND_SPEEDS[0]
DEFAULT_WIND_ALONG = WIND_ALONG[0]


def horizontal_ground_speed_mps(xdot: ArrayLike, ydot: ArrayLike) -> FloatArray:
    """sqrt(xdot^2 + ydot^2) in m/s: the GPS ground speed (Richardson et al. 2018)."""
    return np.hypot(np.asarray(xdot, dtype=np.float64), np.asarray(ydot, dtype=np.float64))


def ground_speed_3d_mps(xdot: ArrayLike, ydot: ArrayLike, zdot: ArrayLike) -> FloatArray:
    """sqrt(xdot^2 + ydot^2 + zdot^2) in m/s: the norm of the inertial velocity."""
    vx, vy, vz = (np.asarray(v, dtype=np.float64) for v in (xdot, ydot, zdot))
    return np.sqrt(vx * vx + vy * vy + vz * vz)


def wind_along_track_mps(xdot: ArrayLike, ydot: ArrayLike, VW_ref_mps: ArrayLike) -> FloatArray:
    """V_wf = VW_ref cos(track, wind-toward) = -VW_ref ydot / sqrt(xdot^2 + ydot^2) in m/s
    (tailwind positive; 0 where the bird does not move over the ground, which has no track)."""
    vy = np.asarray(ydot, dtype=np.float64)
    speed = horizontal_ground_speed_mps(xdot, vy)
    cosine = np.divide(-vy, speed, out=np.zeros(np.broadcast(vy, speed).shape), where=speed > 0)
    return np.asarray(VW_ref_mps, dtype=np.float64) * cosine


def wind_along_heading_mps(psi_rad: ArrayLike, VW_ref_mps: ArrayLike) -> FloatArray:
    """V_wf = VW_ref cos(heading, wind-toward) = -VW_ref sin(psi) in m/s (tailwind positive;
    psi = 90 deg, straight upwind, gives -VW_ref)."""
    return -np.asarray(VW_ref_mps, dtype=np.float64) * np.sin(np.asarray(psi_rad, np.float64))


def ground_speed(columns: Mapping[str, ArrayLike],
                 definition: str = DEFAULT_GROUND_SPEED) -> FloatArray:
    """V_g in m/s of stored samples (columns ``xdot``, ``ydot``, ``zdot``) by ``definition``."""
    if definition == 'horizontal':
        return horizontal_ground_speed_mps(columns['xdot'], columns['ydot'])
    if definition == '3d':
        return ground_speed_3d_mps(columns['xdot'], columns['ydot'], columns['zdot'])
    raise ValueError(f'unknown ground speed {definition!r} (known: {", ".join(GROUND_SPEEDS)})')


def wind_along_flight(columns: Mapping[str, ArrayLike],
                      definition: str = DEFAULT_WIND_ALONG) -> FloatArray:
    """V_wf in m/s of stored samples (columns ``xdot``, ``ydot``, ``psi_deg``, ``VW_ref_mps``)
    by ``definition``."""
    if definition == 'track':
        return wind_along_track_mps(columns['xdot'], columns['ydot'], columns['VW_ref_mps'])
    if definition == 'heading':
        return wind_along_heading_mps(np.radians(np.asarray(columns['psi_deg'], np.float64)),
                                      columns['VW_ref_mps'])
    raise ValueError(f'unknown wind along the flight {definition!r} '
                     f'(known: {", ".join(WIND_ALONG)})')

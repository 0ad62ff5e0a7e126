"""Field samples from consecutive fixes, by Richardson, Wakefield & Phillips's (2018)
definitions, one sample per step between two fixes of a track.

- V_g: the geodesic distance between the fixes (pyproj, WGS84) over the time between them
  (or the logger's ground speed, the mean of the two fixes); the flight direction is the ground
  track, the geodesic's azimuth at the middle of the step.
- The wind: the annotation's u (eastward) and v (northward), the mean of the two fixes, at its
  stated height; scaled along the paper's log profile (soaring_sim.core.model.LogWind) to z_ref
  for VW_ref, and to the leeway's height for the leeway.
- V_wf: the wind along the flight direction, VW_ref cos(track, wind-toward), tailwind positive
  (soaring_sim.core.sample_quantities.wind_along_track_mps, as the ESC samples take it).
- V_a: the magnitude of the ground velocity minus the leeway, leeway_factor times the wind at
  leeway_height_m, in the wind's direction.
- The frame of the ESC samples: the wind blows toward -y; psi is the heading of the air
  velocity (90 deg: straight upwind), dy/dt the ground velocity's upwind component.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from pyproj import Geod

from soaring_sim.core.model import LogWind
from soaring_sim.core.sample_quantities import wind_along_track_mps

from .settings import MovebankSettings
from .tracks import Track

STEP_DROPS = ('gap', 'no ground speed', 'on the water', 'no wind', 'calm')
"""Why a step gives no flight sample, in the order checked: the fixes further apart than
max_gap_s; no logger ground speed (ground_speed_from logger); slower than
water_speed_below_mps, or either fix labelled on the water; no wind at either fix; no wind at
all (a direction is needed for the wind's frame)."""
WGS84 = Geod(ellps='WGS84')


@dataclass(frozen=True, kw_only=True)
class Steps:
    """Per flight step: ``V_g``, ``V_wf``, ``V_a``, ``VW_ref`` (m/s), ``psi_deg``, ``ydot``
    (m/s, upwind positive), ``upwind`` (the paper's subset), ``species``, ``individual`` and
    ``t_s`` (the middle of the step); and every step left out, counted by why."""

    columns: dict[str, np.ndarray]
    steps: int
    dropped: dict[str, int] = field(default_factory=dict)


def track_steps(tracks: list[Track], wind_height_m: float, settings: MovebankSettings) -> Steps:
    """The flight steps of ``tracks`` (wind annotated at ``wind_height_m``)."""
    parts = [_one_track(t, wind_height_m, settings) for t in tracks if len(t) >= 2]
    dropped = {why: sum(p[1][why] for p in parts) for why in STEP_DROPS}
    names = ('V_g', 'V_wf', 'V_a', 'VW_ref', 'psi_deg', 'ydot', 'upwind', 'species',
             'individual', 't_s')
    columns = {n: np.concatenate([p[0][n] for p in parts]) if parts else np.empty(0)
               for n in names}
    return Steps(columns=columns, steps=sum(len(t) - 1 for t in tracks if len(t) >= 2),
                 dropped=dropped)


def _one_track(track: Track, wind_height_m: float,
               settings: MovebankSettings) -> tuple[dict[str, np.ndarray], dict[str, int]]:
    dt_s = np.diff(track.t_s)
    az12, az21, distance_m = WGS84.inv(track.lon_deg[:-1], track.lat_deg[:-1],
                                       track.lon_deg[1:], track.lat_deg[1:])
    track_rad = _mean_angle(np.radians(az12), np.radians(az21) + np.pi)
    if settings.ground_speed_from == 'fixes':
        V_g = np.asarray(distance_m) / dt_s
    else:
        V_g = _midpoints(track.logger_speed_mps)
    east, north = V_g * np.sin(track_rad), V_g * np.cos(track_rad)
    u, v = _midpoints(track.u_mps), _midpoints(track.v_mps)
    wind_mps = np.hypot(u, v)

    reasons = {'gap': dt_s > settings.max_gap_s, 'no ground speed': ~np.isfinite(V_g),
               'on the water': (V_g < settings.water_speed_below_mps)
               | track.on_water_label[:-1] | track.on_water_label[1:],
               'no wind': ~np.isfinite(wind_mps), 'calm': wind_mps == 0.0}
    keep = np.ones(len(dt_s), dtype=bool)
    dropped = {}
    for why in STEP_DROPS:  # each step counted under the first reason that holds
        hit = keep & reasons[why]
        dropped[why] = int(hit.sum())
        keep &= ~hit

    east, north, u, v, wind_mps = east[keep], north[keep], u[keep], v[keep], wind_mps[keep]
    annotated = LogWind(VW_ref_mps=wind_mps, z_ref_m=wind_height_m, h0_m=settings.h0_m)
    VW_ref = annotated.speed_mps(settings.z_ref_m)
    leeway_mps = settings.leeway_factor * annotated.speed_mps(settings.leeway_height_m)
    toward = (u / wind_mps, v / wind_mps)
    xdot, ydot = _wind_frame(east, north, toward)
    air_e, air_n = east - leeway_mps * toward[0], north - leeway_mps * toward[1]
    air_x, air_y = _wind_frame(air_e, air_n, toward)
    psi_deg = np.degrees(np.arctan2(air_y, air_x))
    # batch.upwind_instants: psi in (0, 180) deg and moving upwind
    heading_deg = np.mod(psi_deg, 360.0)
    upwind = (heading_deg > 0.0) & (heading_deg < 180.0) & (ydot > 0.0)
    n = int(keep.sum())
    columns = {
        'V_g': V_g[keep], 'V_wf': wind_along_track_mps(xdot, ydot, VW_ref),
        'V_a': np.hypot(air_e, air_n), 'VW_ref': np.asarray(VW_ref, dtype=np.float64),
        'psi_deg': psi_deg, 'ydot': ydot, 'upwind': upwind,
        'species': np.full(n, track.species, dtype=object),
        'individual': np.full(n, track.individual, dtype=object),
        't_s': _midpoints(track.t_s)[keep]}
    return columns, dropped


def _midpoints(per_fix: np.ndarray) -> np.ndarray:
    """The mean of each two consecutive fixes' values: one per step."""
    return 0.5 * (per_fix[:-1] + per_fix[1:])


def _wind_frame(east: np.ndarray, north: np.ndarray,
                toward: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) of a horizontal vector in the ESC samples' frame: y upwind (against the unit
    vector ``toward`` the wind blows), x to its right, z up."""
    toward_e, toward_n = toward
    return -(east * toward_n - north * toward_e), -(east * toward_e + north * toward_n)


def _mean_angle(a_rad: np.ndarray, b_rad: np.ndarray) -> np.ndarray:
    """The direction halfway between two directions (rad)."""
    return np.arctan2(np.sin(a_rad) + np.sin(b_rad), np.cos(a_rad) + np.cos(b_rad))

"""The still-air glide test: JSBSim's steady glide at a held C_L against the point-mass polar.

The JSBSim vehicle is started at z0 = 60 m (no wind, wings level: low enough that JSBSim's
air, matched to rho = 1.24 kg/m^3 at sea level, is within 0.6% of it over the glide; from
200 m the airspeed came out 0.9% fast) at the point-mass trim speed and glide angle of the
C_L held (u = 0, so the C_L target stays at C_L0), flies ``settle_s`` seconds for the
phugoid to die out under the elevator loop, and its airspeed, sink rate and
L/D = V_a cos(gamma)/sink are averaged over the last ``average_s`` seconds. The point-mass
answer of the same Airframe in a steady glide: tan(gamma) = -C_D/C_L, so L/D = C_L/C_D with
C_D = C_D0 + k C_L^2, and V_a = sqrt(2 m g cos(gamma) / (rho S C_L)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.model import G_MPS2, RHO_KGPM3, Airframe
from soaring_sim.jsbsim.vehicle import JSBSimOptions, JSBSimVehicle


@dataclass(frozen=True, kw_only=True)
class Glide:
    """A steady glide: airspeed m/s, sink rate m/s (positive down), lift-to-drag ratio."""

    V_a_mps: float
    sink_mps: float
    L_over_D: float


def point_mass_glide(airframe: Airframe, CL: float, rho_kgpm3: float = RHO_KGPM3) -> Glide:
    """The steady glide of the point-mass model at lift coefficient ``CL``."""
    CD = airframe.CD0 + airframe.k_induced * CL * CL
    gamma = -math.atan2(CD, CL)
    V = math.sqrt(2.0 * airframe.m_kg * G_MPS2 * math.cos(gamma) / (rho_kgpm3 * airframe.S_m2 * CL))
    return Glide(V_a_mps=V, sink_mps=-V * math.sin(gamma), L_over_D=CL / CD)


def glide_config(airframe: Airframe, CL: float, *, t_s: float,
                 dt_s: float | None = None) -> ClimbConfig:
    """Still air, controller off, started in the point-mass glide at ``CL`` (time step
    ``dt_s``; None: the climbs' default)."""
    start = point_mass_glide(airframe, CL)
    step = {} if dt_s is None else {'dt_s': dt_s}
    return ClimbConfig(**step,
        species=airframe.name, VW_ref_mps=0.0, z0_m=60.0, V0_mps=start.V_a_mps,
        gamma0_deg=-math.degrees(math.atan(1.0 / start.L_over_D)), phi_deg=0.0, CL0=CL,
        CL_min=0.0, CL_max=max(1.5, CL), V_min_mps=min(1.0, start.V_a_mps / 2), t_max_s=t_s)


def jsbsim_glide(aircraft: str, airframe: Airframe, CL: float, *, settle_s: float = 40.0,
                 average_s: float = 10.0, options: JSBSimOptions | None = None,
                 dt_s: float | None = None) -> Glide:
    """JSBSim's steady glide at C_L target ``CL`` (see the module text)."""
    config = glide_config(airframe, CL, t_s=settle_s + average_s + 1.0, dt_s=dt_s)
    vehicle = JSBSimVehicle(config, aircraft, options)
    n_settle, n_avg = round(settle_s / config.dt_s), round(average_s / config.dt_s)
    V, sink, horizontal = np.empty(n_avg), np.empty(n_avg), np.empty(n_avg)
    for k in range(n_settle + n_avg):
        reason = vehicle.step(0.0)
        if reason not in (None, 'climb_end'):  # a phugoid crest is no end of a glide
            raise ValueError(f'the glide at C_L {CL} ended early: {reason}')
        if k >= n_settle:
            report = vehicle.report()
            vx, vy, vz = report.ground_velocity_mps
            V[k - n_settle], sink[k - n_settle] = report.x[3], -vz
            horizontal[k - n_settle] = math.hypot(vx, vy)
    return Glide(V_a_mps=float(V.mean()), sink_mps=float(sink.mean()),
                 L_over_D=float(horizontal.mean() / sink.mean()))

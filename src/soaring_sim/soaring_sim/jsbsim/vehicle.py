"""``JSBSimVehicle``: a JSBSim aircraft as a soaring_sim.core.vehicle.Vehicle.

One ``step(u)`` of dt_s: the C_L target integrates u inside [CL_min, CL_max] (limited as the
point-mass model limits its C_L), the elevator and aileron loops (inner_loops.py) set the
surfaces from the state, JSBSim integrates dt_s with the wind W(z) of the state, then the log
wind is set for the new height and JSBSim's forces are re-evaluated there with integration
suspended (no time passes), so that ``report()`` reads lift, drag, alpha and wind of one state.
E and edot follow the point-mass definitions: E = m g (z + V_a^2/(2g)) and
edot = -D V_a/(m g) + V_a Wdot cos(gamma) sin(psi)/g, which for any rigid body in a horizontal
wind is exactly d/dt (z + V_a^2/(2g)) when D is the aerodynamic drag along the air velocity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from soaring_sim.core.climb import Plant, end_reason, initial_state, lift_rate_within_limits
from soaring_sim.core.config import ClimbConfig, validate
from soaring_sim.core.model import (
    CL,
    G_MPS2,
    PHI,
    RHO_KGPM3,
    SCALAR_MATH,
    FloatArray,
    Z,
    energy_rate_of_mps,
    specific_energy_m,
)
from soaring_sim.core.vehicle import VehicleReport
from soaring_sim.jsbsim import aircraft as ac
from soaring_sim.jsbsim.inner_loops import (
    ElevatorTracker,
    InnerLoopGains,
    aileron_command,
    to_norm,
)
from soaring_sim.jsbsim.names import JSBSIM_PREFIX
from soaring_sim.jsbsim.profiles import aircraft_profile

TRIM_ITERATIONS = 40
"""Bisection steps (the bracket shrinks to about 1e-13 rad)."""
INNER_LOOP_NAMES = ('C_L_target', 'C_L_flown', 'alpha_rad', 'elevator_rad', 'aileron_rad')
"""Keys of ``JSBSimVehicle.inner_loop_values()``: C_L target and flown (dimensionless), angle of
attack, elevator and left-aileron angles in rad."""


@dataclass(frozen=True, kw_only=True)
class JSBSimOptions:
    """Settings of the JSBSim vehicle beyond ClimbConfig."""

    gains: InnerLoopGains | None = None
    """the inner loops' gains; None: the aircraft's own (soaring_sim.jsbsim.profiles)"""
    latitude_deg: float = 47.0
    """where the flight takes place (JSBSim's gravity and Earth rotation), deg"""
    match_density: bool = True
    """bias JSBSim's air temperature so the air density is the project's rho = 1.24 kg/m^3"""
    alpha_stall_deg: float | None = None
    """the climb ends as 'stall' above this angle of attack; None: where the aircraft's C_L
    peaks (minisgs 13 deg)"""

    def __post_init__(self) -> None:
        if not -80.0 <= self.latitude_deg <= 80.0:
            raise ValueError(f'latitude_deg must lie in [-80, 80], got {self.latitude_deg!r}')
        if self.alpha_stall_deg is not None and not 0.0 < self.alpha_stall_deg < 90.0:
            raise ValueError(f'alpha_stall_deg must lie in (0, 90), got {self.alpha_stall_deg!r}')


class JSBSimVehicle:
    """A JSBSim aircraft flown in the log wind shear through the inner loops."""

    def __init__(self, config: ClimbConfig, aircraft: str = 'minisgs',
                 options: JSBSimOptions | None = None) -> None:
        self.config = validate(config)
        self.aircraft = aircraft
        self.name = f'{JSBSIM_PREFIX}{aircraft}'
        self.inner_loops = _InnerLoops(self)
        self.options = options or JSBSimOptions()
        self.profile = aircraft_profile(aircraft)
        self.gains = self.options.gains or self.profile.gains
        self.alpha_stall_rad = math.radians(self.options.alpha_stall_deg
                                            or self.profile.alpha_stall_deg)
        self.plant = Plant.from_config(config)
        self.wind = config.wind()
        self.dt_s = config.dt_s
        ac.aircraft_xml(aircraft)  # a bad name fails here, in one line
        self.reset()

    # -- the Vehicle protocol ------------------------------------------------------------------
    def reset(self) -> None:
        """A fresh JSBSim instance at the configured initial state (bit-identical laps)."""
        self.fdm = ac.load_fdm(self.aircraft, self.dt_s)
        self.m_kg = ac.mass_kg(self.fdm)
        self.tracker = ElevatorTracker(self.gains, self.dt_s, self.profile.elevator_travel_rad)
        self.CL_target = self.config.CL0
        self.phi_target_rad = math.radians(self.config.phi_deg)
        """The bank the aileron loop holds: the roll-rate commands integrated (the model's
        sign: positive banks to the left, psi growing)."""
        self.k = 0
        self._start()
        self._x = self._state()

    def report(self) -> VehicleReport:
        x = self._x
        z = x[Z]
        vg = ac.ground_velocity_enu(self.fdm)
        lift, drag = ac.lift_drag_N(self.fdm)
        m, g = self.m_kg, G_MPS2
        wdot = float(self.wind.rate_mps2(z, vg[2]))
        derived = np.array([
            m * g * specific_energy_m(x),
            energy_rate_of_mps(x.tolist(), drag, m, wdot, xp=SCALAR_MATH),
            wdot,
            lift / (m * g),
            math.sqrt(vg[0] * vg[0] + vg[1] * vg[1] + vg[2] * vg[2]),
            float(self.wind.speed_mps(z)),
        ])
        return VehicleReport(x=x.copy(), derived=derived, ground_velocity_mps=np.array(vg))

    def step(self, u_CL_per_s: float, u_phi_radps: float = 0.0) -> str | None:
        fdm, cfg, plant = self.fdm, self.config, self.plant
        u = float(lift_rate_within_limits(self.CL_target, u_CL_per_s, plant))
        p = min(plant.roll_rate_max_radps, max(-plant.roll_rate_max_radps, float(u_phi_radps)))
        self._set_surfaces(u)
        fdm.run()
        self.CL_target = min(cfg.CL_max, max(cfg.CL_min, self.CL_target + u * self.dt_s))
        self.phi_target_rad = min(plant.phi_max_rad, max(-plant.phi_max_rad,
                                                         self.phi_target_rad + p * self.dt_s))
        self._refresh()
        self.k += 1
        x_prev, self._x = self._x, self._state()
        reason = end_reason(x_prev, self._x, self.k * self.dt_s, self.plant)
        if reason in (None, 'time_limit', 'climb_end') and (
                fdm['aero/alpha-rad'] >= self.alpha_stall_rad):
            reason = 'stall'
        return reason

    # -- logging ---------------------------------------------------------------------------------
    def inner_loop_values(self) -> dict[str, float]:
        """The inner loops at the current state, keyed by INNER_LOOP_NAMES."""
        fdm = self.fdm
        return {
            'C_L_target': self.CL_target,
            'C_L_flown': ac.lift_coefficient(fdm),
            'alpha_rad': fdm['aero/alpha-rad'],
            'elevator_rad': fdm['fcs/elevator-pos-rad'],
            'aileron_rad': fdm['fcs/left-aileron-pos-rad'],
        }

    def jsbsim_property(self, name: str) -> float:
        """Any JSBSim property of the current state (for tests and logging)."""
        return float(self.fdm[name])

    @property
    def t_s(self) -> float:
        """Lap-local simulated time, s."""
        return self.k * self.dt_s

    # -- internals -------------------------------------------------------------------------------
    def _set_wind(self) -> None:
        """W(z) at the aircraft's height, blowing toward -y (south): a negative north wind."""
        z = self.fdm['position/h-agl-ft'] * ac.FT_M
        self.fdm['atmosphere/wind-north-fps'] = -float(self.wind.speed_mps(z)) / ac.FT_M

    def _refresh(self) -> None:
        """Wind for the current height, and JSBSim's forces evaluated there (no time passes)."""
        self._set_wind()
        self.fdm.suspend_integration()  # JSBSim saves dt here: never suspend twice
        self.fdm.run()
        self.fdm.resume_integration()

    def _set_surfaces(self, u_CL_per_s: float) -> None:
        fdm, gains, profile = self.fdm, self.gains, self.profile
        elevator = self.tracker.command(self.CL_target, u_CL_per_s,
                                        ac.wing_body_lift_coefficient(fdm),
                                        fdm['velocities/q-rad_sec'])
        aileron = aileron_command(gains, -self.phi_target_rad,
                                  fdm['attitude/phi-rad'], fdm['velocities/p-rad_sec'],
                                  profile.aileron_travel_rad)
        fdm['fcs/elevator-cmd-norm'] = to_norm(elevator, profile.elevator_travel_rad)
        fdm['fcs/aileron-cmd-norm'] = to_norm(aileron, profile.aileron_travel_rad)

    def _start(self) -> None:
        """Initial conditions: the configured air-relative state, alpha trimmed to C_L0."""
        fdm, cfg = self.fdm, self.config
        x0 = initial_state(cfg)
        if self.options.match_density:
            fdm['atmosphere/delta-T'] = ac.density_bias_R(RHO_KGPM3)
        W0 = float(self.wind.speed_mps(cfg.z0_m))
        V, gamma, psi, phi = cfg.V0_mps, x0[4], x0[5], x0[PHI]
        fdm['ic/lat-geod-deg'] = self.options.latitude_deg
        fdm['ic/long-gc-deg'] = 0.0
        fdm['ic/terrain-elevation-ft'] = 0.0
        fdm['ic/h-agl-ft'] = cfg.z0_m / ac.FT_M
        fdm['ic/vn-fps'] = (V * math.cos(gamma) * math.sin(psi) - W0) / ac.FT_M
        fdm['ic/ve-fps'] = V * math.cos(gamma) * math.cos(psi) / ac.FT_M
        fdm['ic/vd-fps'] = -V * math.sin(gamma) / ac.FT_M
        fdm['ic/phi-rad'] = -phi
        fdm['ic/psi-true-rad'] = math.pi / 2.0 - psi
        # Bisection on alpha for a total C_L of C_L0 over the rising part of the lift table,
        # the surfaces where the loops put them at each alpha (the wing-body C_L that the
        # elevator loop reads depends on alpha alone), so that the first step starts trimmed.
        low, high = self.profile.trim_alpha_rad
        for _ in range(TRIM_ITERATIONS):
            alpha = 0.5 * (low + high)
            fdm['ic/theta-rad'] = gamma + alpha * math.cos(phi)
            self._set_wind()
            fdm.run_ic()
            self._set_surfaces(0.0)
            self.tracker.integral = 0.0
            self._refresh()
            if ac.lift_coefficient(fdm) < cfg.CL0:
                low = alpha
            else:
                high = alpha

    def _state(self) -> FloatArray:
        """x in STATE_NAMES order from JSBSim's state (C_L: the one flown)."""
        fdm = self.fdm
        x = np.empty(8)
        x[0] = fdm['position/from-start-neu-e-ft'] * ac.FT_M
        x[1] = fdm['position/from-start-neu-n-ft'] * ac.FT_M
        x[Z] = fdm['position/h-agl-ft'] * ac.FT_M
        x[3], x[4], x[5] = ac.air_path_angles(ac.air_velocity_enu(fdm))
        x[PHI] = -fdm['attitude/phi-rad']
        x[CL] = ac.lift_coefficient(fdm)
        return x



class _InnerLoops:
    """``JSBSimVehicle``'s inner loops (soaring_sim.core.vehicle.InnerLoops)."""

    names = INNER_LOOP_NAMES

    def __init__(self, vehicle: JSBSimVehicle) -> None:
        self.vehicle = vehicle

    def values(self) -> dict[str, float]:
        return self.vehicle.inner_loop_values()

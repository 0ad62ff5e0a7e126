"""The in-process loop: a vehicle, the sensor and the ESC stepped as the lockstep graph steps them.

``fly_vehicle`` flies any ``Vehicle`` (core.vehicle) with a ``Controller`` (the in-process
stand-in for the sensor and ESC nodes) and returns its ``Trajectory``. ``fly_point_mass`` flies
the core's own vehicle; ``soaring_sim.vehicles.fly_climb`` flies whichever vehicle a config
names (the registry of vehicles sits above the core).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from esc_controller.law import EscGains, LiftRateController
from soaring_common.simtime import step_time_s
from soaring_guidance.navigator import Navigator
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES
from soaring_sim.core.model import CL, GAMMA, PHI, PSI, STATE_NAMES, VA, FloatArray, Z
from soaring_sim.core.vehicle import PointMassVehicle, Vehicle
from wind_sensor.faults import FaultySensor, SensorFaults
from wind_sensor.measurement import SOURCE_QUANTITY


@dataclass(kw_only=True)
class Trajectory:
    """A flown climb or flight: one row per state, with the measurement and the commands
    answering it (and, in a flight of cycles, the guidance's phase, cycles completed and bank
    target at that state)."""

    t_s: FloatArray
    x: FloatArray
    """shape (N, 8), columns in STATE_NAMES order"""
    derived: FloatArray
    """shape (N, 6), columns in DERIVED_NAMES order"""
    J: FloatArray
    u_CL_per_s: FloatArray
    end_reason: str
    u_phi_radps: FloatArray = field(default_factory=lambda: np.zeros(0))
    """the roll-rate command answering each state (rad/s; 0 in a climb)"""
    guidance: dict[str, FloatArray] = field(default_factory=dict)
    """a flight of cycles: ``phase``, ``cycle`` and ``phi_target`` (rad) at each state (and,
    with the cycle ESC, ``CL_set`` and ``top_bank_set`` (rad): the parameters the cycle flies)"""
    inner_loop: dict[str, FloatArray] = field(default_factory=dict)
    """A vehicle's inner loops, one value per state, by name (empty for the point mass)."""

    def column(self, name: str) -> FloatArray:
        """A derived quantity by name."""
        return self.derived[:, DERIVED_NAMES.index(name)]

    def columns(self) -> dict[str, FloatArray]:
        """State and derived columns by their /bird/state names, plus ``t`` in s (the same
        mapping soaring_sim.bags.run_bag.JointStream.columns gives for a recorded run)."""
        rows = np.hstack([self.x, self.derived])
        return {name: rows[:, i] for i, name in enumerate(STATE_NAMES + DERIVED_NAMES)} | {
            't': self.t_s}


@dataclass(frozen=True, kw_only=True)
class Response:
    """The controllers' answer to one state: the measurement J, the lift-rate command (1/s),
    the roll-rate command (rad/s: the guidance's and the roll ESC's, summed) and the guidance's
    phase, cycles completed and bank target (NaN in a climb), and the cycle ESC's held C_L and
    top bank (rad; NaN without it)."""

    J: float
    u_CL_per_s: float
    u_phi_radps: float = 0.0
    phase: float = math.nan
    cycle: float = math.nan
    phi_target: float = math.nan
    CL_set: float = math.nan
    top_bank_set: float = math.nan


class Controller:
    """Sensor, ESC and guidance of one run, applied to one state at a time (the in-process
    stand-in for the sensor, ESC and guidance nodes; all call the same functions)."""

    def __init__(self, config: ClimbConfig) -> None:
        self.source = DERIVED_NAMES.index(SOURCE_QUANTITY[config.objective])
        self.sensor = FaultySensor(SensorFaults.from_mapping(config.as_dict()),
                                   np.random.default_rng(config.seed))
        self.law = LiftRateController(EscGains.of(config))
        roll_gains = EscGains.roll_of(config)
        self.roll_law = LiftRateController(roll_gains) if roll_gains.acts else None
        self.guide = (Navigator(config.guidance(), config.cycle_esc_params(),
                                psi0_rad=math.radians(config.psi0_deg))
                      if config.flight == 'cycles' else None)

    def respond(self, t_s: float, derived: FloatArray, x: FloatArray | None = None) -> Response:
        """The answer to one state (``x`` is needed when the guidance flies)."""
        J = self.sensor.measure(derived[self.source])
        u_CL = self.law.command(t_s, J)
        if self.guide is None:
            return Response(J=J, u_CL_per_s=u_CL)
        nav = self.guide.command(t_s, float(x[PSI]), float(x[PHI]), float(x[Z]), float(x[VA]),
                                 float(x[GAMMA]), float(derived[DERIVED_NAMES.index('n')]),
                                 float(x[CL]))
        u_phi = nav.u_phi_radps
        if self.roll_law is not None:
            u_phi += self.roll_law.command(t_s, J)
        if self.guide.seeks:
            u_CL += nav.u_CL_per_s
        return Response(J=J, u_CL_per_s=u_CL, u_phi_radps=u_phi,
                        phase=self.guide.phase, cycle=self.guide.cycle,
                        phi_target=nav.phi_target_rad, CL_set=nav.CL_set,
                        top_bank_set=nav.top_bank_set_rad)


def fly_vehicle(vehicle: Vehicle, controller: Controller) -> Trajectory:
    """Fly one climb or flight of ``vehicle`` in this process, step for step as the lockstep
    graph does (soaring_sim.core.climb): state k, its measurement and commands, then step k. A
    vehicle's inner loops are logged at every state (``Trajectory.inner_loop``)."""
    loops = vehicle.inner_loops
    names = loops.names if loops is not None else ()
    ts, xs, ds, answers = [], [], [], []
    inner: list[list[float]] = []
    k = 0
    reason: str | None = None
    while True:
        t = step_time_s(k, vehicle.dt_s)
        state = vehicle.report()
        if names:
            inner.append(list(loops.values().values()))
        answer = controller.respond(t, state.derived, state.x)
        ts.append(t), xs.append(state.x), ds.append(state.derived), answers.append(answer)
        if reason is not None:
            break
        reason = vehicle.step(answer.u_CL_per_s, answer.u_phi_radps)
        k += 1
    columns = np.array(inner).T if names else []
    guided = controller.guide is not None
    return Trajectory(
        t_s=np.array(ts), x=np.array(xs), derived=np.array(ds),
        J=np.array([a.J for a in answers]), u_CL_per_s=np.array([a.u_CL_per_s for a in answers]),
        u_phi_radps=np.array([a.u_phi_radps for a in answers]), end_reason=reason,
        guidance={name: np.array([getattr(a, name) for a in answers])
                  for name in ('phase', 'cycle', 'phi_target') + (
                      ('CL_set', 'top_bank_set') if controller.guide.seeks else ())
                  } if guided else {},
        inner_loop={name: column for name, column in zip(names, columns, strict=True)},
    )


def fly_point_mass(config: ClimbConfig) -> Trajectory:
    """Fly one climb of the point mass in this process with the same cores as the graph
    (ValueError, one line, when ``config`` names another vehicle)."""
    if config.vehicle != PointMassVehicle.name:
        raise ValueError(f'vehicle {config.vehicle!r} is flown by soaring_sim.vehicles.fly_climb,'
                         ' not the core')
    return fly_vehicle(PointMassVehicle(config), Controller(config))

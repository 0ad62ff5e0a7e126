"""What a vehicle is to the dynamics node: a thing that reports its state and takes one step.

The dynamics node (soaring_sim.nodes) and the in-process loop drive any ``Vehicle`` the same
way: publish ``report()`` as state k, take the command answering it, ``step(u)`` to state k+1.
``PointMassVehicle`` is the paper's point-mass model (soaring_sim.core.climb); a six-degree-of-
freedom JSBSim aircraft (soaring_sim.jsbsim) implements the same protocol; ``make_vehicle``
builds the one a config names. A vehicle with inner loops also names them
(``inner_loop_names``) and reports their values (``inner_loop_values()``); the node publishes
them on /bird/inner_loop.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from soaring_common.simtime import step_time_s
from soaring_sim.core.climb import Controller, Plant, Trajectory, initial_state, step_vehicle
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import derived_quantities
from soaring_sim.core.model import FloatArray, ground_velocity_rows, on_one_state


@dataclass(frozen=True, kw_only=True)
class VehicleReport:
    """One state as the vehicle publishes it."""

    x: FloatArray
    """shape (8,), soaring_sim.core.model.STATE_NAMES order and units (C_L: the one flown)"""
    derived: FloatArray
    """shape (6,), soaring_sim.core.derived.DERIVED_NAMES order and units"""
    ground_velocity_mps: FloatArray
    """shape (3,), inertial velocity (xdot, ydot, zdot) in ``world`` (ENU), m/s"""


class Vehicle(Protocol):
    """A vehicle flown in lockstep or real time by the dynamics node."""

    dt_s: float
    """Integration step, s."""

    def reset(self) -> None:
        """Back to the initial state (the start of a new lap)."""

    def report(self) -> VehicleReport:
        """The current state."""

    def step(self, u_CL_per_s: float) -> str | None:
        """One step with the lift-rate command held; why the climb ends at the new state
        (soaring_sim.core.climb.END_REASONS) or None."""


def make_vehicle(config: ClimbConfig) -> Vehicle:
    """The vehicle ``config.vehicle`` names, at the climb's initial state (ValueError with one
    line when it cannot be built, e.g. JSBSim missing)."""
    if config.vehicle == 'point_mass':
        return PointMassVehicle(config)
    from soaring_sim.jsbsim.vehicle import JSBSimVehicle  # JSBSim loads only when flown

    return JSBSimVehicle(config, aircraft=config.vehicle.removeprefix('jsbsim:'))


def check_vehicle(config: ClimbConfig) -> None:
    """Refuse, with one line, a vehicle that cannot be built here (JSBSim missing, no such
    aircraft) without building it."""
    if config.vehicle != 'point_mass':
        from soaring_sim.jsbsim.aircraft import aircraft_xml

        aircraft_xml(config.vehicle.removeprefix('jsbsim:'))


class PointMassVehicle:
    """The paper's point-mass bird: RK4 on soaring_sim.core.model, stepped on Python floats."""

    def __init__(self, config: ClimbConfig) -> None:
        self.config = config
        self.plant = Plant.from_config(config)
        self.dt_s = self.plant.dt_s
        self.reset()

    def reset(self) -> None:
        self.x = initial_state(self.config)
        self.k = 0
        """Steps taken since the start of the lap."""

    def report(self) -> VehicleReport:
        plant = self.plant
        return VehicleReport(
            x=self.x, derived=derived_quantities(self.x, plant.airframe, plant.wind),
            ground_velocity_mps=on_one_state(ground_velocity_rows, self.x, 3, plant.wind))

    def step(self, u_CL_per_s: float) -> str | None:
        self.x, reason = step_vehicle(self.x, u_CL_per_s, self.k, self.plant)
        self.k += 1
        return reason

    @property
    def t_s(self) -> float:
        """Lap-local simulated time, s."""
        return step_time_s(self.k, self.dt_s)


def fly_vehicle(vehicle: Vehicle, controller: Controller) -> Trajectory:
    """Fly one climb of ``vehicle`` in this process, step for step as the lockstep graph does
    (soaring_sim.core.climb): state k, its measurement and command, then step k. A vehicle's
    inner loops are logged at every state (``Trajectory.inner_loop``)."""
    names = getattr(vehicle, 'inner_loop_names', ())
    ts, xs, ds, Js, us = [], [], [], [], []
    inner: list[list[float]] = []
    k = 0
    reason: str | None = None
    while True:
        t = step_time_s(k, vehicle.dt_s)
        state = vehicle.report()
        if names:
            inner.append(list(vehicle.inner_loop_values().values()))
        J, u = controller.respond(t, state.derived)
        ts.append(t), xs.append(state.x), ds.append(state.derived), Js.append(J), us.append(u)
        if reason is not None:
            break
        reason = vehicle.step(u)
        k += 1
    columns = np.array(inner).T if names else []
    return Trajectory(
        t_s=np.array(ts), x=np.array(xs), derived=np.array(ds), J=np.array(Js),
        u_CL_per_s=np.array(us), end_reason=reason,
        inner_loop={name: column for name, column in zip(names, columns, strict=True)},
    )

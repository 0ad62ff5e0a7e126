"""What a vehicle is to the dynamics node: a thing that reports its state and takes one step.

The dynamics node (soaring_sim.nodes) and the in-process loop (core.loop) drive any ``Vehicle``
the same way: publish ``report()`` as state k, take the commands answering it (the lift rate,
and the roll rate in a flight of cycles), ``step(u_CL, u_phi)`` to state k+1.
``PointMassVehicle`` is the paper's point-mass model (soaring_sim.core.climb); other vehicles (a
JSBSim aircraft, soaring_sim.jsbsim) implement the same protocol and are registered by name
above the core (soaring_sim.vehicles). A vehicle with inner loops declares them
(``inner_loops``, an ``InnerLoops`` or None); the node publishes their values on
/bird/inner_loop.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import ClassVar, Protocol

from soaring_common.simtime import step_time_s
from soaring_sim.core.climb import Plant, initial_state, step_vehicle
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import derived_quantities
from soaring_sim.core.model import FloatArray, ground_velocity_rows, on_one_state
from soaring_sim.core.wind_change import VW_at


@dataclass(frozen=True, kw_only=True)
class VehicleReport:
    """One state as the vehicle publishes it."""

    x: FloatArray
    """shape (8,), soaring_sim.core.model.STATE_NAMES order and units (C_L: the one flown)"""
    derived: FloatArray
    """shape (6,), soaring_sim.core.derived.DERIVED_NAMES order and units"""
    ground_velocity_mps: FloatArray
    """shape (3,), inertial velocity (xdot, ydot, zdot) in ``world`` (ENU), m/s"""


class InnerLoops(Protocol):
    """A vehicle's inner loops: their names and their values at the current state."""

    names: tuple[str, ...]

    def values(self) -> dict[str, float]:
        """The inner loops at the current state, keyed by ``names``."""


class Vehicle(Protocol):
    """A vehicle flown in lockstep or real time by the dynamics node."""

    name: str
    """What the config's ``vehicle`` setting calls it (summary.json, bag metadata)."""
    dt_s: float
    """Integration step, s."""
    inner_loops: InnerLoops | None
    """The inner loops to log on /bird/inner_loop, or None (the point mass has none)."""

    def reset(self) -> None:
        """Back to the initial state (the start of a new lap)."""

    def report(self) -> VehicleReport:
        """The current state."""

    def step(self, u_CL_per_s: float, u_phi_radps: float = 0.0) -> str | None:
        """One step with the commands held (the lift rate, 1/s, and the roll rate, rad/s);
        why the flight ends at the new state (soaring_sim.core.climb.END_REASONS) or None."""


class PointMassVehicle:
    """The paper's point-mass bird: RK4 on soaring_sim.core.model, stepped on Python floats."""

    name: ClassVar[str] = 'point_mass'
    inner_loops: ClassVar[InnerLoops | None] = None

    def __init__(self, config: ClimbConfig) -> None:
        self.config = config
        self.plant = Plant.from_config(config)
        self.dt_s = self.plant.dt_s
        self.reset()

    def reset(self) -> None:
        self.x = initial_state(self.config)
        self.plant = Plant.from_config(self.config)
        self.k = 0
        """Steps taken since the start of the lap."""

    def report(self) -> VehicleReport:
        plant = self.plant
        return VehicleReport(
            x=self.x, derived=derived_quantities(self.x, plant.airframe, plant.wind),
            ground_velocity_mps=on_one_state(ground_velocity_rows, self.x, 3, plant.wind))

    def step(self, u_CL_per_s: float, u_phi_radps: float = 0.0) -> str | None:
        self.x, reason = step_vehicle(self.x, u_CL_per_s, self.k, self.plant, u_phi_radps)
        self.k += 1
        if self.config.wind_changes:  # the next step flies the wind of its start
            self.plant = dataclasses.replace(self.plant, wind=dataclasses.replace(
                self.plant.wind, VW_ref_mps=float(VW_at(
                    step_time_s(self.k, self.dt_s), self.config.VW_ref_mps,
                    self.config.VW_change_s, self.config.VW_after_mps,
                    self.config.VW_ramp_s))))
        return reason

    @property
    def t_s(self) -> float:
        """Lap-local simulated time, s."""
        return step_time_s(self.k, self.dt_s)

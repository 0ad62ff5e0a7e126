"""What a vehicle is to the dynamics node: a thing that reports its state and takes one step.

The dynamics node (soaring_sim.nodes) and the in-process loop (core.loop) drive any
``Vehicle`` the same way: publish ``report()`` as state k, take the command answering it,
``step(u)`` to state k+1. ``PointMassVehicle`` is the paper's point-mass model
(soaring_sim.core.climb); other vehicles (a JSBSim aircraft, soaring_sim.jsbsim) implement the
same protocol and are registered by name above the core (soaring_sim.vehicles). A vehicle with
inner loops declares them (``inner_loops``, an ``InnerLoops`` or None); the node publishes their
values on /bird/inner_loop.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar, Protocol

from soaring_common.simtime import step_time_s
from soaring_sim.core.climb import Plant, initial_state, step_vehicle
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

    def step(self, u_CL_per_s: float) -> str | None:
        """One step with the lift-rate command held; why the climb ends at the new state
        (soaring_sim.core.climb.END_REASONS) or None."""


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

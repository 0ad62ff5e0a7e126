"""The in-process loop: a vehicle, the sensor and the ESC stepped as the lockstep graph steps them.

``fly_vehicle`` flies any ``Vehicle`` (core.vehicle) with a ``Controller`` (the in-process
stand-in for the sensor and ESC nodes) and returns its ``Trajectory``. ``fly_point_mass`` flies
the core's own vehicle; ``soaring_sim.vehicles.fly_climb`` flies whichever vehicle a config
names (the registry of vehicles sits above the core).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from esc_controller.law import EscGains, LiftRateController
from soaring_common.simtime import step_time_s
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.derived import DERIVED_NAMES
from soaring_sim.core.model import STATE_NAMES, FloatArray
from soaring_sim.core.vehicle import PointMassVehicle, Vehicle
from wind_sensor.faults import FaultySensor, SensorFaults
from wind_sensor.measurement import SOURCE_QUANTITY


@dataclass(kw_only=True)
class Trajectory:
    """A flown climb: one row per state, with the measurement and command answering it."""

    t_s: FloatArray
    x: FloatArray
    """shape (N, 8), columns in STATE_NAMES order"""
    derived: FloatArray
    """shape (N, 6), columns in DERIVED_NAMES order"""
    J: FloatArray
    u_CL_per_s: FloatArray
    end_reason: str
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


class Controller:
    """Sensor and ESC of one run, applied to one state at a time (the in-process stand-in for
    the sensor and ESC nodes; both call the same functions)."""

    def __init__(self, config: ClimbConfig) -> None:
        self.source = DERIVED_NAMES.index(SOURCE_QUANTITY[config.objective])
        self.sensor = FaultySensor(SensorFaults.from_mapping(config.as_dict()),
                                   np.random.default_rng(config.seed))
        self.law = LiftRateController(EscGains.of(config))

    def respond(self, t_s: float, derived: FloatArray) -> tuple[float, float]:
        """(J, dC_L/dt) for one state's derived quantities (J is NaN when dropped)."""
        J = self.sensor.measure(derived[self.source])
        return J, self.law.command(t_s, J)


def fly_vehicle(vehicle: Vehicle, controller: Controller) -> Trajectory:
    """Fly one climb of ``vehicle`` in this process, step for step as the lockstep graph does
    (soaring_sim.core.climb): state k, its measurement and command, then step k. A vehicle's
    inner loops are logged at every state (``Trajectory.inner_loop``)."""
    loops = vehicle.inner_loops
    names = loops.names if loops is not None else ()
    ts, xs, ds, Js, us = [], [], [], [], []
    inner: list[list[float]] = []
    k = 0
    reason: str | None = None
    while True:
        t = step_time_s(k, vehicle.dt_s)
        state = vehicle.report()
        if names:
            inner.append(list(loops.values().values()))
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


def fly_point_mass(config: ClimbConfig) -> Trajectory:
    """Fly one climb of the point mass in this process with the same cores as the graph
    (ValueError, one line, when ``config`` names another vehicle)."""
    if config.vehicle != PointMassVehicle.name:
        raise ValueError(f'vehicle {config.vehicle!r} is flown by soaring_sim.vehicles.fly_climb,'
                         ' not the core')
    return fly_vehicle(PointMassVehicle(config), Controller(config))

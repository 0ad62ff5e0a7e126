"""What the JSBSim vehicle must know of each aircraft beyond its file: control travel, where
its trim search runs, its stall angle and its inner-loop gains (minisgs: read from its XML and
tuned, inner_loops.py; the birds: from their specs, birds/spec.py, and tuned, birds/tuning.py)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from soaring_sim.jsbsim.birds.spec import (
    AILERON_TRAVEL_DEG,
    BIRDS,
    ELEVATOR_TRAVEL_DEG,
    bird_spec,
)
from soaring_sim.jsbsim.birds.tuning import bird_gains
from soaring_sim.jsbsim.inner_loops import AILERON_RANGE_RAD, ELEVATOR_RANGE_RAD, InnerLoopGains


@dataclass(frozen=True, kw_only=True)
class AircraftProfile:
    """Travel of the surfaces (rad, JSBSim's signs), the alpha bracket of the trim search (rad:
    the rising part of the lift curve), the stall angle (deg) and the inner loops' gains."""

    elevator_travel_rad: tuple[float, float]
    aileron_travel_rad: tuple[float, float]
    trim_alpha_rad: tuple[float, float]
    alpha_stall_deg: float
    gains: InnerLoopGains


MINISGS = AircraftProfile(elevator_travel_rad=ELEVATOR_RANGE_RAD,
                          aileron_travel_rad=AILERON_RANGE_RAD, trim_alpha_rad=(-0.157, 0.227),
                          alpha_stall_deg=13.0, gains=InnerLoopGains())
"""minisgs: its XML's travel; its lift table from C_L 0 (-9 deg) to its peak (13 deg)."""


def aircraft_profile(name: str) -> AircraftProfile:
    """The profile of JSBSim aircraft ``name`` (any other shipped glider is taken as minisgs,
    whose layout the vehicle was built on)."""
    if name not in BIRDS:
        return MINISGS
    spec = bird_spec(name)
    de, da = math.radians(ELEVATOR_TRAVEL_DEG), math.radians(AILERON_TRAVEL_DEG)
    return AircraftProfile(elevator_travel_rad=(-de, de), aileron_travel_rad=(-da, da),
                           trim_alpha_rad=(spec.alpha_zero_lift_rad, spec.alpha_stall_rad),
                           alpha_stall_deg=math.degrees(spec.alpha_stall_rad),
                           gains=bird_gains(name, spec.K_e_per_rad))

"""How well a JSBSim aircraft's inner loop makes the flown C_L follow the ESC's C_L target:
in a held still-air glide, the target swings sinusoidally (as the ESC's dither swings it) and
the flown C_L is fitted at the same frequency after 4 s: its gain and phase against the
target, and the rms tracking error as a share of the swing's rms. The bandwidth is the lowest
frequency of the sweep where the gain falls below 1/sqrt(2) or the phase below -90 deg."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from soaring_sim.core.species import get_airframe
from soaring_sim.jsbsim import aircraft as ac
from soaring_sim.jsbsim.glide import glide_config
from soaring_sim.jsbsim.vehicle import JSBSimOptions, JSBSimVehicle

SWEEP_RADPS = (1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 50.0)


@dataclass(frozen=True, kw_only=True)
class Tracking:
    """The flown C_L against a sinusoidal target at ``omega_radps``."""

    omega_radps: float
    gain: float
    phase_deg: float
    rms_error_share: float
    """rms(flown - target) / rms(the target's swing)"""
    elevator_max_deg: float
    """the largest elevator deflection from its mean"""

    def text(self) -> str:
        return (f'{self.omega_radps:g} rad/s: gain {self.gain:.3f}, phase {self.phase_deg:+.1f} '
                f'deg, rms error {100 * self.rms_error_share:.1f}% of the swing, elevator '
                f'+-{self.elevator_max_deg:.1f} deg')


def track(aircraft: str, omega_radps: float, *, CL0: float = 0.8, swing: float = 0.1,
          seconds: float = 12.0, dt_s: float = 0.005,
          options: JSBSimOptions | None = None) -> Tracking:
    """The tracking of a target C_L0 + swing sin(omega t) in a glide at C_L0."""
    config = glide_config(get_airframe(aircraft), CL0, t_s=seconds + 5.0, dt_s=dt_s)
    vehicle = JSBSimVehicle(config, aircraft, options)
    n = round(seconds / dt_s)
    t = np.arange(1, n + 1) * dt_s
    target, flown, elevator = np.empty(n), np.empty(n), np.empty(n)
    for k in range(n):
        vehicle.step(swing * omega_radps * math.cos(omega_radps * k * dt_s))
        target[k], flown[k] = vehicle.CL_target, ac.lift_coefficient(vehicle.fdm)
        elevator[k] = vehicle.fdm['fcs/elevator-pos-rad']
    keep = t > 4.0
    basis = np.column_stack([np.sin(omega_radps * t[keep]), np.cos(omega_radps * t[keep]),
                             np.ones(keep.sum())])
    (ts, tc, _), *_ = np.linalg.lstsq(basis, target[keep], rcond=None)
    (fs, fc, _), *_ = np.linalg.lstsq(basis, flown[keep], rcond=None)
    ratio = complex(fs, fc) / complex(ts, tc)
    swing_rms = math.hypot(ts, tc) / math.sqrt(2.0)
    error = float(np.sqrt(np.mean((flown[keep] - target[keep]) ** 2)))
    de = elevator[keep]
    return Tracking(omega_radps=omega_radps, gain=abs(ratio),
                    phase_deg=math.degrees(math.atan2(ratio.imag, ratio.real)),
                    rms_error_share=error / swing_rms,
                    elevator_max_deg=math.degrees(float(np.max(np.abs(de - de.mean())))))


def bandwidth_radps(sweep: list[Tracking]) -> float:
    """The lowest swept frequency where the loop no longer follows (gain < 0.707 or phase
    < -90 deg); inf if it follows at every one."""
    for point in sorted(sweep, key=lambda p: p.omega_radps):
        if point.gain < 1.0 / math.sqrt(2.0) or point.phase_deg < -90.0:
            return point.omega_radps
    return math.inf

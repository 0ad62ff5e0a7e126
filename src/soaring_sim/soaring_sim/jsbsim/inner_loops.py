"""The inner loops of a real glider: an elevator that tracks a C_L target, ailerons that hold bank.

The ESC commands dC_L/dt; a real aircraft has no C_L actuator, only an elevator. The C_L target
C_L* integrates the command inside [CL_min, CL_max] (the point-mass model's own limiting,
soaring_sim.core.climb.limited_lift_rate), and the elevator loop closes on the C_L measured from
the wing and body's lift, CLwbh / (qbar S):

    delta_e = -(C_L* + tau_lead u) / K_e  -  k_p e  -  k_i integral(e),    e = C_L* - C_L_wb.

* The feed-forward ``-(C_L* + tau_lead u)/K_e`` is the static trim map: for minisgs the XML gives
  Cm_alpha = -0.573 and Cm_de = -1.261 /rad, so a trimmed elevator is de = -0.454 alpha, and
  CL_alpha ~ 4.4 /rad makes the trimmed dC_L/d(delta_e) about -9.5 /rad (K_e = 9.5, i.e. 6 deg
  of elevator per unit C_L). The lead ``tau_lead u`` uses the command u = dC_L*/dt, known exactly,
  to cancel the lag of the short-period mode (about 8 rad/s, damping 0.8 near 10 m/s).
* The loop closes on the wing-body C_L, not on the total: the elevator's own lift answers an
  elevator move the wrong way first (trailing edge up pushes the tail down before alpha
  builds up), and a loop on the total C_L chases that dip (measured: with k_p 2 it drove the
  elevator to its stop within 15 steps of the start while the total C_L fell from 0.30 to
  0.16). The C_L reported as flown is the total, so the elevator's lift shows as an error.
* The PI terms remove what the linear map gets wrong (the C_L(alpha) table is not straight,
  ground effect, the pitch moment of the drag about the CG) and hold C_L through the phugoid.
  The trimmed gain of elevator to C_L does not depend on airspeed, so the gains are not
  scheduled. Chosen on the default climb (soaring_sim.jsbsim.climb_setup) among k_p 0.5-4 rad,
  k_i 2-30 rad/s, lead 0.1-0.2 s, each also held to 40 s still-air glides at C_L 0.4, 0.6 and
  0.8: k_p 4 rad, k_i 10 rad/s, lead 0.2 s tracks the ESC's dither best among the loops that
  hold every glide (C_L flown misses the target by 0.11 rms, alpha stays within -10 and
  +2 deg, 24.8 J gained against the point mass's 33.0 J), and holds glides at C_L 0.5-0.8 with
  L/D within 2 % of the point mass's (7 % at 0.4 and 0.9, 11 % at 1.0). Loops with k_i 2 and
  k_p up to 1 stall in a held glide. Measured on the glide at C_L 0.5, a C_L step of 0.2 rises
  to 90 % in 0.07 s, then rings at about 1.6 Hz (peak 0.75, trough 0.34 for a target of 0.7;
  mean over 1-3 s after the step 0.689): the loop's bandwidth is about that of the ESC's
  10 rad/s dither, which is why the C_L flown lags the target in a climb.
  minisgs' lift table starts at alpha = -9 deg (C_L 0); below it JSBSim holds the end value.

Bank hold: positive aileron gives a positive (right-wing-down) roll moment; with Cl_p = -0.47
the roll mode of minisgs is ~0.02 s, so the aileron is in effect a roll-rate command and a
proportional loop with rate damping suffices: delta_a = k_phi (phi* - phi) - k_p_roll p, a first-
order bank response of time constant ~1/(4.4 k_phi) s (0.23 s at k_phi = 1). Angles in rad
in JSBSim's convention (phi positive right wing down). Throttle stays 0 (gliders).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

ELEVATOR_RANGE_RAD = (math.radians(-28.0), math.radians(23.0))
"""minisgs elevator travel (fcs/elevator-pos-rad for a norm of -1 and +1)."""
AILERON_RANGE_RAD = (math.radians(-20.0), math.radians(15.0))
"""minisgs aileron travel (fcs/left-aileron-pos-rad for a norm of -1 and +1)."""


@dataclass(frozen=True, kw_only=True)
class InnerLoopGains:
    """Gains of the elevator C_L tracker and of the aileron bank hold (see the module text)."""

    K_e_per_rad: float = 9.5
    """trimmed |dC_L/d delta_e|, 1/rad, for the feed-forward"""
    tau_lead_s: float = 0.2
    """lead on the commanded dC_L/dt, s"""
    k_p_rad: float = 4.0
    """elevator per unit C_L error, rad"""
    k_i_radps: float = 10.0
    """elevator per unit C_L error and second, rad/s"""
    k_q_s: float = 0.0
    """elevator per pitch rate, rad/(rad/s): a pitch damper (0 for minisgs, whose short period
    is damped; the birds' is not, birds/tuning.py)"""
    k_phi: float = 1.0
    """aileron per bank error, rad/rad"""
    k_p_roll_s: float = 0.05
    """aileron per roll rate, rad/(rad/s)"""

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not math.isfinite(value) or value < 0.0:
                raise ValueError(f'{name} must be finite and >= 0, got {value!r}')
        if self.K_e_per_rad <= 0.0:
            raise ValueError(f'K_e_per_rad must be > 0, got {self.K_e_per_rad!r}')


def to_norm(angle_rad: float, travel_rad: tuple[float, float]) -> float:
    """A surface angle as JSBSim's command norm in [-1, 1] (aerosurface_scale: 0 -> 0,
    +1 -> the positive stop, -1 -> the negative stop); saturates at the stops."""
    low, high = travel_rad
    norm = angle_rad / high if angle_rad >= 0.0 else -angle_rad / low
    return min(1.0, max(-1.0, norm))


class ElevatorTracker:
    """Elevator angle (rad) that makes the flown C_L follow the target C_L*."""

    def __init__(self, gains: InnerLoopGains, dt_s: float,
                 travel_rad: tuple[float, float]) -> None:
        """``travel_rad``: the elevator's stops (rad, JSBSim's signs: the aircraft profile's)."""
        self.gains = gains
        self.dt_s = dt_s
        self.travel_rad = travel_rad
        self.integral = 0.0
        """integral of the C_L error, s"""

    def command(self, CL_target: float, CL_rate_per_s: float, CL_flown: float,
                q_radps: float = 0.0) -> float:
        """Elevator angle in rad for the target, its rate, the C_L measured now and the pitch
        rate (rad/s, nose up positive)."""
        g = self.gains
        error = CL_target - CL_flown
        feed_forward = -(CL_target + g.tau_lead_s * CL_rate_per_s) / g.K_e_per_rad
        angle = (feed_forward - g.k_p_rad * error - g.k_i_radps * self.integral
                 + g.k_q_s * q_radps)
        low, high = self.travel_rad
        if low < angle < high or (angle <= low and error < 0.0) or (angle >= high and error > 0.0):
            self.integral += error * self.dt_s  # no wind-up against a stop
        return min(high, max(low, angle))


def aileron_command(gains: InnerLoopGains, phi_target_rad: float, phi_rad: float,
                    p_radps: float, travel_rad: tuple[float, float]) -> float:
    """Aileron angle in rad holding bank ``phi_target_rad`` (JSBSim's sign convention)."""
    angle = gains.k_phi * (phi_target_rad - phi_rad) - gains.k_p_roll_s * p_radps
    low, high = travel_rad
    return min(high, max(low, angle))

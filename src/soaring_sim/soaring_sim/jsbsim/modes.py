"""The natural modes of a JSBSim aircraft, measured in JSBSim: trimmed in a still-air glide
with the inner loops off (surfaces held), the aircraft is disturbed and the response fitted.

- short period: an elevator pulse (0.1 s); pitch rate q(t) over the next 2 s fitted to a
  damped sinusoid A exp(-zeta w t) sin(w sqrt(1 - zeta^2) t + phi) + c;
- phugoid: the airspeed over the next 60 s after the same pulse, fitted the same way from 3 s
  on (the short period has died out);
- roll: an aileron step; roll rate p(t) over the first 0.2 s fitted to p_ss (1 - exp(-t/tau))
  (later the sideslip it builds, with no fin to stop it, turns p back).
The textbook estimates beside them (Etkin & Reid): phugoid w = sqrt(2) g/V and
zeta = 1/(sqrt(2) L/D); roll tau = -2 V Ixx / (Cl_p qbar S b^2), for the birds' spec.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit

from soaring_sim.core.species import get_airframe
from soaring_sim.jsbsim.glide import glide_config, point_mass_glide
from soaring_sim.jsbsim.vehicle import JSBSimVehicle

DT_S = 0.005


@dataclass(frozen=True, kw_only=True)
class Mode:
    """A fitted mode: natural frequency rad/s and damping ratio (oscillatory), or time
    constant s (first order)."""

    name: str
    omega_radps: float = float('nan')
    zeta: float = float('nan')
    tau_s: float = float('nan')

    def text(self) -> str:
        if math.isfinite(self.tau_s):
            return f'{self.name}: time constant {self.tau_s:.3f} s'
        period = 2.0 * math.pi / (self.omega_radps * math.sqrt(max(1e-12, 1 - self.zeta ** 2)))
        return (f'{self.name}: {self.omega_radps:.2f} rad/s, damping {self.zeta:.3f} '
                f'(period {period:.2f} s)')


def _damped(t, A, zeta, omega, phi, c):
    return A * np.exp(-zeta * omega * t) * np.sin(omega * np.sqrt(np.clip(1 - zeta ** 2, 1e-9,
                                                                          None)) * t + phi) + c


def _fit_oscillation(name: str, t: np.ndarray, y: np.ndarray, omega_guess: float) -> Mode:
    guess = (float(np.ptp(y)) / 2 or 1e-3, 0.3, omega_guess, 0.0, float(np.mean(y)))
    (A, zeta, omega, phi, c), _ = curve_fit(_damped, t, y, p0=guess, maxfev=20000,
                                            bounds=([-np.inf, 0.0, 0.05, -10.0, -np.inf],
                                                    [np.inf, 0.999, 200.0, 10.0, np.inf]))
    return Mode(name=name, omega_radps=float(omega), zeta=float(zeta))


def _trimmed(aircraft: str, CL: float) -> JSBSimVehicle:
    return JSBSimVehicle(glide_config(get_airframe(aircraft), CL, t_s=100.0, dt_s=DT_S),
                         aircraft)


def _run(vehicle: JSBSimVehicle, seconds: float, names: tuple[str, ...],
         set_at: dict[float, dict[str, float]]) -> dict[str, np.ndarray]:
    fdm, n = vehicle.fdm, round(seconds / DT_S)
    out = {k: np.empty(n) for k in names}
    for k in range(n):
        for prop, value in set_at.get(round(k * DT_S, 6), {}).items():
            fdm[prop] = value
        fdm.run()
        for key in names:
            out[key][k] = fdm[key]
    out['t'] = np.arange(1, n + 1) * DT_S
    return out


def longitudinal_modes(aircraft: str, CL: float = 0.8) -> tuple[Mode, Mode]:
    """Short period and phugoid of ``aircraft`` trimmed at ``CL``, surfaces held."""
    vehicle = _trimmed(aircraft, CL)
    trim = vehicle.fdm['fcs/elevator-cmd-norm']
    pulse = {0.0: {'fcs/elevator-cmd-norm': trim + 0.05}, 0.1: {'fcs/elevator-cmd-norm': trim}}
    r = _run(vehicle, 60.0, ('velocities/q-rad_sec', 'velocities/vt-fps'), pulse)
    t, q, V = r['t'], r['velocities/q-rad_sec'], r['velocities/vt-fps'] * 0.3048
    after = (t > 0.12) & (t < 2.0)
    short = _fit_oscillation('short period', t[after] - 0.12, q[after], 10.0)
    late = t > 3.0
    V0 = point_mass_glide(get_airframe(aircraft), CL).V_a_mps
    phugoid = _fit_oscillation('phugoid', t[late] - 3.0, V[late], math.sqrt(2) * 9.81 / V0)
    return short, phugoid


def roll_mode(aircraft: str, CL: float = 0.8) -> Mode:
    """The roll subsidence of ``aircraft`` trimmed at ``CL``: an aileron step, held."""
    vehicle = _trimmed(aircraft, CL)
    r = _run(vehicle, 0.2, ('velocities/p-rad_sec',), {0.0: {'fcs/aileron-cmd-norm': 0.1}})
    t, p = r['t'], r['velocities/p-rad_sec']
    (p_ss, tau), _ = curve_fit(lambda t, p_ss, tau: p_ss * (1 - np.exp(-t / tau)), t, p,
                               p0=(float(p[-1]) or 1e-3, 0.05), bounds=([-np.inf, 1e-4],
                                                                        [np.inf, 10.0]))
    return Mode(name='roll', tau_s=float(tau))

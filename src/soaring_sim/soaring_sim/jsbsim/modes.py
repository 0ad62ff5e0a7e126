"""The natural modes of a JSBSim aircraft, measured in JSBSim with the inner loops off
(surfaces held).

- short period and phugoid: the aircraft glides SETTLE_S seconds from its trim at the C_L
  asked for, then JSBSim's own model is linearised there: the body velocities u, w, the pitch
  rate q and the pitch angle theta are set one at a time a little off (``ic/...``,
  ``run_ic``) and JSBSim's accelerations read back (central differences). Each eigenvalue of
  that Jacobian is named by its eigenvector, not by its speed: the short period moves alpha
  and q with the airspeed almost still, the phugoid trades airspeed and pitch at almost
  constant alpha (``alpha_share``, the part of alpha against the relative airspeed change).
  A light glider's short period may be slower than a heavy one's phugoid, and overdamped
  (two real eigenvalues: damping >= 1, no period).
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
from soaring_sim.jsbsim.glide import glide_config
from soaring_sim.jsbsim.vehicle import JSBSimVehicle

DT_S = 0.005
SETTLE_S = 30.0
"""Glide with the surfaces held before the linearisation: the start (trimmed on C_L, not on
the pitching moment) settles towards the glide the held surfaces give."""
LONGITUDINAL = ('u-fps', 'w-fps', 'q-rad_sec', 'theta-rad')
"""The longitudinal states, by their JSBSim names (velocities/..., attitude/...; ic/...)."""
JACOBIAN_STEP = 0.01
"""Central-difference step: 1% of the airspeed in u and w, 0.01 rad/s in q, 0.01 rad in theta
(between half and twice it the birds' eigenvalues move by less than 0.05%, minisgs' by 1.3%)."""


@dataclass(frozen=True, kw_only=True)
class Mode:
    """A mode: natural frequency rad/s and damping ratio (a pair of eigenvalues; overdamped,
    damping >= 1, when both are real), or time constant s (first order)."""

    name: str
    omega_radps: float = float('nan')
    zeta: float = float('nan')
    tau_s: float = float('nan')
    eigenvalues: tuple[complex, ...] = ()
    alpha_share: float = float('nan')
    """|alpha| / (|alpha| + |dV / V|) of its eigenvector: near 1 for a short period, near 0
    for a phugoid."""

    def text(self) -> str:
        if math.isfinite(self.tau_s):
            return f'{self.name}: time constant {self.tau_s:.3f} s'
        head = f'{self.name}: {self.omega_radps:.2f} rad/s, damping {self.zeta:.3f}'
        if self.zeta >= 1.0:
            taus = ' and '.join(f'{-1.0 / lam.real:.3f}' for lam in sorted(
                self.eigenvalues, key=lambda lam: lam.real))
            return f'{head} (overdamped, no period: time constants {taus} s)'
        period = 2.0 * math.pi / (self.omega_radps * math.sqrt(1 - self.zeta ** 2))
        return f'{head} (period {period:.2f} s)'


def named_modes(jacobian: np.ndarray, u_fps: float, w_fps: float) -> tuple[Mode, Mode]:
    """(short period, phugoid) of the longitudinal Jacobian in (u, w, q, theta), about the
    body velocities ``u_fps``, ``w_fps``: the eigenvalues ranked by their eigenvectors'
    ``alpha_share``, the two with the most alpha the short period (module docstring)."""
    lam, vectors = np.linalg.eig(jacobian)
    V2 = u_fps ** 2 + w_fps ** 2
    dV = np.abs(u_fps * vectors[0] + w_fps * vectors[1]) / V2  # dV / V
    dalpha = np.abs(u_fps * vectors[1] - w_fps * vectors[0]) / V2
    share = dalpha / (dalpha + dV)
    first, second = _two_modes(lam, share)
    if share[first].mean() < share[second].mean():
        first, second = second, first
    return (_mode('short period', lam[first], float(share[first].mean())),
            _mode('phugoid', lam[second], float(share[second].mean())))


def _two_modes(lam: np.ndarray, share: np.ndarray) -> tuple[list[int], list[int]]:
    """The four eigenvalues' indices as two modes: a conjugate pair is a mode, the other two
    the other; four reals pair by their alpha share (the two with the most alpha, the rest)."""
    pair = [i for i in range(4) if lam[i].imag > 0.0]
    if pair:
        i = pair[0]
        mate = int(np.argmin(np.abs(lam - np.conj(lam[i]))))
        return [i, mate], [j for j in range(4) if j not in (i, mate)]
    order = [int(i) for i in np.argsort(-share)]
    return order[:2], order[2:]


def _mode(name: str, pair: np.ndarray, share: float) -> Mode:
    """The mode of two eigenvalues (a conjugate pair, or two reals)."""
    omega = math.sqrt(abs((pair[0] * pair[1]).real))
    zeta = -float((pair[0] + pair[1]).real) / (2.0 * omega)
    return Mode(name=name, omega_radps=omega, zeta=zeta,
                eigenvalues=tuple(complex(v) for v in pair), alpha_share=share)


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
    """Short period and phugoid of ``aircraft`` gliding at ``CL``, surfaces held (module
    docstring)."""
    vehicle = _trimmed(aircraft, CL)
    _run(vehicle, SETTLE_S, (), {})
    fdm = vehicle.fdm
    return named_modes(longitudinal_jacobian(fdm), fdm['velocities/u-fps'],
                       fdm['velocities/w-fps'])


def longitudinal_jacobian(fdm) -> np.ndarray:
    """d(u, w, q, theta)/dt against (u, w, q, theta) (ft/s, rad/s, rad) at the aircraft's
    state, from JSBSim's accelerations at states set a little off it (``run_ic``); the other
    states held. Leaves the aircraft at the last state set."""
    held = {name: fdm[prop] for name, prop in (
        ('h-sl-ft', 'position/h-sl-ft'), ('phi-rad', 'attitude/phi-rad'),
        ('psi-true-rad', 'attitude/psi-rad'), ('v-fps', 'velocities/v-fps'),
        ('p-rad_sec', 'velocities/p-rad_sec'), ('r-rad_sec', 'velocities/r-rad_sec'))}
    x0 = np.array([fdm[f'velocities/{LONGITUDINAL[0]}'], fdm[f'velocities/{LONGITUDINAL[1]}'],
                   fdm[f'velocities/{LONGITUDINAL[2]}'], fdm['attitude/theta-rad']])

    def rates(x: np.ndarray) -> np.ndarray:
        for name, value in held.items():
            fdm[f'ic/{name}'] = value
        for name, value in zip(LONGITUDINAL, x, strict=True):
            fdm[f'ic/{name}'] = value
        fdm.run_ic()
        return np.array([fdm['accelerations/udot-ft_sec2'], fdm['accelerations/wdot-ft_sec2'],
                         fdm['accelerations/qdot-rad_sec2'], fdm['velocities/q-rad_sec']])

    speed = math.hypot(x0[0], x0[1])
    steps = np.array([JACOBIAN_STEP * speed, JACOBIAN_STEP * speed, JACOBIAN_STEP,
                      JACOBIAN_STEP])
    columns = [(rates(x0 + step * e) - rates(x0 - step * e)) / (2.0 * step)
               for step, e in zip(steps, np.eye(4), strict=True)]
    return np.stack(columns, axis=1)


def roll_mode(aircraft: str, CL: float = 0.8) -> Mode:
    """The roll subsidence of ``aircraft`` trimmed at ``CL``: an aileron step, held."""
    vehicle = _trimmed(aircraft, CL)
    r = _run(vehicle, 0.2, ('velocities/p-rad_sec',), {0.0: {'fcs/aileron-cmd-norm': 0.1}})
    t, p = r['t'], r['velocities/p-rad_sec']
    (p_ss, tau), _ = curve_fit(lambda t, p_ss, tau: p_ss * (1 - np.exp(-t / tau)), t, p,
                               p0=(float(p[-1]) or 1e-3, 0.05), bounds=([-np.inf, 1e-4],
                                                                        [np.inf, 10.0]))
    return Mode(name='roll', tau_s=float(tau))

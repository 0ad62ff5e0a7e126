"""Loading a JSBSim aircraft, and JSBSim's units and frames turned into the project's.

JSBSim works in feet, pounds and slugs in a local north-east-down (NED) frame, with roll phi
positive right wing down and heading psi from north, clockwise. The project's world is ENU
(x east, y north, z up), psi from east counter-clockwise (psi = 90 deg flies north, upwind),
and a positive phi turns left (psi increasing, soaring_sim.core.model). Hence
``psi_project = atan2(north, east)`` of the air-relative velocity and ``phi_project = -phi_JSBSim``.
"""

from __future__ import annotations

import contextlib
import math
import os
from pathlib import Path
from typing import Any

FT_M = 0.3048
"""m per ft (exact)."""
LBF_N = 4.4482216152605
"""N per lbf (exact)."""
SLUG_KG = 14.593902937206364
"""kg per slug."""
SLUG_FT3_KGPM3 = SLUG_KG / FT_M**3
"""kg/m^3 per slug/ft^3."""
RANKINE_K = 5.0 / 9.0
"""K per degree Rankine."""

GLIDERS = ('minisgs', 'sgs126', 'SGS')
"""The gliders JSBSim ships (named in errors; any aircraft directory of the package loads)."""


def jsbsim_module() -> Any:
    """The ``jsbsim`` module, or ValueError with a one-line reason when it is not installed."""
    try:
        import jsbsim
    except ImportError:
        raise ValueError('JSBSim is not installed (pip install jsbsim==1.3.3)') from None
    return jsbsim


def root_dir() -> Path:
    """The directory of JSBSim's shipped data (aircraft/, engine/, systems/)."""
    return Path(jsbsim_module().get_default_root_dir())


def aircraft_root(name: str) -> Path:
    """The JSBSim root that holds aircraft ``name``: the project's file of a bird of the paper
    (written on demand, soaring_sim.jsbsim.birds), else JSBSim's shipped data; ValueError when
    there is no such aircraft."""
    from soaring_sim.jsbsim.birds.files import bird_root
    from soaring_sim.jsbsim.birds.spec import BIRDS

    if name in BIRDS:
        return bird_root(name)
    known = ', '.join([*BIRDS, *GLIDERS])
    if not name or '/' in name or name.startswith('.'):
        raise ValueError(f'unknown JSBSim aircraft {name!r} (gliders: {known})')
    if not (root_dir() / 'aircraft' / name / f'{name}.xml').is_file():
        raise ValueError(f'unknown JSBSim aircraft {name!r} (gliders: {known})')
    return root_dir()


def aircraft_xml(name: str) -> Path:
    """The model file of aircraft ``name``; ValueError when there is no such aircraft."""
    return aircraft_root(name) / 'aircraft' / name / f'{name}.xml'


@contextlib.contextmanager
def _quiet_stdout() -> Any:
    """Silence JSBSim's C++ banner and loader messages (written to file descriptor 1)."""
    with open(os.devnull, 'w') as devnull:
        saved = os.dup(1)
        try:
            os.dup2(devnull.fileno(), 1)
            yield
        finally:
            os.dup2(saved, 1)
            os.close(saved)


def load_fdm(name: str, dt_s: float) -> Any:
    """A fresh ``FGFDMExec`` with aircraft ``name`` loaded, stepping at ``dt_s`` seconds."""
    root = aircraft_root(name)  # one-line error for a bad name before JSBSim prints anything
    jsbsim = jsbsim_module()
    jsbsim.FGJSBBase().debug_lvl = 0
    with _quiet_stdout():
        fdm = jsbsim.FGFDMExec(str(root))
        fdm.set_debug_level(0)
        loaded = fdm.load_model(name)
    if not loaded:
        raise ValueError(f'JSBSim could not load aircraft {name!r}')
    fdm.set_dt(dt_s)
    return fdm


def density_bias_R(rho_kgpm3: float) -> float:
    """``atmosphere/delta-T`` (degrees Rankine) that gives sea-level density ``rho_kgpm3`` in
    JSBSim's standard atmosphere (pressure held at 101325 Pa, so rho scales as 1/T)."""
    T_sl_R = 518.67
    rho_sl = 0.0023768907688269184 * SLUG_FT3_KGPM3  # ISA 1.225 kg/m^3
    return T_sl_R * rho_sl / rho_kgpm3 - T_sl_R


def air_velocity_enu(fdm: Any) -> tuple[float, float, float]:
    """The air-relative velocity (east, north, up) in m/s: ground velocity minus the wind."""
    vn = fdm['velocities/v-north-fps'] - fdm['atmosphere/total-wind-north-fps']
    ve = fdm['velocities/v-east-fps'] - fdm['atmosphere/total-wind-east-fps']
    vd = fdm['velocities/v-down-fps'] - fdm['atmosphere/total-wind-down-fps']
    return ve * FT_M, vn * FT_M, -vd * FT_M


def ground_velocity_enu(fdm: Any) -> tuple[float, float, float]:
    """The inertial velocity (east, north, up) in m/s."""
    return (fdm['velocities/v-east-fps'] * FT_M, fdm['velocities/v-north-fps'] * FT_M,
            -fdm['velocities/v-down-fps'] * FT_M)


def air_path_angles(v_enu: tuple[float, float, float]) -> tuple[float, float, float]:
    """(V_a m/s, gamma rad, psi rad) of an air-relative ENU velocity, the project's angles."""
    ve, vn, vu = v_enu
    speed = math.sqrt(ve * ve + vn * vn + vu * vu)
    return speed, math.asin(vu / speed), math.atan2(vn, ve)


def lift_drag_N(fdm: Any) -> tuple[float, float]:
    """JSBSim's aerodynamic lift and drag in N at the last evaluated state (the sums of its
    LIFT and DRAG axes, ``forces/fwz-aero-lbs`` and ``forces/fwx-aero-lbs``, both positive)."""
    return fdm['forces/fwz-aero-lbs'] * LBF_N, fdm['forces/fwx-aero-lbs'] * LBF_N


def lift_coefficient(fdm: Any) -> float:
    """C_L flown: JSBSim's aerodynamic lift / (qbar S)."""
    q_S = fdm['aero/qbar-psf'] * fdm['metrics/Sw-sqft']
    return fdm['forces/fwz-aero-lbs'] / q_S if q_S > 0.0 else 0.0


def wing_body_lift_coefficient(fdm: Any) -> float:
    """The wing and body's C_L (JSBSim's CLwbh / (qbar S)): the lift of alpha alone, without the
    elevator's own lift, which answers an elevator move the wrong way first."""
    q_S = fdm['aero/qbar-psf'] * fdm['metrics/Sw-sqft']
    return fdm['aero/coefficient/CLwbh'] / q_S if q_S > 0.0 else 0.0


def mass_kg(fdm: Any) -> float:
    """The aircraft's mass in kg."""
    return fdm['inertia/mass-slugs'] * SLUG_KG

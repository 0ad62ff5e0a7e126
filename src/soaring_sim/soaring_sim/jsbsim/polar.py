"""A JSBSim aircraft's drag polar as JSBSim computes it: C_L and C_D read from its forces at
angles of attack across the lift curve (level flight, surfaces centred, no rotation)."""

from __future__ import annotations

import math

import numpy as np

from soaring_sim.jsbsim import aircraft as ac


def jsbsim_polar(aircraft: str, alphas_deg: np.ndarray, V_mps: float = 15.0) -> np.ndarray:
    """Rows (alpha deg, C_L, C_D) of ``aircraft`` at each angle of attack (the drag and lift
    JSBSim's aerodynamics give at that state, divided by qbar S)."""
    fdm = ac.load_fdm(aircraft, 0.01)
    rows = []
    for alpha in np.asarray(alphas_deg, dtype=float):
        fdm['ic/h-agl-ft'] = 100.0 / ac.FT_M
        fdm['ic/vt-fps'] = V_mps / ac.FT_M
        fdm['ic/alpha-rad'] = math.radians(alpha)
        fdm['ic/gamma-rad'] = 0.0
        fdm.run_ic()
        q_S = fdm['aero/qbar-psf'] * fdm['metrics/Sw-sqft']
        rows.append((alpha, fdm['forces/fwz-aero-lbs'] / q_S, fdm['forces/fwx-aero-lbs'] / q_S))
    return np.array(rows)

"""The climb a JSBSim aircraft flies by default: altitude, speed and wind of a model glider.

For minisgs (5.0 kg, 2.44 m span, C_L = 1 at about 4.5 m/s in JSBSim's model):

- wind: z_ref = 10 m, h0 = 0.03 m (open grass, the roughness of the paper's Richardson setting)
  and VW_ref = 8 m/s at 10 m, a fresh breeze of the kind model gliders are dynamic-soared in,
  comparable with the glider's own 5-10 m/s;
- start: z0 = 2 m (0.8 span: clear of the ground at a 10 deg bank, out of most ground
  effect), V0 = 10 m/s (about twice its C_L = 1 speed, as the paper's WAN starts at 20 m/s,
  about twice its own), level, flying upwind (psi0 = 90 deg), bank 10 deg as the paper's
  featured climb;
- C_L0 = 0.3 (a 1.5 g pull-up at 10 m/s, as WAN's C_L0 = 1 at 20 m/s is about 1.8 g),
  C_L in [0, 1.1] (below the table's stall C_L of 1.26), V_min 4.5 m/s (its stall speed at
  C_L 1.1).

Of the 36 set-ups tried (V0 10, 12, 15 m/s; VW_ref 5, 8 m/s; C_L0 0.3, 0.5, 0.7; z0 2, 3 m) this
is the one where both vehicles complete the climb (end 'climb_end') with the largest gains:
faster starts and larger C_L0 pull up harder than the ESC's dither can follow and stall.

The ESC gains stay the project's one tuning: the ESC's claim is to be model-free. Every value is
a climb setting (``--set KEY=VALUE`` overrides it).
"""

from __future__ import annotations

from typing import Any

from soaring_sim.core.paper_reading import DEFAULT_REGIME, esc_regime, fig2_state
from soaring_sim.jsbsim.birds.spec import BIRDS

CLIMB_SETUPS: dict[str, dict[str, Any]] = {
    'minisgs': {'species': 'minisgs', 'VW_ref_mps': 8.0, 'z_ref_m': 10.0, 'h0_m': 0.03,
                'z0_m': 2.0, 'V0_mps': 10.0, 'gamma0_deg': 0.0, 'psi0_deg': 90.0,
                'phi_deg': 10.0, 'CL0': 0.3, 'CL_min': 0.0, 'CL_max': 1.1, 'V_min_mps': 4.5,
                't_max_s': 30.0},
}
"""Climb settings per aircraft (keys of soaring_sim.core.species.AIRCRAFT)."""


def climb_setup(vehicle: str) -> dict[str, Any]:
    """The default climb settings of ``vehicle`` ('jsbsim:<aircraft>'; {} for the point mass),
    with ``vehicle`` itself: a bird of the paper flies its species' featured climb (the Fig. 2
    state and gains of the default reading, phi 10 deg)."""
    if not vehicle.startswith('jsbsim:'):
        return {}
    aircraft = vehicle.removeprefix('jsbsim:')
    if aircraft in BIRDS:
        return (esc_regime(DEFAULT_REGIME).gains | fig2_state(aircraft)
                | {'species': aircraft, 'phi_deg': 10.0, 'vehicle': vehicle})
    return CLIMB_SETUPS.get(aircraft, {}) | {'vehicle': vehicle}

"""What a flight of cycles flies unless told otherwise: the settings ``soaring soar`` and the
least-wind study start from, over ClimbConfig's own defaults (the paper's climb's)."""

from __future__ import annotations

from typing import Any

SOAR_DEFAULTS: dict[str, Any] = {
    'flight': 'cycles',
    't_max_s': 600.0,
    'VW_ref_mps': 15.0,
    'z_floor_m': 1.0,
    'CL0': 1.3,
    'z0_m': 1.6,
    'V0_mps': 20.0,
    'psi0_deg': 0.0,
    'phi_deg': 0.0,
}
"""Ten minutes of flight (the horizon), a wind at 31.5 m of 15 m/s (1.1 times the least that
sustains WAN's default controller, docs/cycles.md), the sea-clearance floor of the cycle of
least wind (optimal.cycle_result.CycleProblem.z_min_m: 1 m; the flight ends, ground strike,
below it), the constant C_L the guidance's defaults were chosen with (1.3), and a level start
across the wind at the lower turn's height, wings level."""

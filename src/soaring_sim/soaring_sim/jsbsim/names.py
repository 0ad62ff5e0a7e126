"""The names the JSBSim vehicles go by: ``jsbsim:<aircraft>`` for each aircraft with a
point-mass entry (soaring_sim.core.species.AIRCRAFT), so a climb can be flown by both."""

from __future__ import annotations

from soaring_sim.core.species import AIRCRAFT

JSBSIM_PREFIX = 'jsbsim:'
JSBSIM_VEHICLES = tuple(f'{JSBSIM_PREFIX}{name}' for name in AIRCRAFT)
"""The JSBSim vehicles listed as choices (any aircraft JSBSim ships can be named)."""

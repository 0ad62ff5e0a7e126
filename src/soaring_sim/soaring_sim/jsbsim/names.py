"""The names the JSBSim vehicles go by: ``jsbsim:<aircraft>`` for minisgs (with its point-mass
entry in soaring_sim.core.species.AIRCRAFT) and for each bird of the paper (flown against the
point mass of its own species), so a climb can be flown by both vehicles."""

from __future__ import annotations

from soaring_sim.core.species import AIRCRAFT
from soaring_sim.jsbsim.birds.spec import BIRDS

JSBSIM_PREFIX = 'jsbsim:'
JSBSIM_VEHICLES = tuple(f'{JSBSIM_PREFIX}{name}' for name in (*AIRCRAFT, *BIRDS))
"""The JSBSim vehicles listed as choices (any aircraft JSBSim ships can be named)."""

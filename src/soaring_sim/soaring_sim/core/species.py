"""Morphology of the supplement's Table 1 (Pennycuick 1982 and Richardson et al. 2018)."""

from __future__ import annotations

from soaring_sim.core.model import Airframe

SPECIES: dict[str, Airframe] = {
    'WAN_a': Airframe(name='WAN_a', m_kg=8.73, S_m2=0.611, AR=15.0),
    'BBA': Airframe(name='BBA', m_kg=3.79, S_m2=0.356, AR=13.1),
    'GHA': Airframe(name='GHA', m_kg=3.79, S_m2=0.352, AR=13.5),
    'WAN_b': Airframe(name='WAN_b', m_kg=12.0, S_m2=0.84, AR=12.56),
}
"""Keyed by the names used on the command line; WAN is an alias of WAN_a."""
AIRCRAFT: dict[str, Airframe] = {
    # JSBSim's minisgs model glider: mass, area and span^2/area from its XML, C_D0 and e fitted
    # to its trimmed polar (soaring_sim.jsbsim.airframes.identify_minisgs_like, tested there).
    'minisgs': Airframe(name='minisgs', m_kg=5.0213, S_m2=3.9233, AR=1.5155, CD0=0.002171,
                        oswald_e=3.689),
}
"""Point-mass entries of the JSBSim aircraft, so a climb can be flown by both vehicles."""

ROLL_LIMITS: dict[str, tuple[float, float]] = {
    'WAN_a': (75.0, 90.0), 'WAN_b': (75.0, 80.0), 'BBA': (75.0, 120.0), 'GHA': (75.0, 120.0),
    'minisgs': (60.0, 60.0),
}
"""Largest bank (deg) and roll rate (deg/s) of each airframe: the roll command's limits (the
paper gives none; its climbs hold the bank). Albatrosses bank to 70-80 deg in the optimal
dynamic-soaring cycles of Sachs (2005) and Zhao (2004); the larger the span the slower the
roll (WAN's 3 m against the mollymawks' 2.1-2.2 m); minisgs, a model glider, keeps to 60 deg and
60 deg/s. The JSBSim birds share their species' limits."""

ALIASES = {'WAN': 'WAN_a', 'WAN(a)': 'WAN_a', 'WAN(b)': 'WAN_b'}
"""The other names of a species (the paper's WAN, WAN (a), WAN (b)), to its one name."""


def species_name(name: str) -> str:
    """The one name of the species ``name`` names (WAN, WAN(a), WAN (a) -> WAN_a); any other
    name (BBA, an aircraft, a field data set's own code) as it is. Every comparison of species
    names goes through it, so that a line for WAN meets the sweep's WAN_a."""
    text = str(name).strip()
    return ALIASES.get(text.replace(' ', ''), text)


def roll_limits(name: str) -> tuple[float, float]:
    """(largest bank in deg, largest roll rate in deg/s) of species or aircraft ``name``."""
    return ROLL_LIMITS[get_airframe(name).name]


def get_airframe(name: str) -> Airframe:
    """Look a species (or aircraft) up by name or alias; raise ValueError naming the known ones."""
    key = species_name(name)
    table = SPECIES | AIRCRAFT
    if key not in table:
        known = ', '.join([*table, *ALIASES])
        raise ValueError(f'unknown species {name!r} (known: {known})')
    return table[key]

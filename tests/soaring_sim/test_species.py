"""Species morphology of the supplement's Table 1 and the name look-up."""

from __future__ import annotations

import pytest

from soaring_sim.model import CD0, OSWALD_E
from soaring_sim.species import ALIASES, SPECIES, get_airframe

TABLE_1: dict[str, tuple[float, float, float]] = {
    'WAN_a': (8.73, 0.611, 15.0),
    'BBA': (3.79, 0.356, 13.1),
    'GHA': (3.79, 0.352, 13.5),
    'WAN_b': (12.0, 0.84, 12.56),
}
"""(m kg, S m^2, AR) as printed in Table 1."""


def test_exactly_the_four_table_1_species() -> None:
    """The species table holds the four Table 1 birds and nothing else."""
    assert set(SPECIES) == set(TABLE_1)


@pytest.mark.parametrize('name', sorted(TABLE_1))
def test_table_1_parameters(name: str) -> None:
    """Mass, wing area and aspect ratio match Table 1; C_D0 and e are the paper's constants."""
    airframe = get_airframe(name)
    assert (airframe.m_kg, airframe.S_m2, airframe.AR) == TABLE_1[name]
    assert airframe.name == name
    assert (airframe.CD0, airframe.oswald_e) == (CD0, OSWALD_E) == (0.02, 0.9)


@pytest.mark.parametrize(
    ('alias', 'target'), [('WAN', 'WAN_a'), ('WAN(a)', 'WAN_a'), ('WAN(b)', 'WAN_b')]
)
def test_aliases(alias: str, target: str) -> None:
    """WAN (and the paper's WAN(a)/WAN(b) spelling) resolve to the Table 1 entry."""
    assert ALIASES[alias] == target
    assert get_airframe(alias) is SPECIES[target]


def test_unknown_species_raises_naming_it() -> None:
    """An unknown name is refused with a ValueError that quotes it and lists the known ones."""
    with pytest.raises(ValueError, match=r"unknown species 'Dodo'") as info:
        get_airframe('Dodo')
    assert all(name in str(info.value) for name in TABLE_1)

"""Species morphology of the supplement's Table 1 and the name look-up."""

from __future__ import annotations

import pytest

from soaring_sim.core.model import CD0, G_MPS2, OSWALD_E, RHO_KGPM3
from soaring_sim.core.species import ALIASES, SPECIES, get_airframe, species_name

PAPER_TABLE_1 = """
              WAN(a)   BBA     GHA     WAN(b)
    m (kg)    8.73     3.79    3.79    12
    S (m^2)   0.611    0.356   0.352   0.84
    AR        15.0     13.1    13.5    12.56
"""
"""The supplement's Table 1 ("Morphological parameters from Paper 1 and Paper 2"), typed from
the paper as printed (columns under the paper's names), not copied from species.py."""


def _paper_table() -> dict[str, dict[str, float]]:
    header, *rows = [line.split() for line in PAPER_TABLE_1.strip().splitlines()]
    table: dict[str, dict[str, float]] = {name: {} for name in header}
    for *label, a, b, c, d in rows:
        for name, value in zip(header, (a, b, c, d), strict=True):
            table[name][label[0]] = float(value)
    return table


TABLE_1 = _paper_table()


def test_exactly_the_four_table_1_species() -> None:
    """The species table holds the four Table 1 birds and nothing else."""
    assert len(SPECIES) == 4
    assert {get_airframe(name).name for name in TABLE_1} == set(SPECIES)


@pytest.mark.parametrize('paper_name', list(TABLE_1))
def test_table_1_parameters(paper_name: str) -> None:
    """Mass, wing area and aspect ratio of the species the paper's column name resolves to are
    the paper's; so are C_D0, e, g and rho (the supplement's simulation set-up)."""
    airframe = get_airframe(paper_name)
    paper = TABLE_1[paper_name]
    assert (airframe.m_kg, airframe.S_m2, airframe.AR) == (paper['m'], paper['S'], paper['AR'])
    assert (CD0, OSWALD_E, G_MPS2, RHO_KGPM3) == (0.02, 0.9, 9.81, 1.24)
    assert (airframe.CD0, airframe.oswald_e) == (0.02, 0.9)


def test_table_1_column_names_resolve_to_distinct_species() -> None:
    """WAN(a) and WAN(b) are two birds (Pennycuick's and Richardson's), BBA and GHA one each."""
    assert [get_airframe(name).name for name in TABLE_1] == ['WAN_a', 'BBA', 'GHA', 'WAN_b']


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
    assert all(name in str(info.value) for name in SPECIES)


@pytest.mark.parametrize(('name', 'one_name'), [
    ('WAN', 'WAN_a'), ('WAN(a)', 'WAN_a'), ('WAN (a)', 'WAN_a'), ('WAN_a', 'WAN_a'),
    ('WAN(b)', 'WAN_b'), ('WAN (b)', 'WAN_b'), ('BBA', 'BBA'), (' GHA ', 'GHA'),
    ('minisgs', 'minisgs'), ('a field code', 'a field code')])
def test_every_name_of_a_species_is_its_one_name(name: str, one_name: str) -> None:
    """The paper writes WAN, WAN (a) and WAN(a), a sweep WAN_a: one name for the comparisons;
    a name that is no species' is left as it is (a field data set's own code)."""
    assert species_name(name) == one_name

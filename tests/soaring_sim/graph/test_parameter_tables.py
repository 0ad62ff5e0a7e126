"""The README's parameter tables are the declarations' (generated, so they cannot drift), and
every setting of a climb has exactly one declaration."""

from __future__ import annotations

import dataclasses

from conftest import ROOT
from soaring_sim.core.config import CLIMB_SETTINGS, ClimbConfig
from soaring_sim.graph.parameter_tables import blocks_in, tables

README = ROOT / 'README.md'
TABLES = ('climb', 'dynamics', 'recorder', 'sensor', 'esc', 'floors', 'sweep')
"""The tables the README promises (its section names), written here, not taken from the code."""


def test_the_readme_holds_every_table_as_generated() -> None:
    found = blocks_in(README.read_text())
    assert set(found) == set(TABLES)
    generated = tables()
    for name in TABLES:
        assert found[name] == generated[name], (
            f'README table {name!r} is stale: run python -m soaring_sim.graph.parameter_tables '
            '--write README.md')


def test_every_climb_field_is_declared_once_with_its_default() -> None:
    fields = dataclasses.fields(ClimbConfig)
    assert [f.name for f in fields] == list(CLIMB_SETTINGS)
    for field in fields:
        assert field.metadata['setting'] is CLIMB_SETTINGS[field.name]
        assert field.default == CLIMB_SETTINGS[field.name].default


def test_the_climb_table_has_a_row_per_setting_with_its_unit() -> None:
    rows = [line for line in tables()['climb'].splitlines() if line.startswith('| `')]
    assert len(rows) == len(dataclasses.fields(ClimbConfig)) == 32
    by_name = {row.split('`')[1]: row for row in rows}
    # a few rows as the README must read them (units and ranges typed from the README's text)
    assert by_name['dt_s'].startswith('| `dt_s` | s | `0.00125` | > 0 |')
    assert by_name['rate_hz'].startswith('| `rate_hz` | Hz | `200` | in (0, 1000] |')
    assert by_name['dropout_prob'].startswith('| `dropout_prob` | - | `0` | in [0, 1) |')
    assert by_name['phi_deg'].startswith('| `phi_deg` | deg | `10` | in (-90, 90) |')

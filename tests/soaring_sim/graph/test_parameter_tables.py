"""The docs pages' parameter tables are the declarations' (generated, so they cannot drift), and
every setting of a climb has exactly one declaration."""

from __future__ import annotations

import dataclasses

from conftest import ROOT
from soaring_guidance.cycle_esc import CYCLE_ESC_SETTINGS
from soaring_guidance.law import GUIDANCE_SETTINGS
from soaring_sim.core.config import CLIMB_SETTINGS, ClimbConfig
from soaring_sim.graph.parameter_tables import blocks_in, tables

DOCS = ROOT / 'docs'
TABLES = {'climb': 'nodes.md', 'dynamics': 'nodes.md', 'recorder': 'nodes.md',
          'sensor': 'faults.md', 'esc': 'nodes.md', 'floors': 'seeking.md', 'sweep': 'dataset.md',
          'guidance': 'cycles.md', 'cycle_esc': 'cycle-esc.md'}
"""The tables the docs promise and the page of each, written here, not taken from the code."""


def test_the_docs_hold_every_table_once_as_generated() -> None:
    found = {page.name: blocks_in(page.read_text()) for page in sorted(DOCS.glob('*.md'))}
    where = {name: [page for page, blocks in found.items() if name in blocks]
             for blocks in found.values() for name in blocks}
    assert where == {name: [page] for name, page in TABLES.items()}
    generated = tables()
    for name, page in TABLES.items():
        assert found[page][name] == generated[name], (
            f'docs/{page} table {name!r} is stale: run python -m '
            'soaring_sim.graph.parameter_tables --write docs')
    assert 'settings:' not in (ROOT / 'README.md').read_text()


def test_every_climb_field_is_declared_once_with_its_default() -> None:
    fields = dataclasses.fields(ClimbConfig)
    assert [f.name for f in fields] == list(CLIMB_SETTINGS)
    for field in fields:
        assert field.metadata['setting'] is CLIMB_SETTINGS[field.name]
        assert field.default == CLIMB_SETTINGS[field.name].default


def test_the_climb_table_has_a_row_per_setting_with_its_unit() -> None:
    rows = [line for line in tables()['climb'].splitlines() if line.startswith('| `')]
    # every ClimbConfig field but the guidance's and the cycle ESC's, which docs/cycles.md's
    # and docs/cycle-esc.md's tables hold (40 of the climb, and the wind change's 3)
    assert len(rows) == len(dataclasses.fields(ClimbConfig)) - len(GUIDANCE_SETTINGS) - len(
        CYCLE_ESC_SETTINGS) == 43
    guidance = [line for line in tables()['guidance'].splitlines() if line.startswith('| `')]
    assert {row.split('`')[1] for row in guidance} >= set(GUIDANCE_SETTINGS)
    by_name = {row.split('`')[1]: row for row in rows}
    # a few rows as docs/nodes.md must read them (units and ranges typed from its text)
    assert by_name['dt_s'].startswith('| `dt_s` | s | `0.00125` | > 0 |')
    assert by_name['rate_hz'].startswith('| `rate_hz` | Hz | `200` | in (0, 1000] |')
    assert by_name['dropout_prob'].startswith('| `dropout_prob` | - | `0` | in [0, 1) |')
    assert by_name['phi_deg'].startswith('| `phi_deg` | deg | `10` | in (-90, 90) |')

"""The Movebank reading's settings: the defaults its sources give, and the docs' table."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from bio_compare.field_reference import movebank_settings
from bio_compare.movebank.settings import MovebankSettings, settings_table

DOCS = Path(__file__).resolve().parents[3] / 'docs' / 'comparison.md'


def test_the_defaults_are_the_papers_and_richardsons() -> None:
    s = MovebankSettings()
    # the supplement: z_ref = 10 m and h0 = 0.03 m for the comparison with Richardson et al.;
    # Richardson et al. (2018): a leeway of 0.51 times the wind at 5 m; the paper's subset
    assert (s.z_ref_m, s.h0_m, s.leeway_factor, s.leeway_height_m) == (10.0, 0.03, 0.51, 5.0)
    assert (s.direction_filter, s.ground_speed_from) == ('upwind', 'fixes')


def test_field_set_values_are_checked_by_their_declarations() -> None:
    assert movebank_settings({'max_gap_s': '30', 'wind_height_m': None}).max_gap_s == 30.0
    with pytest.raises(ValueError, match='--field-set direction_filter'):
        movebank_settings({'direction_filter': 'downwind'})
    with pytest.raises(ValueError, match='--field-set h0_m must be finite'):
        movebank_settings({'h0_m': float('nan')})


def test_the_docs_hold_the_settings_table() -> None:
    page = DOCS.read_text()
    table = re.search(r'<!-- movebank-settings:begin -->\n(.*?)\n<!-- movebank-settings:end -->',
                      page, flags=re.S)
    assert table is not None and table.group(1) == settings_table(), \
        'docs/comparison.md: paste bio_compare.movebank.settings.settings_table() between ' \
        'its movebank-settings markers'

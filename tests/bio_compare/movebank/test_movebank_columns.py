"""Movebank column names in either spelling, and the wind annotation among them."""

from __future__ import annotations

import pytest

from bio_compare.field_data import FieldDataError
from bio_compare.movebank.columns import Columns, key

ERA5_U = 'ECMWF ERA5 SL Wind (10 m above Ground U Component)'
ERA5_V = 'ECMWF ERA5 SL Wind (10 m above Ground V Component)'


def test_dashes_dots_and_case_give_one_key() -> None:
    assert key('location-long') == key('location.long') == key('Location.Long') \
        == 'location-long'
    # R's read.csv spelling of an Env-DATA name: every other character a '.'
    assert key('ECMWF.ERA5.SL.Wind..10.m.above.Ground.U.Component.') == key(ERA5_U)


def test_the_annotation_pair_and_its_height_are_found_in_either_spelling() -> None:
    for u, v in ((ERA5_U, ERA5_V), ('ECMWF.ERA5.SL.Wind..100.m.above.Ground.U.Component.',
                                    'ECMWF.ERA5.SL.Wind..100.m.above.Ground.V.Component.')):
        wind = Columns(['timestamp', u, v], 'f.csv').wind()
        assert (wind.u, wind.v) == (u, v)
        assert wind.height_m == (10.0 if u == ERA5_U else 100.0)


def test_a_named_pair_takes_the_given_height() -> None:
    wind = Columns(['u10', 'v10'], 'f.csv').wind('u10', 'v10', 12.5)
    assert (wind.u, wind.v, wind.height_m) == ('u10', 'v10', 12.5)
    with pytest.raises(FieldDataError, match='give it with wind_height_m='):
        Columns(['u10', 'v10'], 'f.csv').wind('u10', 'v10')
    with pytest.raises(FieldDataError, match="no column 'u100'"):
        Columns(['u10', 'v10'], 'f.csv').wind('u100', 'v10', 10.0)


def test_no_half_and_ambiguous_annotations() -> None:
    assert Columns(['timestamp'], 'f.csv').wind() is None
    with pytest.raises(FieldDataError, match='only a u component'):
        Columns([ERA5_U], 'f.csv').wind()
    narr = ['NCEP NARR SFC Wind (10 m above Ground U Component)',
            'NCEP NARR SFC Wind (10 m above Ground V Component)']
    with pytest.raises(FieldDataError, match='several wind annotations'):
        Columns([ERA5_U, ERA5_V, *narr], 'f.csv').wind()


def test_a_missing_column_is_named_with_its_spellings() -> None:
    with pytest.raises(FieldDataError) as err:
        Columns(['timestamp'], 'f.csv').require('individual-local-identifier',
                                                'tag-local-identifier')
    assert str(err.value).startswith("f.csv: missing column 'individual-local-identifier' or "
                                     "'tag-local-identifier'")

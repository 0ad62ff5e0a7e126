"""Field data in: the samples CSV and the published-lines YAML, and their refusals."""

from __future__ import annotations

from pathlib import Path

import pytest

from bio_compare.field_data import FieldDataError, read_samples


def _csv(tmp_path: Path, text: str) -> Path:
    path = tmp_path / 'field.csv'
    path.write_text(text)
    return path


def test_units_are_converted_to_si(tmp_path: Path) -> None:
    path = _csv(tmp_path, 'V_a [km/h],V_g [kn],V_wf,VW_ref [m/s],species\n36,10,2.5,8,WAN\n')
    samples = read_samples(path, 'richardson')
    assert samples.columns['V_a'][0] == pytest.approx(10.0)
    assert samples.columns['V_g'][0] == pytest.approx(5.14444)
    assert samples.columns['V_wf'][0] == 2.5
    assert list(samples.columns['species']) == ['WAN']


@pytest.mark.parametrize('text, named', [
    ('V_a,V_g,VW_ref\n1,2,3\n', "'V_wf'"),                      # missing column
    ('V_a,V_g,V_wf,VW_ref\n1,two,3,4\n', "'V_g'"),              # text in a numeric column
    ('V_a,V_g,V_wf,VW_ref\n', 'no data rows'),                  # no rows
    ('V_a [furlong/s],V_g,V_wf,VW_ref\n1,2,3,4\n', "'V_a'"),    # unknown unit
    ('V_a,V_g,V_wf,VW_ref,colour\n1,2,3,4,red\n', "'colour'"),  # unknown column
    ('V_a,V_g,V_wf,VW_ref\n1,nan,3,4\n', "'V_g'"),              # not finite
    ('', 'empty'),
])
def test_bad_csv_is_refused_naming_the_column(text: str, named: str, tmp_path: Path) -> None:
    with pytest.raises(FieldDataError, match=named) as info:
        read_samples(_csv(tmp_path, text), 'richardson')
    assert '\n' not in str(info.value)


def test_pennycuick_needs_species(tmp_path: Path) -> None:
    with pytest.raises(FieldDataError, match="'species'"):
        read_samples(_csv(tmp_path, 'V_a,V_g\n10,12\n'), 'pennycuick')

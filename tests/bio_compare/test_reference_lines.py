"""The published-lines YAML of the Pennycuick-style comparison."""

from __future__ import annotations

from pathlib import Path

import pytest

from bio_compare.field_data import FieldDataError
from bio_compare.reference_lines import read_lines

EXAMPLE = Path(__file__).resolve().parents[2] / 'configs' / 'pennycuick_lines.example.yaml'


def test_lines_means_and_where_they_were_read(tmp_path: Path) -> None:
    path = tmp_path / 'lines.yaml'
    path.write_text('- {species: WAN, slope: -0.3, intercept: 15.2, mean_V_a_mps: 15.0,\n'
                    '   figure: "Pennycuick (1982), Fig. 11", source: by hand}\n'
                    '- {species: BBA, slope: -0.2, intercept: 12}\n')
    lines, means = read_lines(path)
    # WAN by the species' one name, as a sweep names it (soaring_sim.core.species)
    assert (lines['WAN_a'].slope, lines['WAN_a'].intercept) == (-0.3, 15.2)
    assert lines['WAN_a'].source == 'Pennycuick (1982), Fig. 11, by hand'
    assert (lines['BBA'].intercept, means) == (12.0, {'WAN_a': 15.0})


def test_the_first_versions_keys_are_still_read(tmp_path: Path) -> None:
    path = tmp_path / 'lines.yaml'
    path.write_text('- {dataset: WAN, slope: -0.3, intercept: 15.2, mean_V_a: 15.0}\n')
    lines, means = read_lines(path)
    assert lines['WAN_a'].slope == -0.3 and means == {'WAN_a': 15.0}


@pytest.mark.parametrize('text, message', [
    ('- {species: WAN, slope: steep, intercept: 1}\n', 'item 1: slope must be a finite number'),
    ('- {species: WAN, slope: .nan, intercept: 1}\n', 'item 1: slope must be a finite number'),
    ('- {species: WAN, slope: 1}\n', "item 1: missing key 'intercept'"),
    ('- {species: WAN, slope: 1, intercep: 2}\n',
     "item 1: unknown key(s) 'intercep' (did you mean intercept?)"),
    ('- {species: WAN, slope: 1, intercept: 2}\n- {species: WAN, slope: 1, intercept: 3}\n',
     "item 2: a second line for species 'WAN' (= WAN_a)"),
    ('- {species: WAN_a, slope: 1, intercept: 2}\n- {species: WAN(a), slope: 1, intercept: 3}\n',
     "item 2: a second line for species 'WAN(a)' (= WAN_a)"),
    ('slope: 1\n', 'must be a non-empty list of lines'),
    ('- [1, 2]\n', 'item 1: not a mapping'),
    ('- {species: WAN, slope: [1\n', 'is not YAML'),
])
def test_a_bad_file_gets_one_line(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / 'lines.yaml'
    path.write_text(text)
    with pytest.raises(FieldDataError) as err:
        read_lines(path)
    assert message in str(err.value) and '\n' not in str(err.value)


def test_the_example_file_reads_and_names_every_species_of_table_4() -> None:
    lines, means = read_lines(EXAMPLE)
    assert set(lines) == {'WAN_a', 'BBA', 'GHA'} == set(means)
    assert all('illustrative' in line.source for line in lines.values())

"""The histogram readings of the Richardson comparison: each L2 definition against a hand
calculation, and the bin widths reaching the edges (settings of ``bio_compare.histograms``)."""

from __future__ import annotations

import numpy as np
import pytest

from bio_compare import compare_cli
from bio_compare.datasets import Dataset
from bio_compare.histograms import BIN_WIDTH_MPS, L2, Histograms, parse_widths
from bio_compare.metrics import L2_DEFINITIONS, common_edges, l2_distance
from bio_compare.richardson import compare

# Bins of 0.5 m/s on [0, 1.5]: a has 2, 1, 1 of its 4 samples per bin, b has 0, 1, 3.
#   probabilities P = (1/2, 1/4, 1/4), Q = (0, 1/4, 3/4); P - Q = (1/2, 0, -1/2)
#   densities p = P / 0.5 = (1, 1/2, 1/2), q = (0, 1/2, 3/2); p - q = (1, 0, -1)
#   cumulative at the right edges F = (1/2, 3/4, 1), G = (0, 1/4, 1); F - G = (1/2, 1/2, 0)
NARROW = (np.array([0.25, 0.25, 0.75, 1.25]), np.array([0.75, 1.25, 1.25, 1.25]),
          np.array([0.0, 0.5, 1.0, 1.5]))
NARROW_BY_HAND = {
    'density': np.sqrt((1 + 0 + 1) * 0.5),             # 1
    'probability': np.sqrt(0.25 + 0 + 0.25),           # 0.7071
    'density-values': np.sqrt(1 + 0 + 1),              # 1.4142
    'cdf': np.sqrt((0.25 + 0.25 + 0) * 0.5),           # 0.5
}
# Bins of 2 m/s on [0, 4]: a has 3, 1 of 4 samples per bin, b has 1, 3.
#   P = (3/4, 1/4), Q = (1/4, 3/4); P - Q = (1/2, -1/2)
#   p = P / 2 = (3/8, 1/8), q = (1/8, 3/8); p - q = (1/4, -1/4)
#   F = (3/4, 1), G = (1/4, 1); F - G = (1/2, 0)
WIDE = (np.array([1.0, 1.0, 1.0, 3.0]), np.array([1.0, 3.0, 3.0, 3.0]),
        np.array([0.0, 2.0, 4.0]))
WIDE_BY_HAND = {
    'density': np.sqrt((1 / 16 + 1 / 16) * 2),         # 0.5
    'probability': np.sqrt(0.25 + 0.25),               # 0.7071
    'density-values': np.sqrt(1 / 16 + 1 / 16),        # 0.3536
    'cdf': np.sqrt((0.25 + 0) * 2),                    # 0.7071
}


def test_the_readings_are_the_four_defined_here() -> None:
    assert set(L2_DEFINITIONS) == set(NARROW_BY_HAND) == set(L2.choices)
    assert L2.default == 'density'


@pytest.mark.parametrize('case, by_hand', [(NARROW, NARROW_BY_HAND), (WIDE, WIDE_BY_HAND)],
                         ids=['0.5 m/s bins', '2 m/s bins'])
@pytest.mark.parametrize('definition', list(NARROW_BY_HAND))
def test_each_l2_definition_matches_the_hand_calculation(case, by_hand, definition) -> None:
    a, b, edges = case
    assert l2_distance(a, b, edges, definition) == pytest.approx(by_hand[definition], rel=1e-12)
    assert l2_distance(b, a, edges, definition) == pytest.approx(by_hand[definition], rel=1e-12)
    assert l2_distance(a, a.copy(), edges, definition) == 0.0


def test_the_default_is_the_density_reading_and_an_unknown_one_is_refused() -> None:
    a, b, edges = NARROW
    assert l2_distance(a, b, edges) == l2_distance(a, b, edges, 'density')
    with pytest.raises(ValueError, match="unknown L2 definition 'counts'"):
        l2_distance(a, b, edges, 'counts')


def test_the_bin_width_option_sets_each_variable_or_all() -> None:
    assert {n: s.default for n, s in BIN_WIDTH_MPS.items()} == {'V_a': 1.0, 'V_g': 1.0,
                                                                 'VW_ref': 2.0}
    assert parse_widths('V_a=1,V_g=1,VW_ref=2') == {'V_a': 1.0, 'V_g': 1.0, 'VW_ref': 2.0}
    assert parse_widths('V_a=0.5') == {'V_a': 0.5, 'V_g': 1.0, 'VW_ref': 2.0}
    assert parse_widths(' VW_ref = 1 , V_g=0.25') == {'V_a': 1.0, 'V_g': 0.25, 'VW_ref': 1.0}
    assert parse_widths('0.5') == {'V_a': 0.5, 'V_g': 0.5, 'VW_ref': 0.5}


@pytest.mark.parametrize('text, message', [
    ('V_a=0', 'bin width of V_a must be > 0'),
    ('-1', 'bin width must be > 0, got -1.0'),
    ('V_g=fast', 'bin width of V_g must be a number'),
    ('V_wf=1', 'no histogram of V_wf'),
    ('V_a=1,V_a=2', 'V_a given twice'),
    ('V_a', "'V_a' is neither a width in m/s nor NAME=MPS"),
    ('V_a=1,V_g', "'V_g' is not NAME=MPS"),
    ('V_a=nan', 'must be finite'),
    (',', 'no bin width given'),
])
def test_a_bad_bin_width_is_refused_in_one_line(text: str, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        parse_widths(text)


@pytest.mark.parametrize('argv, named', [
    (['--bin-width-mps', 'V_a=0'], 'V_a'),
    (['--bin-width-mps', 'Va=1'], 'Va'),
    (['--l2', 'counts'], 'counts'),
])
def test_the_command_refuses_a_bad_reading_with_exit_2(argv, named, tmp_path, capsys) -> None:
    with pytest.raises(SystemExit) as stop:
        compare_cli.main([str(tmp_path / 'bag'), '--reference-dataset', 'J_Wdot', *argv])
    assert stop.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and named in err[0], err


def test_the_width_sets_the_edges_the_comparison_bins_on() -> None:
    """Edges on multiples of the width: V_a samples 0.25, 0.75 against 0.75, 0.75 fall in one
    bin [0, 1] at 1 m/s (L2 0) but in two, [0, 0.5] and [0.5, 1], at 0.5 m/s: per-bin
    probabilities (1/2, 1/2) against (0, 1), probability L2 sqrt(1/4 + 1/4)."""
    assert common_edges([0.25, 0.75], [0.75], 1.0).tolist() == [0.0, 1.0]
    assert common_edges([0.25, 0.75], [0.75], 0.5).tolist() == [0.0, 0.5, 1.0]
    assert common_edges([-0.3, 2.7], [1.0], 2.0).tolist() == [-2.0, 0.0, 2.0, 4.0]

    def dataset(name: str, v_a: list[float]) -> Dataset:
        return Dataset(name=name, columns={
            'V_a': np.array(v_a), 'V_g': np.array([10.0, 12.0]), 'V_wf': np.array([-4.0, -2.0]),
            'VW_ref': np.array([6.0, 8.0]), 'resample': np.zeros(2, dtype=np.int64)})

    esc, ref = dataset('esc', [0.25, 0.75]), dataset('ref', [0.75, 0.75])
    coarse = compare(esc, ref, Histograms(l2='probability'))
    fine = compare(esc, ref, Histograms(widths={'V_a': 0.5}, l2='probability'))
    assert coarse.l2['V_a'] == 0.0
    assert fine.l2['V_a'] == pytest.approx(np.sqrt(0.5), rel=1e-12)
    assert fine.l2['V_g'] == coarse.l2['V_g'] == 0.0  # the other widths keep their defaults
    with pytest.raises(ValueError, match='bin width of VW_ref must be > 0'):
        Histograms(widths={'VW_ref': 0.0})
    with pytest.raises(ValueError, match='unknown l2'):
        Histograms(l2='counts')

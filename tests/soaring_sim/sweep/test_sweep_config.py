"""Sweep configs: the shipped Table 2 grids, their counts beside the paper's, and refusals."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from soaring_sim.sweep.config import load_sweep_config, sweep_config_from_mapping
from soaring_sim.sweep.grid_counts import count_lines

CONFIGS = Path(__file__).resolve().parents[3] / 'configs'
TINY: dict[str, Any] = {
    'name': 'tiny', 'species': ['BBA'], 'objectives': ['edot'],
    'axes': {'VW_ref_mps': {'min': 4, 'max': 12, 'step': 4},
             'psi0_deg': {'min': 45, 'max': 135, 'step': 45}},
    'fixed': {'dt_s': 0.01},
}


def _with(path: tuple[str, ...], value: Any) -> dict[str, Any]:
    data = copy.deepcopy(TINY)
    node = data
    for key in path[:-1]:
        node = node.setdefault(key, {})
    node[path[-1]] = value
    return data


def test_shipped_grids_multiply_out_as_the_table_prints_them() -> None:
    penny = load_sweep_config(CONFIGS / 'pennycuick.yaml')
    rich = load_sweep_config(CONFIGS / 'richardson.yaml')
    assert penny.shape == (8, 16, 5, 9, 5, 3) and rich.shape == (8, 16, 5, 9, 9, 3)
    assert (penny.combinations(), penny.simulations()) == (86_400, 259_200)
    assert (rich.combinations(), rich.simulations()) == (155_520, 311_040)
    assert penny.groups() == [('WAN_a', 'edot'), ('BBA', 'edot'), ('GHA', 'edot')]
    assert rich.groups() == [('WAN_b', 'edot'), ('WAN_b', 'wdot')]
    assert rich.selection.VW_ref_below_mps == 15.0 and penny.selection.VW_ref_below_mps is None
    assert penny.floor_mps('WAN') == 8.98 and penny.floor_mps('GHA') == 6.54
    assert rich.floor_mps('WAN_b') == 0.0
    for config in (penny, rich):  # the paper's reading
        assert config.selection.complete_only and config.sample_order == 'draw_then_filter'


def test_counts_are_printed_beside_the_paper_with_the_discrepancy_named() -> None:
    text = '\n'.join(count_lines(load_sweep_config(CONFIGS / 'richardson.yaml')))
    assert '155,520 combinations' in text and '311,040 simulations' in text
    assert 'paper states 186,624' in text and 'paper states 373,248' in text
    assert '6/5' in text and 'V0_mps had 6 values instead of 5' in text
    penny = '\n'.join(count_lines(load_sweep_config(CONFIGS / 'pennycuick.yaml')))
    assert '86,400' in penny and '103,680' in penny and 'V0_mps had 6 values' in penny


def test_axis_values_and_climb_configs_follow_the_combination_index() -> None:
    config = load_sweep_config(CONFIGS / 'pennycuick.yaml')
    np.testing.assert_allclose(config.axes[3].values(), np.arange(-45, 45.1, 11.25))
    last = config.climb_configs(2, config.combinations() - 1, config.combinations())[0]
    assert (last.species, last.VW_ref_mps, last.z0_m, last.V0_mps, last.phi_deg,
            last.psi0_deg, last.CL0) == ('GHA', 16.0, 8.0, 20.0, 45.0, 135.0, 1.0)
    second = config.climb_configs(0, 1, 2)[0]
    assert (second.CL0, second.psi0_deg, second.z_ref_m, second.h0_m) == (0.75, 45.0, 31.5,
                                                                           1e-3)


def test_as_dict_loads_back_to_the_same_config() -> None:
    config = load_sweep_config(CONFIGS / 'richardson.yaml')
    assert sweep_config_from_mapping(config.as_dict()) == config


@pytest.mark.parametrize(('path', 'value', 'match'), [
    (('axes', 'VW_ref_mps'), {'min': 12, 'max': 4, 'step': 4}, r'axis VW_ref_mps is empty'),
    (('axes', 'VW_ref_mps'), {'min': 4, 'max': 12, 'step': -4}, r'step must be > 0'),
    (('axes', 'VW_ref_mps'), {'min': 4, 'max': 12, 'step': 0}, r'step must be > 0'),
    (('axes', 'VW_ref_mps'), {'min': 4, 'max': float('inf'), 'step': 4}, r'max must be finite'),
    (('axes', 'VW_ref_mps'), {'min': 'four', 'max': 12, 'step': 4}, r'min must be a number'),
    (('axes', 'VW_ref_mps'), {'min': 4, 'max': 12, 'step': 3}, r'not a whole number'),
    (('axes', 'VW_ref_mps'), {'min': 4, 'max': 12, 'stride': 4},
     r"unknown key\(s\) 'stride' \(did you mean step\?\)"),
    (('axes', 'dt_s'), {'min': 0.01, 'max': 0.02, 'step': 0.01}, r'set it under fixed'),
    (('axes', 'wingspan_m'), {'min': 1, 'max': 2, 'step': 1}, r'axis wingspan_m: not a'),
    (('species',), ['BBA', 'XYZ'], r"unknown species 'XYZ'"),
    (('objectives',), ['edot', 'lift'], r"unknown objective 'lift'"),
    (('colour',), 'red', r"config: unknown key\(s\) 'colour'"),
    (('fixed', 'wind_dir'), 3, r"fixed: unknown key\(s\) 'wind_dir'"),
    (('fixed', 'species'), 'GHA', r'set by the top-level'),
    (('fixed', 'h0_m'), -1.0, r'h0_m must be > 0'),
    (('fixed', 'noise_sigma'), 0.1, r'ideal sensor'),
    (('selection', 'sample_filter'), 'downwind',
     r"unknown selection.sample_filter 'downwind' \(known: all, upwind"),
    (('selection', 'sample_filter'), 'airspeed_floor', r'no floor for BBA'),
    (('selection', 'complete_only'), 'yes', r'selection.complete_only must be true or false'),
    (('samples', 'order'), 'random', r"unknown samples.order 'random' \(known: draw_then_filter, "),
    (('samples', 'resamples'), 0, r'samples.resamples must be an integer in \[1, 999\], got 0'),
    (('axes', 'V0_mps'), {'min': 2, 'max': 20, 'step': 2}, r'BBA edot: V0_mps \(2.0\) must'),
    (('axes', 'CL0'), {'min': 0.5, 'max': 2.0, 'step': 0.5}, r'grid corner .*CL0'),
])
def test_bad_configs_are_refused_in_one_line(path: tuple[str, ...], value: Any,
                                             match: str) -> None:
    with pytest.raises(ValueError, match=match) as info:
        sweep_config_from_mapping(_with(path, value))
    assert '\n' not in str(info.value)


def test_bad_files_are_refused_in_one_line(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r'no such config file'):
        load_sweep_config(tmp_path / 'absent.yaml')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('species: [BBA\naxes: {')
    with pytest.raises(ValueError, match=r'bad YAML \(line \d+\)'):
        load_sweep_config(bad)
    bad.write_text(yaml.safe_dump(TINY).replace('max: 12', 'max: .nan'))
    with pytest.raises(ValueError, match=r'axis VW_ref_mps max must be finite'):
        load_sweep_config(bad)
    bad.write_text('- just\n- a list\n')
    with pytest.raises(ValueError, match=r'must be a YAML mapping'):
        load_sweep_config(bad)
    good = tmp_path / 'named_by_file.yaml'
    good.write_text(yaml.safe_dump({k: v for k, v in TINY.items() if k != 'name'}))
    assert load_sweep_config(good).name == 'named_by_file'

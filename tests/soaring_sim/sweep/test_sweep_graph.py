"""Two grid points of the shipped sweeps flown through the ROS 2 graph match the sweep engine."""

from __future__ import annotations

from pathlib import Path

import pytest

from soaring_sim.bags.run_bag import read_run
from soaring_sim.core.climb import END_REASONS
from soaring_sim.core.summary import climb_summary_of
from soaring_sim.graph.launcher import run_graph
from soaring_sim.sweep import Chunk, fly_chunk
from soaring_sim.sweep.config import load_sweep_config
from soaring_sim.sweep.step_study import grid_points, point_config

pytestmark = pytest.mark.graph
CONFIGS = Path(__file__).resolve().parents[3] / 'configs'


@pytest.mark.parametrize(('name', 'seed'), [('pennycuick', 3), ('richardson', 4)])
def test_a_grid_point_through_the_graph_matches_the_sweep_engine(
        name: str, seed: int, tmp_path: Path, ros_domain: int) -> None:
    config = load_sweep_config(CONFIGS / f'{name}.yaml')
    [(group, combo)] = grid_points(config, 1, seed)
    engine = fly_chunk(config, Chunk(group, combo, combo + 1))
    run = run_graph(point_config(config, group, combo), tmp_path / 'run', timeout_s=120,
                    progress=False)
    summary = climb_summary_of(read_run(run.bag).streams['/bird/state'].columns())
    assert summary['delta_E_J'] == pytest.approx(engine['delta_E_J'][0], rel=1e-9, abs=1e-9)
    assert summary['t_f_s'] == pytest.approx(engine['t_f_s'][0], rel=1e-9)
    assert run.done['reason'] == END_REASONS[engine['end_code'][0] - 1]

"""The graph's alternative hop set-ups (soaring_common.hop) fly the same climb as the default:
state for state equal to the in-process loop, every message in the bag."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from conftest import claimed_domain
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.model import STATE_NAMES
from soaring_sim.graph.launcher import run_graph_and_read
from soaring_sim.vehicles import fly_climb

pytestmark = pytest.mark.graph
TOPICS = ('/clock', '/bird/state', '/bird/odom', '/sensor/measurement', '/esc/command')


@pytest.mark.parametrize('node_params', [{'hop_input': 'message'}, {'hop_executor': 'wait_set'},
                                         {'hop_qos': 'best_effort'}],
                         ids=lambda p: '-'.join(f'{k}={v}' for k, v in p.items()))
def test_alternative_flies_the_in_process_climb(node_params: dict[str, Any],
                                                tmp_path: Path) -> None:
    config = ClimbConfig(noise_sigma=0.0, dt_s=0.005)  # a coarser step: 704 steps, not 2,814
    with claimed_domain():
        run, record = run_graph_and_read(config, tmp_path / 'run', progress=False,
                                         node_params=node_params)
    reference = fly_climb(config)
    state = record.streams['/bird/state']
    assert run.done['reason'] == 'climb_end' and run.done['steps'] == len(reference.t_s) - 1
    np.testing.assert_array_equal(state.stamp_ns / 1e9, reference.t_s)
    scale = np.maximum(np.abs(reference.x), 1e-12)
    assert np.max(np.abs(state.position[:, :len(STATE_NAMES)] - reference.x) / scale) < 1e-9
    np.testing.assert_allclose(record.streams['/esc/command'].velocity[:, 0],
                               reference.u_CL_per_s, rtol=1e-12, atol=0)
    assert {t: record.counts[t] for t in TOPICS} == {t: len(reference.t_s) for t in TOPICS}

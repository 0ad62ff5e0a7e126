"""The set-ups the graph benchmarks compare: the default graph and its alternatives, each one
switch away (CPU pinning, or a node parameter of soaring_common.hop), measured in rounds.

Each round runs the default and then each alternative, the order rotating from round to round,
so that a slow period of the shared machine hits them alike.
"""

from __future__ import annotations

import tempfile
import textwrap
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from soaring_sim.core.config import ClimbConfig
from soaring_sim.graph.launcher import GraphRun, run_graph


@dataclass(frozen=True)
class SetUp:
    """One way to run the graph: CPU pinning (lockstep only) and further node parameters."""

    doc: str
    pin_cpus: bool = True
    node_params: dict[str, Any] = field(default_factory=dict)


DEFAULT = SetUp('the default')
HOP_ALTERNATIVES = {
    'wait-set': SetUp("the nodes' inputs served by one persistent rcl wait set instead of "
                      "rclpy's EventsExecutor (hop_executor)",
                      node_params={'hop_executor': 'wait_set'}),
    'best-effort': SetUp('the hop subscriptions best effort, volatile, depth 1, the publishers '
                         'unchanged, so the recorder still gets every message (hop_qos)',
                         node_params={'hop_qos': 'best_effort'}),
    'message-input': SetUp("the hop subscriptions take rclpy's message objects instead of bytes "
                           'read by soaring_common.wire.JointStateReader (hop_input)',
                           node_params={'hop_input': 'message'}),
}
"""Alternatives of soaring_common.hop, in lockstep and in real time."""


def describe(alternatives: dict[str, SetUp]) -> str:
    """One line per alternative, for a --help."""
    return '\n'.join(textwrap.fill(f'- {name}: {setup.doc}', width=92, subsequent_indent='  ')
                     for name, setup in alternatives.items())


def graph_run(config: ClimbConfig, setup: SetUp, run_for_s: float, *,
              timeout_s: float = 600.0) -> GraphRun:
    """One graph run of ``config`` flown for ``run_for_s`` simulated s (in laps), in a
    temporary directory."""
    with tempfile.TemporaryDirectory() as tmp:
        return run_graph(config, Path(tmp) / 'run', progress=False, pin_cpus=setup.pin_cpus,
                         timeout_s=timeout_s,
                         node_params={'run_for_s': run_for_s} | setup.node_params)


def rounds(names: list[str], repeats: int) -> Iterator[tuple[int, str]]:
    """(round, set-up name) for ``repeats`` rounds of 'default' and ``names``, rotated."""
    order = ['default', *names]
    for i in range(repeats):
        shift = i % len(order)
        for name in order[shift:] + order[:shift]:
            yield i, name

"""Bag in the loop: replay a run's recorded measurements into a fresh ESC node (and, for a
flight of cycles, its recorded states into a fresh guidance node), record what they command,
and compare with the commands of the original run, stream by stream."""

from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from soaring_common.contract import COMMAND_TOPIC, GUIDANCE_TOPIC, MEASUREMENT_TOPIC, STATE_TOPIC
from soaring_common.exit_codes import EXIT_BAD_INPUT
from soaring_sim.bags.run_bag import BagError, read_custom_run, read_run
from soaring_sim.bags.run_meta import GAIN_NAMES, require, unknown_settings
from soaring_sim.core.config import ClimbConfig, config_from_mapping
from soaring_sim.graph.launcher import (
    READY_TIMEOUT_S,
    RECORDER_NICENESS,
    node_command,
    ros_environment,
    write_params_file,
)
from soaring_sim.graph.supervisor import Supervisor

REPLAYED = {COMMAND_TOPIC: ('esc_controller', MEASUREMENT_TOPIC),
            GUIDANCE_TOPIC: ('guidance', STATE_TOPIC)}
"""Each command stream a replay regenerates: the node that answers, and the topic it answers."""


@dataclass(frozen=True, kw_only=True)
class StreamComparison:
    """One command stream of the replayed nodes against the original run's."""

    topic: str
    original_count: int
    replayed_count: int
    matched: int
    max_abs_difference: float

    @property
    def identical(self) -> bool:
        return (self.matched == self.original_count == self.replayed_count
                and self.max_abs_difference <= 1e-12)


@dataclass(frozen=True, kw_only=True)
class LoopComparison:
    """Commands of the replayed nodes against the original run's, per command stream."""

    bag: Path
    streams: tuple[StreamComparison, ...]

    @property
    def identical(self) -> bool:
        return all(s.identical for s in self.streams)

    def line(self) -> str:
        verdict = 'identical' if self.identical else 'DIFFERENT'
        parts = [f'{s.topic} {s.replayed_count} replayed against {s.original_count} recorded, '
                 f'{s.matched} matched by stamp, largest difference {s.max_abs_difference:.3g}'
                 for s in self.streams]
        return f'commands {verdict}: ' + '; '.join(parts)


def run_config(bag: Path) -> ClimbConfig:
    """The ClimbConfig the replayed ESC needs: the gains the run's ESC reported (its
    custom_data); BagError naming them when the bag does not say them (a foreign graph, or an
    ESC that made no report), never the defaults."""
    run = read_custom_run(bag)
    if not run:
        raise BagError(f'{bag}: settings unknown: the bag carries no run settings '
                       f'(custom_data {"soaring.run"!r}), so the ESC\'s gains are not known')
    try:
        gains = require(run, GAIN_NAMES, "the ESC's gains", bag)
    except ValueError as exc:
        raise BagError(str(exc)) from None
    fields = {f.name for f in dataclasses.fields(ClimbConfig)}
    known = {k: v for k, v in run.items() if k in fields and k not in unknown_settings(run)}
    return config_from_mapping(known | gains)


def replay_into_esc(bag: Path, out_dir: Path, *, rate: float = 1.0,
                    timeout_s: float = 300.0) -> Path:
    """Replay ``bag``'s measurements into a new ESC node (a flight of cycles: its states into a
    new guidance node too); return the new bag's path."""
    config = run_config(bag)
    replayed = [COMMAND_TOPIC] + ([GUIDANCE_TOPIC] if config.flight == 'cycles' else [])
    out_dir.mkdir(parents=True, exist_ok=True)
    new_bag = out_dir / 'bag'
    if new_bag.exists():
        raise BagError(f'{new_bag} already exists; choose another --out')
    (out_dir / 'logs').mkdir(exist_ok=True)
    params = write_params_file(config, out_dir / 'params.yaml', {'bag_path': str(new_bag)})
    sup = Supervisor(out_dir / 'logs', ros_environment())
    try:
        sup.start('recorder', node_command('recorder', params), niceness=RECORDER_NICENESS)
        sup.wait_for_line('recorder', 'recorder: ready', READY_TIMEOUT_S)
        for topic in replayed:
            node = REPLAYED[topic][0]
            sup.start(node, node_command(node, params))
            sup.wait_for_line('recorder', f'publisher seen on {topic}', READY_TIMEOUT_S)
        sup.start('player', [sys.executable, '-m', 'soaring_sim.bags.play', str(bag),
                             '--topics', *(REPLAYED[t][1] for t in replayed), '--rate',
                             str(rate), '--wait-for-subscribers', '2'])
        sup.wait_all(timeout_s, what='replay', refusal=_player_refusal)
    except BaseException:
        sup.stop(list(sup.procs))
        raise
    return new_bag


def _player_refusal(name: str, code: int, last_line: str) -> BagError | None:
    """The player refused the bag (a damaged file): bad input, not a graph failure."""
    if name == 'player' and code == EXIT_BAD_INPUT:
        return BagError(last_line.removeprefix('soaring bag play: '))
    return None


def compare_commands(original_bag: Path, replayed_bag: Path) -> LoopComparison:
    """Match each command stream of the original run (the ESC's, and the guidance's when it
    has one) with the replay's by stamp, and take the largest difference of any of its
    values (velocities and positions)."""
    original_run, replayed_run = read_run(original_bag), read_run(replayed_bag)
    if COMMAND_TOPIC not in original_run.streams:
        raise BagError(f'{original_bag} has no {COMMAND_TOPIC} messages')
    streams = []
    for topic in (t for t in REPLAYED if t in original_run.streams):
        original, replayed = original_run.streams[topic], replayed_run.streams.get(topic)
        if replayed is None:
            raise BagError(f'{replayed_bag} has no {topic} messages')
        common, i, j = np.intersect1d(original.stamp_ns, replayed.stamp_ns,
                                      return_indices=True)
        largest = float('inf')
        if len(common):
            a = np.hstack([original.velocity[i], original.position[i]])
            b = np.hstack([replayed.velocity[j], replayed.position[j]])
            largest = float(np.max(np.abs(a - b))) if a.size else 0.0
        streams.append(StreamComparison(topic=topic, original_count=len(original),
                                        replayed_count=len(replayed), matched=len(common),
                                        max_abs_difference=largest))
    return LoopComparison(bag=replayed_bag, streams=tuple(streams))

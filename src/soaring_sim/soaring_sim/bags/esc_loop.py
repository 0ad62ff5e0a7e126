"""Bag in the loop: replay a run's recorded measurements into a fresh ESC node (and nothing
else), record what it commands, and compare with the commands of the original run."""

from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from soaring_common.contract import COMMAND_TOPIC, MEASUREMENT_TOPIC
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


@dataclass(frozen=True, kw_only=True)
class LoopComparison:
    """Commands of the replayed ESC against the original run's."""

    bag: Path
    original_count: int
    replayed_count: int
    matched: int
    max_abs_difference: float

    @property
    def identical(self) -> bool:
        return (self.matched == self.original_count == self.replayed_count
                and self.max_abs_difference <= 1e-12)

    def line(self) -> str:
        verdict = 'identical' if self.identical else 'DIFFERENT'
        return (f'commands {verdict}: {self.replayed_count} replayed against '
                f'{self.original_count} recorded, {self.matched} matched by stamp, largest '
                f'|d(dC_L/dt)| = {self.max_abs_difference:.3g} 1/s')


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
    """Replay ``bag``'s measurements into a new ESC node; return the new bag's path."""
    config = run_config(bag)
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
        sup.start('esc_controller', node_command('esc_controller', params))
        sup.wait_for_line('recorder', f'publisher seen on {COMMAND_TOPIC}', READY_TIMEOUT_S)
        sup.start('player', [sys.executable, '-m', 'soaring_sim.bags.play', str(bag),
                             '--topics', MEASUREMENT_TOPIC, '--rate', str(rate),
                             '--wait-for-subscribers', '2'])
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
    """Match the two command streams by stamp and take the largest difference."""
    original = read_run(original_bag).streams.get(COMMAND_TOPIC)
    replayed = read_run(replayed_bag).streams.get(COMMAND_TOPIC)
    if original is None:
        raise BagError(f'{original_bag} has no {COMMAND_TOPIC} messages')
    if replayed is None:
        raise BagError(f'{replayed_bag} has no {COMMAND_TOPIC} messages')
    common, i, j = np.intersect1d(original.stamp_ns, replayed.stamp_ns, return_indices=True)
    diff = np.abs(original.velocity[i, 0] - replayed.velocity[j, 0]) if len(common) else []
    return LoopComparison(bag=replayed_bag, original_count=len(original),
                          replayed_count=len(replayed), matched=len(common),
                          max_abs_difference=float(np.max(diff)) if len(common) else float('inf'))

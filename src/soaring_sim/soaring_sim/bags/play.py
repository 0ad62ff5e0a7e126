"""The player node: republish a bag's stored bytes with their recorded timing.

Options: a rate factor, a topic filter, topic remapping, a start offset, and each topic's
recorded QoS. Types not installed here are named and skipped; the rest play.

What is played, and when, comes from the messages of every MCAP file of the bag, merged in log
time order (the start offset counts from the first message the files' statistics name), never
from metadata.yaml's start and duration, which can be wrong for a split bag.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import rclpy
from rclpy.duration import Duration
from rclpy.node import Node

from soaring_common.cli import OneLineParser
from soaring_common.command_errors import CommandEnd, failing, refusing, run_command
from soaring_common.exit_codes import EXIT_BAD_INPUT, EXIT_INTERRUPTED
from soaring_common.private_apis import RCLError
from soaring_common.signals import init_with_stop_request
from soaring_sim.bags.inspect import BagSummary, no_mcap_line, summarize
from soaring_sim.bags.messages import iter_raw, message_class
from soaring_sim.bags.qos import playback_qos
from soaring_sim.bags.run_bag import BagError

NODE_NAME = 'bag_player'
SPIN_SLICE_S = 0.002
"""Sleep granularity while waiting for a message's due time."""
PUBLISH_RETRY_S = 10.0
"""How long a sample refused by a full keep-all history is retried before play gives up."""
SETTLE_S = 0.3
"""Pause after the subscribers are matched: DDS matching is two-sided, and a reliable sample
sent before the reader side has matched too waits for a heartbeat (hundreds of ms) to arrive."""


@dataclass(frozen=True, kw_only=True)
class PlayPlan:
    """What to play: topics (recorded name -> published name), their types, and timing."""

    summary: BagSummary
    remap: dict[str, str]
    types: dict[str, str]
    unknown_types: dict[str, str] = field(default_factory=dict)
    """topic -> type name that is not installed here (skipped)."""
    rate: float = 1.0
    start_offset_s: float = 0.0


def make_plan(bag: Path, *, topics: list[str] | None = None,
              remaps: list[str] | None = None, rate: float = 1.0,
              start_offset_s: float = 0.0) -> PlayPlan:
    """Check the options against the bag; BagError or ValueError with one line when wrong."""
    if not (math.isfinite(rate) and rate > 0.0):
        raise ValueError(f'--rate must be a positive finite number, got {rate!r}')
    if not (math.isfinite(start_offset_s) and start_offset_s >= 0.0):
        raise ValueError(f'--start-offset must be a finite number >= 0, got {start_offset_s!r}')
    summary = summarize(bag)
    unreadable = next(filter(None, map(no_mcap_line, summary.files)), '')
    if unreadable:  # what bag info says of it; nothing of such a file can be played
        raise BagError(unreadable)
    span = summary.messages_span_ns
    if span is not None and start_offset_s * 1e9 > span[1] - span[0]:
        raise ValueError(f'--start-offset {start_offset_s:g} s is past the end of the bag: its '
                         f'messages span {(span[1] - span[0]) / 1e9:.3f} s')
    recorded = {t.name: t.type for t in summary.topics}
    chosen = list(recorded) if not topics else topics
    unknown = [t for t in chosen if t not in recorded]
    if unknown:
        raise ValueError(f'topic(s) not in the bag: {", ".join(unknown)}')
    remap = {t: t for t in chosen}
    for item in remaps or []:
        old, sep, new = item.partition(':=')
        if not sep or not old or not new.startswith('/'):
            raise ValueError(f'--remap expects /old:=/new, got {item!r}')
        if old not in remap:
            raise ValueError(f'--remap names {old}, which is not played')
        remap[old] = new
    types = {t: recorded[t] for t in chosen if message_class(recorded[t]) is not None}
    missing = {t: recorded[t] for t in chosen if t not in types}
    return PlayPlan(summary=summary, remap={t: remap[t] for t in types}, types=types,
                    unknown_types=missing, rate=rate, start_offset_s=start_offset_s)


class PlayerNode(Node):
    """Publishers for every played topic, with the QoS each was offered with."""

    def __init__(self, plan: PlayPlan) -> None:
        super().__init__(NODE_NAME)
        qos = {t.name: playback_qos(t.offered_qos) for t in plan.summary.topics}
        self.pubs = {topic: self.create_publisher(message_class(type_name),
                                                  plan.remap[topic], qos[topic])
                     for topic, type_name in plan.types.items()}

    def wait_for_subscribers(self, count: int, timeout_s: float, stop) -> bool:
        """Wait until every publisher has ``count`` subscribers (True) or time runs out."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and not stop.requested:
            if all(p.get_subscription_count() >= count for p in self.pubs.values()):
                return True
            time.sleep(0.02)
        return False


def first_log_time_ns(summary: BagSummary) -> int | None:
    """The bag's first log time: from the files' statistics, else its first message."""
    span = summary.messages_span_ns
    if span is not None:
        return span[0]
    first = next(iter(iter_raw(summary.files)), None)
    return None if first is None else first.log_time_ns


def play(plan: PlayPlan, node: PlayerNode, stop) -> dict[str, int]:
    """Publish every message at its due time; returns messages published per topic."""
    start_ns = None
    if plan.start_offset_s > 0:
        origin = first_log_time_ns(plan.summary)
        start_ns = None if origin is None else origin + round(plan.start_offset_s * 1e9)
    sent = {topic: 0 for topic in plan.types}
    wall_start = None
    first_ns = None
    for message in iter_raw(plan.summary.files, topics=set(plan.types), start_ns=start_ns):
        if stop.requested:
            break
        if first_ns is None:
            first_ns, wall_start = message.log_time_ns, time.perf_counter()
        due = wall_start + (message.log_time_ns - first_ns) / 1e9 / plan.rate
        while (left := due - time.perf_counter()) > 0 and not stop.requested:
            time.sleep(min(left, SPIN_SLICE_S) if left > SPIN_SLICE_S else 0)
        _publish(node.pubs[message.topic], message.data, stop)
        sent[message.topic] += 1
    return sent


class SubscribersTooSlow(Exception):
    """A keep-all topic's subscribers acknowledged nothing for PUBLISH_RETRY_S."""


def _publish(pub, data: bytes, stop) -> None:
    """Publish; a keep-all history full of unacknowledged samples (rmw refuses the sample after
    its blocking time) is retried until the subscribers catch up, so that nothing is dropped."""
    deadline = time.monotonic() + PUBLISH_RETRY_S
    while True:
        try:
            pub.publish(data)
            return
        except RCLError:
            if stop.requested:  # Ctrl-C: play stops at this message
                return
            if time.monotonic() > deadline:
                raise SubscribersTooSlow(
                    f'{pub.topic_name}: the subscribers took nothing for {PUBLISH_RETRY_S:g} s '
                    '(history full)') from None
            time.sleep(0.01)


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog='soaring bag play', description='Republish a rosbag2 MCAP bag with its timing.')
    add_play_arguments(parser)
    return parser


def add_play_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('bag', type=Path, help='bag directory (or one .mcap file)')
    parser.add_argument('--rate', type=float, default=1.0, help='playback speed factor')
    parser.add_argument('--topics', nargs='+', action='extend', metavar='TOPIC',
                        help='play only these topics (repeatable)')
    parser.add_argument('--remap', nargs='+', action='extend', default=[], metavar='OLD:=NEW',
                        help='publish a recorded topic under another name (repeatable)')
    parser.add_argument('--start-offset', type=float, default=0.0, metavar='S',
                        help='skip the first S seconds of the bag')
    parser.add_argument('--wait-for-subscribers', type=int, default=0, metavar='N',
                        help='before playing, wait until every topic has N subscribers (then '
                             '0.3 s for DDS matching to settle)')
    parser.add_argument('--wait-timeout', type=float, default=10.0, metavar='S',
                        help='give up waiting for subscribers after S seconds')


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``soaring bag play`` (and ``python -m``)."""
    args = build_parser().parse_args(argv)
    return run_command('soaring bag play', lambda: run(args))


def run(args: argparse.Namespace) -> int:
    """Play ``args.bag``; raises CommandEnd (soaring_common.command_errors) on a bad bag or
    option, or subscribers too slow to keep up."""
    with refusing(BagError, ValueError):
        plan = make_plan(args.bag, topics=args.topics, remaps=args.remap, rate=args.rate,
                         start_offset_s=args.start_offset)
    unknown = ', '.join(f'{t} ({ty})' for t, ty in plan.unknown_types.items())
    if not plan.types:
        raise CommandEnd(EXIT_BAD_INPUT, 'nothing to play: no topic of a type installed here '
                                         f'({unknown})')
    if unknown:
        print(f'soaring bag play: skipping topics of types not installed here: {unknown}',
              file=sys.stderr)
    stop = init_with_stop_request([])
    node = PlayerNode(plan)
    try:  # a BagError here: a file damaged past its summary (what came before has played)
        with refusing(BagError), failing(SubscribersTooSlow):
            if args.wait_for_subscribers > 0:
                if node.wait_for_subscribers(args.wait_for_subscribers, args.wait_timeout, stop):
                    time.sleep(SETTLE_S)
                else:
                    print(f'soaring bag play: fewer than {args.wait_for_subscribers} subscriber(s) '
                          f'after {args.wait_timeout:g} s; playing anyway', file=sys.stderr)
            print(f'soaring bag play: playing {len(plan.types)} topic(s) at rate {plan.rate:g}',
                  file=sys.stderr, flush=True)
            sent = play(plan, node, stop)
            for pub in node.pubs.values():
                pub.wait_for_all_acked(Duration(seconds=2.0))
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    counts = ', '.join(f'{plan.remap[t]} {n}' for t, n in sent.items())
    print(f'soaring bag play: published {counts}', file=sys.stderr)
    if stop.requested:
        return EXIT_INTERRUPTED
    if not any(sent.values()):
        raise CommandEnd(EXIT_BAD_INPUT, 'published nothing: the topics played have no message '
                                         f'at or after --start-offset {plan.start_offset_s:g} s')
    return 0


if __name__ == '__main__':
    sys.exit(main())

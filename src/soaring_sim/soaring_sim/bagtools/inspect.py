"""What a rosbag2 MCAP bag holds, read from metadata.yaml, or from the MCAP summary when the
bag has no metadata; every failure is a one-line BagError."""

from __future__ import annotations

from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader

from ..bag_io import BagError, error_line


@dataclass(frozen=True, kw_only=True)
class TopicInfo:
    """One topic of a bag."""

    name: str
    type: str
    count: int
    serialization_format: str = 'cdr'
    offered_qos: Any = None
    """offered_qos_profiles as stored (a YAML string in older bags, a list in newer ones)."""


@dataclass(frozen=True, kw_only=True)
class BagSummary:
    """A bag as ``ros2 bag info`` describes it."""

    path: Path
    files: list[Path]
    storage: str
    start_ns: int
    duration_ns: int
    message_count: int
    topics: list[TopicInfo] = field(default_factory=list)
    version: int | None = None
    custom_data: dict[str, str] = field(default_factory=dict)

    @property
    def size_bytes(self) -> int:
        return sum(f.stat().st_size for f in self.files)


def mcap_files(bag: Path) -> list[Path]:
    """The MCAP files of a bag directory (or the file itself); BagError if there are none."""
    bag = Path(bag)
    if not bag.exists():
        raise BagError(f'no such bag: {bag}')
    if bag.is_file():
        if bag.suffix != '.mcap':
            raise BagError(f'{bag} is not an MCAP file (storage other than mcap is not supported)')
        return [bag]
    files = sorted(bag.glob('*.mcap'))
    if not files:
        raise BagError(f'{bag} holds no .mcap file (not a rosbag2 MCAP bag)')
    return files


def summarize(bag: Path) -> BagSummary:
    """The bag's summary: metadata.yaml when present, otherwise each MCAP file's summary."""
    bag = Path(bag)
    metadata = bag / 'metadata.yaml' if bag.is_dir() else None
    if metadata is not None and metadata.exists():
        return _from_metadata(bag, metadata)
    return _from_mcap(bag, mcap_files(bag))


def _from_metadata(bag: Path, path: Path) -> BagSummary:
    try:
        doc = yaml.safe_load(path.read_text())
        info = doc['rosbag2_bagfile_information']
        files = [bag / p for p in info.get('relative_file_paths') or []]
        topics = [TopicInfo(name=t['topic_metadata']['name'], type=t['topic_metadata']['type'],
                            count=int(t['message_count']),
                            serialization_format=t['topic_metadata'].get(
                                'serialization_format', 'cdr'),
                            offered_qos=t['topic_metadata'].get('offered_qos_profiles'))
                  for t in info.get('topics_with_message_count') or []]
        summary = BagSummary(
            path=bag, files=files, storage=str(info.get('storage_identifier', '')),
            start_ns=int(info['starting_time']['nanoseconds_since_epoch']),
            duration_ns=int(info['duration']['nanoseconds']),
            message_count=int(info['message_count']), topics=topics,
            version=int(info.get('version', 0)),
            custom_data=dict(info.get('custom_data') or {}))
    except (yaml.YAMLError, KeyError, TypeError, ValueError, AttributeError) as exc:
        raise BagError(f'{path} is not rosbag2 metadata: {error_line(exc)}') from None
    if summary.storage != 'mcap':
        raise BagError(f'{bag} uses storage {summary.storage!r}; only mcap is supported')
    missing = [f.name for f in files if not f.exists()]
    if missing:
        raise BagError(f'{bag}: metadata.yaml names missing file(s) {", ".join(missing)}')
    return summary


def _from_mcap(bag: Path, files: list[Path]) -> BagSummary:
    counts: dict[tuple[str, str], int] = {}
    qos: dict[str, Any] = {}
    start, end, total = None, None, 0
    for path in files:
        try:
            with path.open('rb') as handle:
                summary = make_reader(handle).get_summary()
        except (McapError, ValueError, EOFError, OSError, KeyError) as exc:
            raise BagError(f'cannot read {path}: {error_line(exc)} (truncated? try '
                           f'`soaring_bag recover {bag}`)') from None
        if summary is None or summary.statistics is None:
            raise BagError(f'{path} has no MCAP summary (truncated? try '
                           f'`soaring_bag recover {bag}`)')
        stats = summary.statistics
        for channel_id, n in stats.channel_message_counts.items():
            channel = summary.channels[channel_id]
            schema = summary.schemas.get(channel.schema_id)
            key = (channel.topic, schema.name if schema else '')
            counts[key] = counts.get(key, 0) + n
            qos.setdefault(channel.topic, channel.metadata.get('offered_qos_profiles'))
        for channel in summary.channels.values():
            schema = summary.schemas.get(channel.schema_id)
            counts.setdefault((channel.topic, schema.name if schema else ''), 0)
        if stats.message_count:
            start = stats.message_start_time if start is None else min(start,
                                                                        stats.message_start_time)
            end = stats.message_end_time if end is None else max(end, stats.message_end_time)
        total += stats.message_count
    topics = [TopicInfo(name=t, type=ty, count=n, offered_qos=qos.get(t))
              for (t, ty), n in sorted(counts.items())]
    return BagSummary(path=bag, files=files, storage='mcap', start_ns=start or 0,
                      duration_ns=(end - start) if start is not None else 0,
                      message_count=total, topics=topics)


def format_info(summary: BagSummary) -> str:
    """The bag as ``ros2 bag info`` prints it."""
    def stamp(t_ns: int) -> str:
        when = datetime.fromtimestamp(t_ns // 1_000_000_000, tz=UTC)
        return (f'{when:%b %d %Y %H:%M:%S}.{t_ns % 1_000_000_000 // 1_000_000:03d} UTC '
                f'({t_ns // 1_000_000_000}.{t_ns % 1_000_000_000:09d})')

    width = max([len(t.name) for t in summary.topics] + [5])
    type_width = max([len(t.type) for t in summary.topics] + [4])
    lines = [
        f'Files:             {", ".join(f.name for f in summary.files)}',
        f'Bag size:          {_size(summary.size_bytes)}',
        f'Storage id:        {summary.storage}',
        f'Duration:          {summary.duration_ns // 1_000_000_000}.'
        f'{summary.duration_ns % 1_000_000_000:09d}s',
        f'Start:             {stamp(summary.start_ns)}',
        f'End:               {stamp(summary.start_ns + summary.duration_ns)}',
        f'Messages:          {summary.message_count}',
        'Topic information: ' + ('(none)' if not summary.topics else ''),
    ]
    for topic in summary.topics:
        lines.append(f'  Topic: {topic.name:<{width}} | Type: {topic.type:<{type_width}} | '
                     f'Count: {topic.count} | Serialization Format: '
                     f'{topic.serialization_format}')
    if summary.custom_data:
        lines.append('Custom data:       ' + ', '.join(sorted(summary.custom_data)))
    return '\n'.join(lines)


def _size(n: int) -> str:
    for unit in ('B', 'KiB', 'MiB', 'GiB'):
        if n < 1024 or unit == 'GiB':
            return f'{n:.1f} {unit}' if unit != 'B' else f'{n} B'
        n /= 1024  # type: ignore[assignment]
    return f'{n} B'

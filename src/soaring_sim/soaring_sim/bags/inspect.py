"""What a rosbag2 MCAP bag holds, read from metadata.yaml, or from the MCAP summary when the
bag has no metadata; every failure is a one-line BagError.

The time span of the messages always comes from the MCAP files' own statistics: rosbag2's
metadata.yaml can disagree with its files (its split test bag ``wbag`` says it starts at the
start of its last file), and the player must not trust it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import yaml
from mcap.reader import make_reader
from mcap.records import Channel, Message

from soaring_sim.bags.errors import BagError, error_line
from soaring_sim.bags.messages import RecordScan

MCAP_MAGIC = b'\x89MCAP0\r\n'
"""The 8 bytes an MCAP file starts and, once its writer has closed it, ends with."""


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
    file_stats: list[FileStats] | None = None
    """Each MCAP file's own statistics (None when a file has no readable summary)."""
    damage: str = ''
    """Why a file named by metadata.yaml has no readable summary ('' when every file has one):
    the counts are then metadata.yaml's alone."""

    @property
    def size_bytes(self) -> int:
        return sum(f.stat().st_size for f in self.files)

    @property
    def messages_span_ns(self) -> tuple[int, int] | None:
        """(first, last) log time over every file's statistics; None when unknown or empty."""
        if self.file_stats is None:
            return None
        spans = [(f.start_ns, f.end_ns) for f in self.file_stats if f.count]
        if not spans:
            return None
        return min(a for a, _ in spans), max(b for _, b in spans)

    @property
    def files_message_count(self) -> int | None:
        """Messages over every file's statistics; None when unknown."""
        return None if self.file_stats is None else sum(f.count for f in self.file_stats)

    def disagreements(self) -> list[str]:
        """Where metadata.yaml's start, duration or count differ from the files' statistics."""
        notes = []
        span = self.messages_span_ns
        if span is not None and (span[0], span[1] - span[0]) != (self.start_ns,
                                                                   self.duration_ns):
            notes.append('start and duration')
        count = self.files_message_count
        if count is not None and count != self.message_count:
            notes.append(f'message count (files hold {count})')
        return notes


@dataclass(frozen=True, kw_only=True)
class FileStats:
    """One MCAP file's statistics record: its messages' first and last log time and count."""

    path: Path
    start_ns: int
    end_ns: int
    count: int


def mcap_files(bag: Path) -> list[Path]:
    """The MCAP files of a bag directory (or the file itself); BagError if there are none."""
    bag = Path(bag)
    if not bag.exists():
        raise BagError(f'no such bag: {bag}')
    if bag.is_file():
        if bag.suffix != '.mcap':
            raise BagError(f'{bag} is not an MCAP file (storage other than mcap is not supported)')
        return [bag]
    files = sorted(bag.glob('*.mcap'), key=_natural)
    if not files:
        raise BagError(f'{bag} holds no .mcap file (not a rosbag2 MCAP bag)')
    return files


def _natural(path: Path) -> list[Any]:
    """Sort key putting bag_2.mcap before bag_10.mcap."""
    return [int(part) if part.isdigit() else part for part in re.split(r'(\d+)', path.name)]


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
    stats = []
    for path in files:
        try:
            summary_of_file = _read_summary(path, bag)
        except BagError as exc:  # a damaged file: play reads its messages up to the damage
            return replace(summary, damage=str(exc))
        stats.append(_stats_of(path, summary_of_file.statistics))
    return replace(summary, file_stats=stats)


def not_mcap(path: Path) -> str:
    """Why ``path`` holds no MCAP data at all, e.g. 'is empty' ('' when it starts with the
    MCAP magic)."""
    try:
        with path.open('rb') as handle:
            head = handle.read(len(MCAP_MAGIC))
    except OSError as exc:
        return f'cannot be opened ({exc.strerror})'
    if not head:
        return 'is empty'
    return '' if head == MCAP_MAGIC else 'is not an MCAP file (no MCAP magic at its start)'


def no_mcap_line(path: Path) -> str:
    """'cannot read PATH: it ...' when ``path`` holds no MCAP data at all (``not_mcap``), the
    line every reader of a bag gives; '' when it starts with the MCAP magic."""
    reason = not_mcap(path)
    return f'cannot read {path}: it {reason}' if reason else ''


def _closed(path: Path) -> bool:
    """Whether an MCAP file ends with the magic its writer writes when it closes the file."""
    with path.open('rb') as handle:
        size = handle.seek(0, 2)
        if size < 2 * len(MCAP_MAGIC):
            return False
        handle.seek(size - len(MCAP_MAGIC))
        return handle.read() == MCAP_MAGIC


def _read_summary(path: Path, bag: Path) -> Any:
    """The MCAP summary section of one file; BagError (one line) when it is missing or bad."""
    unreadable = no_mcap_line(path)
    if unreadable:
        raise BagError(unreadable)
    try:
        if not _closed(path):
            raise BagError(f'cannot read {path}: truncated (it ends before the MCAP footer: its '
                           f'writer did not close it); try `soaring bag recover {bag}`')
        with path.open('rb') as handle:
            summary = make_reader(handle).get_summary()
    except BagError:
        raise
    except Exception as exc:  # noqa: BLE001 (McapError, struct.error, ZstdError, OSError, ...)
        raise BagError(f'cannot read {path}: {error_line(exc)} (damaged? try '
                       f'`soaring bag recover {bag}`)') from None
    if summary is None or summary.statistics is None:
        raise BagError(f'{path} has no MCAP summary (truncated? try '
                       f'`soaring bag recover {bag}`)')
    return summary


def bag_problem(bag: Path) -> str:
    """Why rosbags could not open ``bag``, in the words of info and play, with the
    ``soaring bag recover`` hint where a recovery would help ('' when no reason is found): no
    such path, no .mcap file, an MCAP file that is not one, truncated or damaged, or no
    metadata.yaml beside sound files (what a recorder stopped before closing leaves)."""
    bag = Path(bag)
    try:
        for path in mcap_files(bag):
            _read_summary(path, bag)
    except BagError as exc:
        return str(exc)
    if bag.is_dir() and not (bag / 'metadata.yaml').exists():
        return (f'{bag} has no metadata.yaml (its recorder was stopped before closing it?); '
                f'try `soaring bag recover {bag}`')
    return ''


def readable_messages(path: Path) -> int:
    """Messages of one MCAP file that can be read: its statistics' count, or, when it has no
    readable summary, those read in file order before the first damaged record (what
    ``soaring bag recover`` copies)."""
    try:
        return _read_summary(path, path.parent).statistics.message_count
    except BagError:
        pass
    channels: set[int] = set()
    count = 0
    for record in RecordScan(path):
        if isinstance(record, Channel):
            channels.add(record.id)
        elif isinstance(record, Message) and record.channel_id in channels:
            count += 1
    return count


def damage_warning(summary: BagSummary) -> str:
    """One line for a bag whose metadata.yaml was read but one of whose files is damaged: the
    damage, the recover hint, and what can be read ('' when nothing is damaged)."""
    if not summary.damage:
        return ''
    readable = sum(readable_messages(path) for path in summary.files)
    return (f"{summary.damage} (the counts above are metadata.yaml's; {readable} of its "
            f'{summary.message_count} messages can be read)')


def _stats_of(path: Path, stats: Any) -> FileStats:
    return FileStats(path=path, start_ns=stats.message_start_time if stats.message_count else 0,
                     end_ns=stats.message_end_time if stats.message_count else 0,
                     count=stats.message_count)


def _from_mcap(bag: Path, files: list[Path]) -> BagSummary:
    counts: dict[tuple[str, str], int] = {}
    qos: dict[str, Any] = {}
    start, end, total = None, None, 0
    file_stats = []
    for path in files:
        summary = _read_summary(path, bag)
        stats = summary.statistics
        file_stats.append(_stats_of(path, stats))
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
                      message_count=total, topics=topics, file_stats=file_stats)


def format_info(summary: BagSummary) -> str:
    """The bag as ``ros2 bag info`` prints it."""
    def stamp(t_ns: int) -> str:
        when = datetime.fromtimestamp(t_ns // 1_000_000_000, tz=UTC)
        return (f'{when:%b %d %Y %H:%M:%S}.{t_ns % 1_000_000_000 // 1_000_000:03d} UTC '
                f'({t_ns // 1_000_000_000}.{t_ns % 1_000_000_000:09d})')

    def span(t_ns: int) -> str:  # an empty bag's metadata.yaml starts at 2**63 - 1 ns
        return stamp(t_ns) if summary.message_count else 'no messages'

    width = max([len(t.name) for t in summary.topics] + [5])
    type_width = max([len(t.type) for t in summary.topics] + [4])
    lines = [
        f'Files:             {", ".join(f.name for f in summary.files)}',
        f'Bag size:          {_size(summary.size_bytes)}',
        f'Storage id:        {summary.storage}',
        f'Duration:          {_seconds(summary.duration_ns)}',
        f'Start:             {span(summary.start_ns)}',
        f'End:               {span(summary.start_ns + summary.duration_ns)}',
        f'Messages:          {summary.message_count}',
    ]
    disagree = summary.disagreements()
    span = summary.messages_span_ns
    if disagree and span is not None:
        lines += [
            f'Files start:       {stamp(span[0])}',
            f'Files end:         {stamp(span[1])}',
            f'Files duration:    {_seconds(span[1] - span[0])}',
            f'Note:              metadata.yaml disagrees with the MCAP files on '
            f'{" and ".join(disagree)}; play and recover follow the files',
        ]
    lines.append('Topic information: ' + ('(none)' if not summary.topics else ''))
    for topic in summary.topics:
        lines.append(f'  Topic: {topic.name:<{width}} | Type: {topic.type:<{type_width}} | '
                     f'Count: {topic.count} | Serialization Format: '
                     f'{topic.serialization_format}')
    if summary.custom_data:
        lines.append('Custom data:       ' + ', '.join(sorted(summary.custom_data)))
    return '\n'.join(lines)


def _seconds(t_ns: int) -> str:
    return f'{t_ns // 1_000_000_000}.{t_ns % 1_000_000_000:09d}s'


def _size(n: int) -> str:
    for unit in ('B', 'KiB', 'MiB', 'GiB'):
        if n < 1024 or unit == 'GiB':
            return f'{n:.1f} {unit}' if unit != 'B' else f'{n} B'
        n /= 1024  # type: ignore[assignment]
    return f'{n} B'

"""soaring bag recover: a bag whose recorder was killed, and a truncated file, read back."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

from bag_factory import write_run_bag
from conftest import FIXTURES
from graph_helpers import finish, kill_session, start_graph, wait_for_steps
from soaring_sim.bags.inspect import summarize
from soaring_sim.bags.recover import recover
from soaring_sim.bags.run_bag import RUN_KEY, read_custom_run, read_run
from soaring_sim.core.config import ClimbConfig

RECOVER = [sys.executable, '-m', 'soaring_sim.bags.command', 'recover']
TOPICS = ('/clock', '/bird/state', '/bird/odom', '/sensor/measurement', '/esc/command')


def _assert_prefix(stamps_ns: np.ndarray, dt_ns: int) -> None:
    """Stamps 0, dt, 2 dt, ... with none missing: what was recovered is a prefix of the run."""
    assert stamps_ns[0] == 0
    assert np.all(np.diff(stamps_ns) == dt_ns)


@pytest.mark.graph
def test_a_recorder_killed_mid_run_leaves_a_recoverable_bag(tmp_path: Path,
                                                           ros_domain: int) -> None:
    out = tmp_path / 'run'
    proc = start_graph(out, 'dt_s=0.0002', 't_max_s=30.0')
    try:
        pids = wait_for_steps(out)
        time.sleep(1.5)  # a few flushed chunks
        os.kill(pids['recorder'], signal.SIGKILL)
        code, _, stderr, _ = finish(proc, timeout_s=15)
    finally:
        kill_session(proc)
    assert code != 0 and 'recorder' in stderr
    bag = out / 'bag'
    assert not (bag / 'metadata.yaml').exists()
    result = subprocess.run([*RECOVER, str(bag)], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    recovered = Path(f'{bag}.recovered')
    record = read_run(recovered)
    total = sum(record.counts.values())
    assert f'recovered {total} messages' in result.stdout
    states = record.streams['/bird/state']
    assert len(states) > 100
    _assert_prefix(states.stamp_ns, 200_000)
    # The recorder takes what has queued every 20 ms, topic by topic, and compresses a chunk
    # every 0.5 s, so at the last chunk boundary the topics can differ by a batch: tens of
    # messages at this step rate (2,000 steps/s or fewer here), never a chunk's worth.
    for topic in TOPICS:
        assert abs(record.counts[topic] - len(states)) <= 50, record.counts
    assert read_custom_run(recovered)['dt_s'] == 0.0002  # the run settings came back too
    with (recovered / 'bag.recovered.mcap').open('rb') as handle:
        assert sum(1 for _ in make_reader(handle).iter_messages()) == total


@pytest.mark.parametrize('compress', [True, False], ids=['zstd', 'uncompressed'])
def test_a_truncated_file_gives_back_its_complete_chunks(tmp_path: Path, compress: bool) -> None:
    source = tmp_path / 'whole'
    # about 40,000 messages, several chunks
    write_run_bag(source, ClimbConfig(dt_s=0.0002), compress=compress)
    mcap = next(source.glob('*.mcap'))
    cut = tmp_path / 'cut'
    cut.mkdir()
    data = mcap.read_bytes()
    (cut / 'cut.mcap').write_bytes(data[: int(len(data) * 0.6)])
    (cut / 'soaring_run.json').write_text(json.dumps(read_custom_run(source)))
    result = recover(cut, tmp_path / 'back')
    assert result.stopped_by, 'reading a truncated file must stop at the damage'
    whole = summarize(source).message_count
    assert 0 < result.total < whole
    states = read_run(tmp_path / 'back').streams['/bird/state']
    _assert_prefix(states.stamp_ns, 200_000)
    assert summarize(tmp_path / 'back').custom_data[RUN_KEY]


def test_recover_refuses_an_existing_target_and_bad_files(tmp_path: Path) -> None:
    (tmp_path / 'x.txt').write_text('not a bag')
    result = subprocess.run([*RECOVER, str(tmp_path / 'x.txt')], capture_output=True,
                            text=True, timeout=30)
    assert result.returncode == 2 and len(result.stderr.strip().splitlines()) == 1
    (tmp_path / 'b').mkdir()
    (tmp_path / 'b' / 'b.mcap').write_bytes(b'')
    (tmp_path / 'b.recovered').mkdir()
    result = subprocess.run([*RECOVER, str(tmp_path / 'b')], capture_output=True, text=True,
                            timeout=30)
    assert result.returncode == 2 and 'already exists' in result.stderr


def test_a_split_bag_killed_in_its_last_file_is_recovered_whole_up_to_the_damage(
        tmp_path: Path) -> None:
    source = FIXTURES / 'soaring' / 'split_run'
    cut = tmp_path / 'cut'
    shutil.copytree(source, cut)
    (cut / 'metadata.yaml').unlink()  # a recorder killed before it closed the bag
    last = cut / 'split_run_3.mcap'
    with last.open('rb') as handle:  # cut the last file in the middle of its last chunk
        chunk = make_reader(handle).get_summary().chunk_indexes[-1]
    last.write_bytes(last.read_bytes()[: chunk.chunk_start_offset + chunk.chunk_length // 2])
    complete = 0
    for path in sorted(source.glob('split_run_[012].mcap')):
        with path.open('rb') as handle:
            complete += make_reader(handle).get_summary().statistics.message_count
    result = recover(cut, tmp_path / 'back')
    assert result.stopped_by
    assert complete <= result.total < summarize(source).message_count
    back = read_run(tmp_path / 'back')
    assert back.run == read_custom_run(source)  # from the sidecar
    assert _chunk_compression(next((tmp_path / 'back').glob('*.mcap'))) == {'zstd'}
    assert sum(back.counts.values()) == result.total


def _chunk_compression(path: Path) -> set[str]:
    with path.open('rb') as handle:
        return {c.compression for c in make_reader(handle).get_summary().chunk_indexes}



MCAP_MAGIC = b'\x89MCAP0\r\n'


@pytest.mark.parametrize('content, where, reason', [
    (np.random.default_rng(21).bytes(5000), 'file', 'is not an MCAP file'),
    (np.random.default_rng(21).bytes(5000), 'directory', 'is not an MCAP file'),
    (MCAP_MAGIC + np.random.default_rng(21).bytes(5000), 'directory', 'holds no complete message'),
], ids=['random-bytes-file', 'directory-of-random-bytes', 'magic-then-random-bytes'])
def test_recover_refuses_a_file_with_nothing_recoverable_and_writes_nothing(
        content: bytes, where: str, reason: str, tmp_path: Path) -> None:
    garbage = tmp_path / 'bag' / 'bag.mcap'
    garbage.parent.mkdir()
    garbage.write_bytes(content)
    target = garbage if where == 'file' else garbage.parent
    result = subprocess.run([*RECOVER, str(target)], capture_output=True, text=True, timeout=60)
    assert result.returncode == 2, result.stdout + result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith('soaring bag recover: nothing to recover: ') and reason in lines[0]
    assert 'recovered' not in result.stdout
    assert not list(tmp_path.rglob('*.recovered')), 'a refused recovery must leave no bag'

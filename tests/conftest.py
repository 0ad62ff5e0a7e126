"""Test-wide setup: DDS on loopback, and a ROS domain of each test's own.

Domains are claimed with a lock file per domain id, so parallel test runs on one machine (and
the tests of one run) never share a domain.
"""

from __future__ import annotations

import fcntl
import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / 'tests' / 'fixtures'
"""Bags the tests read: real ``ros2 bag record`` bags (``rosbag2/``, see its README) and a
split run bag recorded by the project's own recorder (``soaring/``)."""
LOCK_DIR = Path(os.environ.get('TMPDIR', '/tmp')) / 'soaring-ros-domains'
DOMAIN_RANGE = range(1, 101)

os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'


def _claim_domain() -> tuple[int, int]:
    """(domain id, open lock fd) of a domain no other process holds."""
    LOCK_DIR.mkdir(parents=True, exist_ok=True)
    start = int(os.environ.get('ROS_DOMAIN_ID', '1'))
    for offset in range(len(DOMAIN_RANGE)):
        domain = DOMAIN_RANGE[(start - 1 + offset) % len(DOMAIN_RANGE)]
        fd = os.open(LOCK_DIR / f'{domain}.lock', os.O_CREAT | os.O_RDWR, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            continue
        return domain, fd
    raise RuntimeError('no free ROS domain id in 1..100')


@contextmanager
def claimed_domain() -> Iterator[int]:
    """Hold a free ROS domain and export it (with loopback discovery) while inside."""
    domain, fd = _claim_domain()
    try:
        with pytest.MonkeyPatch.context() as mp:
            mp.setenv('ROS_DOMAIN_ID', str(domain))
            mp.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
            yield domain
    finally:
        os.close(fd)


@pytest.fixture
def ros_domain() -> Iterator[int]:
    """A ROS_DOMAIN_ID held by this test alone, exported to the processes it starts."""
    with claimed_domain() as domain:
        yield domain


@pytest.fixture
def kept_figures(monkeypatch: pytest.MonkeyPatch) -> Iterator[list]:
    """The matplotlib figures the code under test saves, in order (each ``fig.savefig``
    appends ``fig``), to be looked at after the call."""
    from matplotlib.figure import Figure

    savefig = Figure.savefig
    kept: list = []

    def keep(figure: Figure, *args: object, **kwargs: object) -> None:
        kept.append(figure)
        savefig(figure, *args, **kwargs)
    monkeypatch.setattr(Figure, 'savefig', keep)
    yield kept


@pytest.fixture(scope='session')
def sweep_bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The bag of the small sweep the comparison tests read (tests/small_sweep.py), flown
    once per session."""
    from small_sweep import SMALL

    from soaring_sim.sweep import run_sweep
    from soaring_sim.sweep.config import sweep_config_from_mapping

    outcome = run_sweep(sweep_config_from_mapping(SMALL), tmp_path_factory.mktemp('sweep'),
                        progress=False)
    assert outcome.bag is not None
    return outcome.bag

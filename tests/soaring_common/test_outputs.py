"""A bad output path is refused in one line, before any work: a file where the folder should
be, a folder that cannot be made, a folder the user cannot write into. The reasons are the
OS's own (its errno strings, typed here), and whether a folder can be written into is what the
OS does when a file is made there, as another user."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

from soaring_common.command_errors import run_command
from soaring_common.outputs import new_output, output_dir


def _ending(work, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = run_command('soaring test', work)
    return code, capsys.readouterr().err


def test_a_missing_folder_is_made_with_its_parents(tmp_path: Path) -> None:
    assert output_dir(tmp_path / 'a' / 'b') == tmp_path / 'a' / 'b'
    assert (tmp_path / 'a' / 'b').is_dir()
    assert list((tmp_path / 'a' / 'b').iterdir()) == []  # the probe file leaves no trace


def test_an_existing_file_is_refused(tmp_path: Path, capsys) -> None:
    (tmp_path / 'taken').write_text('x')
    assert _ending(lambda: output_dir(tmp_path / 'taken'), capsys) == (
        2, f'soaring test: cannot use --out {tmp_path}/taken: {tmp_path}/taken is a file, '
           'not a folder\n')
    assert _ending(lambda: output_dir(tmp_path / 'taken' / 'sub', '--keep'), capsys) == (
        2, f'soaring test: cannot use --keep {tmp_path}/taken/sub: {tmp_path}/taken is a '
           'file, not a folder\n')


def test_a_folder_that_cannot_be_made_is_refused(capsys) -> None:
    assert _ending(lambda: output_dir(Path('/proc/forbidden')), capsys) == (
        2, 'soaring test: cannot use --out /proc/forbidden: No such file or directory\n')


def test_a_new_path_must_be_new_and_its_folder_writable(tmp_path: Path, capsys) -> None:
    assert new_output(tmp_path / 'new' / 'bag') == tmp_path / 'new' / 'bag'
    assert (tmp_path / 'new').is_dir() and not (tmp_path / 'new' / 'bag').exists()
    assert _ending(lambda: new_output(tmp_path / 'new'), capsys) == (
        2, f'soaring test: {tmp_path}/new already exists; choose another --out\n')
    assert _ending(lambda: new_output(Path('/proc/forbidden/bag')), capsys) == (
        2, 'soaring test: cannot use --out /proc/forbidden/bag: No such file or directory\n')


def as_another_user(argv: list[str]) -> list[str]:
    """``argv`` run as nobody when this is root (whom no permission bit stops), else as is."""
    if os.geteuid() != 0:
        return argv
    return ['setpriv', '--reuid=nobody', '--regid=nogroup', '--clear-groups', *argv]


@pytest.fixture
def open_tree() -> Iterator[Path]:
    """A folder every user can reach (pytest's own are its owner's alone)."""
    with tempfile.TemporaryDirectory(prefix='soaring-outputs-') as name:
        Path(name).chmod(0o755)
        yield Path(name)


def test_a_folder_without_write_permission_is_refused(open_tree: Path) -> None:
    """As another user: a read-only folder, and one below it, are refused; a folder open to
    all is taken (the same user, the same tree: the refusal is the permission's)."""
    (open_tree / 'read-only').mkdir()
    (open_tree / 'read-only').chmod(0o555)
    (open_tree / 'open').mkdir()
    (open_tree / 'open').chmod(0o777)
    code = ('import sys; from pathlib import Path; '
            'from soaring_common.command_errors import run_command; '
            'from soaring_common.outputs import output_dir; '
            'sys.exit(run_command("soaring test", lambda: output_dir(Path(sys.argv[1])) and 0))')

    def run(out: Path) -> tuple[int, str]:
        result = subprocess.run(as_another_user([sys.executable, '-c', code, str(out)]),
                                capture_output=True, text=True, timeout=60)
        return result.returncode, result.stderr

    probe = subprocess.run(as_another_user([sys.executable, '-c', 'import soaring_common.cli']),
                           capture_output=True, text=True, timeout=60)
    if probe.returncode != 0:  # e.g. a clone in a folder of mode 700 (mktemp -d)
        pytest.skip('the other user cannot import this checkout: '
                    + (probe.stderr.strip().splitlines() or ['?'])[-1])

    for out in (open_tree / 'read-only', open_tree / 'read-only' / 'sub'):
        assert run(out) == (2, f'soaring test: cannot use --out {out}: Permission denied\n')
    assert run(open_tree / 'open' / 'sub') == (0, '')
    assert (open_tree / 'open' / 'sub').is_dir()

"""``source scripts/_env.sh`` changes what a shell needs to run the project (PATH, the venv and
ROS variables) and nothing else of the caller's shell: its options, its other variables and
functions are as they were, and a failing command after it does not end the shell."""

from __future__ import annotations

import subprocess

from conftest import ROOT

EXPORTED = {'PATH', 'VIRTUAL_ENV', 'AMENT_PREFIX_PATH', 'ROS_AUTOMATIC_DISCOVERY_RANGE',
            'MPLBACKEND'}
"""What sourcing may set (docs/commands.md)."""
SHELL = """\
set -o > "$1/options.before"; shopt > "$1/shopt.before"
declare -F > "$1/functions.before"; compgen -v | sort > "$1/variables.before"
source scripts/_env.sh
set -o > "$1/options.after"; shopt > "$1/shopt.after"
declare -F > "$1/functions.after"; compgen -v | sort > "$1/variables.after"
false
echo "survived false"
echo "$UNSET_BY_ANYONE survived an unset variable"
"""


def test_sourcing_leaves_an_interactive_shell_as_it_was(tmp_path) -> None:
    """An interactive bash (-i: the user's terminal) sources the script as the README says,
    then runs ``false`` and reads an unset variable: the shell lives on."""
    result = subprocess.run(['bash', '--norc', '--noprofile', '-i', '-s', str(tmp_path)],
                            input=SHELL, capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert 'survived false' in result.stdout, result.stderr
    assert 'survived an unset variable' in result.stdout, result.stderr
    for what in ('options', 'shopt', 'functions'):
        before = (tmp_path / f'{what}.before').read_text()
        assert (tmp_path / f'{what}.after').read_text() == before, what
    before = set((tmp_path / 'variables.before').read_text().split())
    after = set((tmp_path / 'variables.after').read_text().split())
    # BASH_REMATCH and the like are the shell's own, set by any command that runs
    new = after - before - EXPORTED - {'BASH_REMATCH', '_'}
    assert not new, f'sourcing left shell variables behind: {sorted(new)}'


def test_a_failed_build_fails_the_source_and_spares_the_shell(tmp_path) -> None:
    """A tree with no venv and no usable Python (PYTHON=false): sourcing prints the reason and
    returns non-zero, the interactive shell lives on with its options and PATH unchanged."""
    (tmp_path / 'scripts').mkdir()
    (tmp_path / 'scripts' / '_env.sh').write_text((ROOT / 'scripts' / '_env.sh').read_text())
    shell = ('set -o > options.before; before="$PATH"\n'
             'PYTHON=false source scripts/_env.sh; echo "source returned $?"\n'
             'set -o > options.after; [ "$PATH" = "$before" ] && echo "PATH unchanged"\n')
    result = subprocess.run(['bash', '--norc', '--noprofile', '-i', '-s'], input=shell,
                            capture_output=True, text=True, cwd=tmp_path, timeout=60)
    assert 'source returned 1' in result.stdout, result.stderr
    assert 'PATH unchanged' in result.stdout
    assert 'error: Python 3.11 is required' in result.stderr
    assert (tmp_path / 'options.after').read_text() == (tmp_path / 'options.before').read_text()

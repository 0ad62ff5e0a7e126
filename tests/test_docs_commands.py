"""Every command line in README.md and docs/*.md parses with its verb's own parser, and every
timing the docs give carries the date and the machine it was measured on.

Which text is a command line (the rule this test applies): a line of a fenced code block, or an
inline code span, that starts with ``soaring VERB`` or ``./scripts/VERB`` (``$ `` prompts,
``VAR=value`` prefixes, trailing comments, pipes and redirections dropped, a line ending in a
backslash joined to the next) and gives at least one argument. ``...`` and ``[``/``]`` are
dropped. A code block's line must parse as it stands; an inline span names options in prose, so
a missing positional argument, an option's value left out at its end, or an upper-case
placeholder (``BAG``, ``READING``) is allowed there. The verb's module parses: its parser's
``parse_known_args`` is stopped at the first parse that succeeds (the verb does nothing else).
"""

from __future__ import annotations

import re
import shlex
import sys
from pathlib import Path

import pytest

from soaring_common.cli import OneLineParser
from soaring_sim.command import VERBS
from soaring_sim.command import main as soaring_main

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / 'README.md', *sorted((ROOT / 'docs').glob('*.md'))]
FENCE = re.compile(r'^```.*?\n(.*?)^```', re.S | re.M)
TICKS = re.compile(r'`([^`\n]+)`')
START = re.compile(r'^(?:\$ )?(?:[A-Z_]+=\S+ )*(?:\./scripts/|soaring )')
PLACEHOLDER = re.compile(r'^[A-Z][A-Z_]*(?:=[A-Z_]+)?$')
"""BAG, DIR, READING, KEY=VALUE: a value a reader fills in."""
TOLERATED = ('the following arguments are required', 'expected one argument',
             'expected at least one argument')


class Parsed(Exception):
    """Raised by the spy once a parser has taken a command line."""


def command_lines(page: Path) -> list[tuple[str, bool]]:
    """(command line, from a code block) of ``page``, by the module docstring's rule."""
    text = page.read_text()
    found = []
    for block in FENCE.findall(text):
        joined = re.sub(r'\\\n\s*', ' ', block)
        found += [(line.strip(), True) for line in joined.splitlines()]
    found += [(span.replace('\\|', '|').strip(), False)
              for span in TICKS.findall(FENCE.sub('', text))]
    return [(line, fenced) for line, fenced in found if START.match(line)]


def argv_of(line: str) -> list[str] | None:
    """The ``soaring`` argv of a command line (None: no verb with arguments, a script that is
    no verb, or a verb's output line such as ``soaring fig2: flying ...``)."""
    line = line.removeprefix('$ ').split(' | ')[0].replace('[', ' ').replace(']', ' ')
    tokens = [t for t in shlex.split(line, comments=True)
              if t != '...' and not re.match(r'^\d*>', t)]
    while tokens and re.match(r'^[A-Z_]+=', tokens[0]):
        tokens.pop(0)
    if not tokens:
        return None
    head = tokens.pop(0)
    if head.startswith('./scripts/'):
        verb = head.removeprefix('./scripts/')
    elif head == 'soaring' and tokens:
        verb = tokens.pop(0)
    else:
        return None
    if verb not in VERBS or not tokens or '|' in tokens[0]:
        return None
    return [verb, *tokens]


def _refusal(argv: list[str], capsys, monkeypatch) -> str:
    """'' when ``argv`` parses, else the parser's one-line refusal."""
    original = OneLineParser.parse_known_args

    def spy(self, args=None, namespace=None):
        namespace, extras = original(self, args, namespace)
        if extras:
            self.error(f'unrecognized arguments: {" ".join(extras)}')
        raise Parsed(namespace)

    monkeypatch.setattr(OneLineParser, 'parse_known_args', spy)
    monkeypatch.setattr(sys, 'argv', list(sys.argv))  # the dispatcher renames the program
    capsys.readouterr()
    try:
        soaring_main(argv)
    except Parsed:
        return ''
    except SystemExit as ended:  # --help prints and exits 0; a refusal exits 2
        return '' if ended.code == 0 else capsys.readouterr().err.strip() or f'exit {ended.code}'
    return 'returned without parsing'


def _allowed(refusal: str, argv: list[str], fenced: bool) -> bool:
    if not refusal:
        return True
    if fenced:
        return False
    return (any(reason in refusal for reason in TOLERATED)
            or any(PLACEHOLDER.match(token) for token in argv[1:]))


@pytest.mark.parametrize('page', PAGES, ids=[p.relative_to(ROOT).as_posix() for p in PAGES])
def test_every_command_line_parses_with_its_verbs_parser(page: Path, capsys,
                                                         monkeypatch) -> None:
    refused = []
    for line, fenced in command_lines(page):
        argv = argv_of(line)
        if argv is None:
            continue
        refusal = _refusal(argv, capsys, monkeypatch)
        if not _allowed(refusal, argv, fenced):
            refused.append(f'{line!r}: {refusal}')
    assert not refused, '\n'.join(refused)


def test_the_rule_takes_command_lines_and_leaves_the_rest(capsys, monkeypatch) -> None:
    """The rule on lines whose answer is known (a check of the checker)."""
    assert argv_of('$ PYTHONUNBUFFERED=1 ./scripts/fig2 --species WAN 2>&1 >/dev/null | cat') \
        == ['fig2', '--species', 'WAN']
    assert argv_of('soaring fig2: flying (in-process loop): 10 climbs ...') is None
    assert argv_of('soaring bag info|play|recover|esc-loop') is None
    assert argv_of('./scripts/test -k bag') is None and argv_of('soaring demo') is None
    assert _refusal(['fig2', '--phi-deg', '10', '20'], capsys, monkeypatch) == ''
    assert 'unrecognized arguments: --no-such' in _refusal(['fig2', '--no-such'], capsys,
                                                           monkeypatch)
    assert 'invalid choice' in _refusal(['bag', 'nope', 'x'], capsys, monkeypatch)


TIMING = re.compile(r'(?:about|~) ?\d+(?:\.\d+)?(?:-\d+(?:\.\d+)?)? ?'
                    r'(?:s|min|minutes|hours?)\b(?! left)')
"""A wall time as the docs write one: 'about 6 s', 'about 2 minutes', '~8 s', 'about 40-45 s'
(not a progress line's 'about 45 s left')."""
DATE = re.compile(r'\b20\d\d-\d\d-\d\d\b')
MACHINE = re.compile(r'2-core|2 cores')
NOT_WALL_TIMES = {('fig2g.md', 'may reach about 2 s')}
"""Matches that are no wall time (a climb's final time), by page and the words around them."""


def _blocks(page: Path) -> list[str]:
    """A page's paragraphs, one block each: a code block's or a table's lines one by one (each
    stands alone), a prose paragraph whole."""
    blocks = []
    for chunk in re.split(r'\n\s*\n', page.read_text()):
        lines = chunk.splitlines()
        alone = chunk.lstrip().startswith(('```', '|')) or any(
            line.startswith('```') for line in lines)
        blocks += lines if alone else [' '.join(lines)]
    return blocks


def undated_timings(page: Path) -> list[str]:
    """Each wall time of ``page`` whose block carries no date (YYYY-MM-DD) and no machine
    ('2-core', '2 cores'); docs/speed.md states its machine once above its table, whose rows
    carry their dates."""
    machine_stated = page.name == 'speed.md'
    missing = []
    for block in _blocks(page):
        for match in TIMING.finditer(block):
            context = block[max(0, match.start() - 20):match.end()]
            if any(page.name == name and words in context for name, words in NOT_WALL_TIMES):
                continue
            if not DATE.search(block) or not (machine_stated or MACHINE.search(block)):
                missing.append(f'{match.group(0)!r} in {block[:90]!r}')
    return missing


@pytest.mark.parametrize('page', PAGES, ids=[p.relative_to(ROOT).as_posix() for p in PAGES])
def test_every_timing_carries_its_date_and_machine(page: Path) -> None:
    missing = undated_timings(page)
    assert not missing, f'{page.relative_to(ROOT)}: ' + '; '.join(missing)

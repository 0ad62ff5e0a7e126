"""The README is a front door (at most 400 lines) and every repository path that it and the
pages of docs/ name exists.

Which text names a path (the rule this test applies):

- a Markdown link ``[text](target)`` whose target is not a URL: the target, relative to the page
  that holds it, must exist; a ``#anchor`` must be a heading of the page it points to (GitHub's
  slugs: lower case, punctuation dropped, spaces as hyphens);
- a word (split on white space, a leading ``./`` and trailing ``,;:)`` dropped) inside backticks
  or a fenced code block that starts with ``src/``, ``scripts/``, ``configs/``, ``tests/``,
  ``docs/`` or ``.ci/``: a path from the repository root;
- such a word that starts with a package's name and a slash (``soaring_sim/bags/run_bag.py``,
  ``soaring_common/``): a path inside that package's source tree, ``src/<pkg>/``; a last part
  without ``.py`` that names no file may name a module (``wind_sensor/faults.FaultySensor`` ->
  ``faults.py``, ``soaring_sim/core/vehicle`` -> ``vehicle.py``).

Words holding a placeholder (``...``, ``<``, ``*``, ``{``, ``$``) are not paths; dotted module
names (``soaring_sim.core.climb``) and paths relative to a directory named nearby
(``core/climb.py``, ``model.py``) are not checked.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from soaring_sim.command import VERBS

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / 'README.md'
PAGES = [README, *sorted((ROOT / 'docs').glob('*.md'))]
MAX_README_LINES = 400
ROOT_PREFIXES = ('src/', 'scripts/', 'configs/', 'tests/', 'docs/', '.ci/')
PACKAGES = ('soaring_sim', 'soaring_common', 'esc_controller', 'wind_sensor', 'soaring_guidance',
            'bio_compare')
PLACEHOLDERS = ('...', '<', '*', '{', '$')

FENCE = re.compile(r'^```.*?\n(.*?)^```', re.S | re.M)
TICKS = re.compile(r'`([^`\n]+)`')
LINK = re.compile(r'\]\(([^)\s]+)\)')


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading."""
    text = heading.strip().lower().replace('`', '')
    text = re.sub(r'[^\w\- ]', '', text)
    return text.replace(' ', '-')


def _anchors(page: Path) -> set[str]:
    text = FENCE.sub('', page.read_text())
    return {_slug(m.group(1)) for m in re.finditer(r'^#+ (.+)$', text, re.M)}


def _words(text: str) -> list[str]:
    spans = [m.group(1) for m in FENCE.finditer(text)]
    spans += [m.group(1) for m in TICKS.finditer(FENCE.sub('', text))]
    words = []
    for span in spans:
        for word in span.split():
            word = word.removeprefix('./').rstrip(',;:)')
            if word and not any(p in word for p in PLACEHOLDERS):
                words.append(word)
    return words


def _exists(word: str) -> bool | None:
    """Whether the path ``word`` names exists; None when ``word`` names no path."""
    if word.startswith(ROOT_PREFIXES):
        return (ROOT / word).exists()
    package = word.split('/', 1)[0]
    if package not in PACKAGES or '/' not in word:
        return None
    path = ROOT / 'src' / package / word
    if path.exists():
        return True
    parent, _, last = word.rpartition('/')
    module = last.split('.', 1)[0]
    return (ROOT / 'src' / package / parent / f'{module}.py').exists()


def _missing_paths(page: Path) -> list[str]:
    return sorted({w for w in _words(page.read_text()) if _exists(w) is False})


GENERATED_REPORT = 'report/report.md'
"""The report the README's "What we found" links into: not in a clone until it is written."""


def _broken_links(page: Path) -> list[str]:
    broken = []
    for target in LINK.findall(FENCE.sub('', page.read_text())):
        if re.match(r'[a-z]+:', target):
            continue
        path, _, anchor = target.partition('#')
        linked = (page.parent / path).resolve() if path else page
        if page == README and path == GENERATED_REPORT:
            continue  # written by ./scripts/report; its anchors: tests/soaring_sim/report
        if not linked.exists():
            broken.append(target)
        elif anchor and linked.suffix == '.md' and anchor not in _anchors(linked):
            broken.append(target)
    return broken


def test_the_readme_is_a_front_door() -> None:
    lines = README.read_text().splitlines()
    assert len(lines) <= MAX_README_LINES, f'README.md has {len(lines)} lines'
    assert lines[2:6] == [
        '```bash',
        './scripts/demo     # fly one windward climb of the wandering albatross through the '
        'ROS 2 graph, record, summarise',
        './scripts/test     # run the whole test suite (unit and multi-process)',
        '```']


@pytest.mark.parametrize('page', PAGES, ids=[p.relative_to(ROOT).as_posix() for p in PAGES])
def test_every_path_a_page_names_exists(page: Path) -> None:
    missing = _missing_paths(page)
    assert not missing, f'{page.relative_to(ROOT)} names paths that do not exist: {missing}'


@pytest.mark.parametrize('page', PAGES, ids=[p.relative_to(ROOT).as_posix() for p in PAGES])
def test_every_link_of_a_page_resolves(page: Path) -> None:
    broken = _broken_links(page)
    assert not broken, f'{page.relative_to(ROOT)} links to what does not exist: {broken}'


def test_the_readme_links_every_docs_page_and_every_verb() -> None:
    readme = README.read_text()
    for page in PAGES[1:]:
        assert f'](docs/{page.name})' in readme, page.name
    # the verbs of `soaring --help`, typed here from src/soaring_sim/soaring_sim/command.py
    verbs = ('demo soar least_wind cycle_esc report fig2 fig2g seeking calibrate robustness '
             'sweep compare compare_vehicles bag run_table bench_graph bench_realtime '
             'bench_sweep bench_optimal').split()
    assert sorted(verbs) == sorted(VERBS), 'a verb was added or removed: give it a README row'
    for verb in verbs:
        row = next((line for line in readme.splitlines()
                    if line.startswith(f'| `soaring {verb}` |')), None)
        assert row is not None and '](docs/' in row, verb


def test_the_rule_finds_paths_and_misses_the_rest() -> None:
    """The rule on words whose answer is known (a check of the checker)."""
    assert _exists('soaring_sim/bags/run_bag.py') is True
    assert _exists('wind_sensor/faults.FaultySensor') is True
    assert _exists('scripts/demo') is True
    assert _exists('soaring_sim/bags/no_such_module.py') is False
    assert _exists('tests/no_such_test.py') is False
    assert _exists('runs/fig2') is None and _exists('soaring_sim.core.climb') is None
    assert _words('`./scripts/fig2 --out runs/x`, `<bag>_0.mcap`') == ['scripts/fig2', '--out',
                                                                        'runs/x']
    assert _slug('Reproducing Fig. 2 (windward climbs of WAN, BBA, GHA)') == (
        'reproducing-fig-2-windward-climbs-of-wan-bba-gha')

"""The report's verdicts follow its data (changed JSON, changed verdict), every number it prints
is its JSON's, its HTML links only what exists, and the README's "What we found" agrees with
it. The data are a quick report's own (tests/fixtures/report, README there)."""

from __future__ import annotations

import copy
import json
import re
from html.parser import HTMLParser
from pathlib import Path

import pytest

from conftest import FIXTURES, ROOT
from soaring_sim.report.claims import findings
from soaring_sim.report.render import anchor, markdown, page
from soaring_sim.report.verdicts import (
    NOT_BY_MECHANISM,
    NOT_REPRODUCED,
    REPRODUCED,
    VERDICTS,
    at,
)

DATA = FIXTURES / 'report'
STUDIES = ('fig2', 'fig2g', 'seeking', 'bench_sweep', 'bench_optimal', 'least_wind',
           'cycle_esc')


@pytest.fixture()
def results() -> dict:
    return {name: json.loads((DATA / f'{name}.json').read_text()) for name in STUDIES}


def by_key(results: dict) -> dict:
    return {f.key: f for f in findings(results)}


def meta(found: list, figures: tuple[str, ...] = ()) -> dict:
    return {'version': 'test', 'quick': True, 'written': 'now', 'command': 'soaring report',
            'readings_md': '| a | b |', 'commands': {s: f'soaring {s}' for s in STUDIES},
            'runs': [{'study': s, 'command': f'soaring {s}', 'version': 'test', 'wall_s': 1.0,
                      'reused': False, 'reduced': 'none'} for s in STUDIES]}


def test_every_claim_has_one_of_the_four_verdicts_or_a_finding_s(results) -> None:
    found = findings(results)
    paper = [f for f in found if not f.beyond_paper]
    assert {f.verdict for f in paper} <= set(VERDICTS)
    # the three hypotheses, the remarks' sections, Fig. 2's four, Fig. 2g's four, the tables
    keys = [f.key for f in found]
    for key in ('hp-physics', 'hp-biology', 'hp-computing', 'rm-seeking', 'rm-gpops',
                'fig2-energy', 'fig2-tf', 'fig2-trend', 'fig2-limits', 'fig2g-1', 'fig2g-4',
                'table2', 'table3', 'table4', 'cycles', 'cycle-esc'):
        assert key in keys, key


def test_shifting_fig2_s_energies_30_percent_flips_its_verdict(results) -> None:
    assert by_key(results)['fig2-energy'].verdict == NOT_BY_MECHANISM
    shifted = copy.deepcopy(results)
    for row in shifted['fig2']['rows']:
        row['delta_E_J'] *= 1.3
    assert by_key(shifted)['fig2-energy'].verdict == NOT_REPRODUCED


def test_a_feedback_share_above_the_floor_makes_it_the_mechanism(results) -> None:
    raised = copy.deepcopy(results)
    for row in raised['fig2']['rows']:
        row['feedback_share'] = 0.6  # the floor is 0.25
    assert by_key(raised)['fig2-energy'].verdict == REPRODUCED
    assert by_key(raised)['fig2-tf'].verdict == REPRODUCED


def test_a_tuning_that_seeks_at_every_phase_flips_remark_2(results) -> None:
    assert by_key(results)['rm-seeking'].verdict == NOT_REPRODUCED
    seeking = copy.deepcopy(results)
    seeking['seeking']['answers']['edot']['seeking'] = 3
    assert by_key(seeking)['rm-seeking'].verdict == REPRODUCED


def test_every_number_printed_is_its_json_s(results) -> None:
    found = findings(results)
    text = markdown(found, meta(found))
    count = 0
    for f in found:
        for n in (*f.numbers, *f.ablation):
            assert at(results[n.study], n.path) == n.value, (f.key, n.label, n.path)
            assert n.text() in text, (f.key, n.label)
            count += 1
    assert count > 40


class Links(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.ids, self.hrefs, self.images = set(), [], []

    def handle_starttag(self, tag: str, attrs: list) -> None:
        a = dict(attrs)
        if 'id' in a:
            self.ids.add(a['id'])
        if tag == 'a' and 'href' in a:
            self.hrefs.append(a['href'])
        if tag == 'img':
            self.images.append(a['src'])


def test_the_html_opens_with_the_verdict_table_and_links_only_what_exists(results, tmp_path
                                                                          ) -> None:
    import dataclasses

    found = findings(results)
    # the figures a report keeps are those its runs drew: here, one made for the test
    (tmp_path / 'fig2').mkdir()
    (tmp_path / 'fig2' / 'fig2.png').write_bytes(b'\x89PNG\r\n\x1a\n')
    found = [dataclasses.replace(f, figures=tuple(x for x in f.figures
                                                  if (tmp_path / x).is_file())) for f in found]
    html = page(found, meta(found))
    parser = Links()
    parser.feed(html)
    assert html.index('Every claim and its verdict') < html.index('<h3')
    for href in parser.hrefs:
        assert href.startswith('#') and href[1:] in parser.ids, href
    assert parser.images == ['fig2/fig2.png']
    for src in parser.images:
        assert (tmp_path / src).is_file()
    assert len(parser.hrefs) == len(found)


def test_the_readme_s_what_we_found_agrees_with_the_report(results) -> None:
    readme = (ROOT / 'README.md').read_text()
    section = readme.split('## What we found', 1)[1].split('\n## ', 1)[0]
    lines = [line for line in section.splitlines() if line.startswith('- ')]
    assert 5 <= len(lines) <= 6
    found = by_key(results)
    for line in lines:
        link = re.search(r'\(report/report\.md#claim-([\w-]+)\)', line)
        assert link, line
        finding = found[link[1]]
        assert f'*{finding.verdict}*' in line, (line, finding.verdict)
        assert anchor(finding) == f'claim-{link[1]}'
        # every number the line gives is one its section prints
        section_text = '\n'.join(markdown([finding], meta([finding])).split('### ')[1:])
        claim_text = line.split('([report]')[0]
        for token in re.findall(r'-?\d[\d,]*(?:\.\d+)?(?:e-?\d+)?', claim_text):
            if token in ('2', '5') or re.fullmatch(r'\d{1,2}', token) and int(token) < 10:
                continue  # "Fig. 2", "Remark 2", "5%": names, not numbers
            assert token in section_text or token in finding.paper, (link[1], token)


def test_the_fixture_data_are_a_report_s(results) -> None:
    """The fixture holds every study the report reads, as the report kept it."""
    for name in STUDIES:
        assert results[name], name
    assert Path(DATA / 'README.md').is_file()

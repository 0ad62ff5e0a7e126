"""The report as Markdown and as HTML: the same sections, the figures beside them (copied into
the report folder, linked by relative path)."""

from __future__ import annotations

import html
from collections.abc import Sequence
from typing import Any

from soaring_sim.report.verdicts import Finding

TITLE = 'Reproduction report: extremum-seeking control of dynamic soaring'


def anchor(finding: Finding) -> str:
    return f'claim-{finding.key}'


def markdown(findings: Sequence[Finding], meta: dict[str, Any]) -> str:
    """The report in Markdown."""
    lines = [f'# {TITLE}', '',
             f'Code version `{meta["version"]}`, written {meta["written"]}, '
             f'{"quick" if meta["quick"] else "full"} report (`{meta["command"]}`).', '',
             '## Every claim and its verdict', '',
             '| claim | place in the paper | verdict |', '| --- | --- | --- |']
    for f in findings:
        lines.append(f'| [{f.title}](#{anchor(f)}) | {f.place} | **{f.verdict}** |')
    lines += ['', 'Verdicts are computed from the runs below by rules whose thresholds are '
              'declared once (`soaring_sim/report/verdicts.py`).', '']
    paper = [f for f in findings if not f.beyond_paper]
    beyond = [f for f in findings if f.beyond_paper]
    lines += ['## The paper\'s claims', '']
    for f in paper:
        lines += _section_md(f, meta)
    if beyond:
        lines += ['## Beyond the paper (the project\'s findings, not the paper\'s)', '']
        for f in beyond:
            lines += _section_md(f, meta)
    lines += ['## Deviations and readings', '', meta['readings_md'], '',
              '## The runs', '', '| study | command | code version | wall s | reused |',
              '| --- | --- | --- | --- | --- |']
    for r in meta['runs']:
        lines.append(f'| {r["study"]} | `{r["command"]}` | `{r["version"]}` | '
                     f'{r["wall_s"]:.0f} | {"yes" if r["reused"] else "no"} |')
    if meta['quick']:
        lines += ['', 'Reductions of `--quick`:', '']
        lines += [f'- {r["study"]}: {r["reduced"]}' for r in meta['runs']]
    return '\n'.join(lines) + '\n'


def _section_md(f: Finding, meta: dict[str, Any]) -> list[str]:
    out = [f'<a id="{anchor(f)}"></a>', f'### {f.title}', '',
           f'*{f.place}.* {f.claim}', '', f'- **The paper:** {f.paper}']
    out.append('- **The project:** ' + '; '.join(f'{n.label} {n.text()}' for n in f.numbers))
    if f.ablation:
        out.append('- **Ablation:** ' + '; '.join(f'{n.label} {n.text()}' for n in f.ablation))
    out.append(f'- **Verdict: {f.verdict}.** {f.why}')
    for note in f.notes:
        out.append(f'- {note}')
    if f.study:
        out.append(f'- **Regenerate:** `{meta["commands"][f.study]}`')
    out.append('')
    for fig in f.figures:
        out += [f'![{f.title}]({fig})', '']
    return out


def page(findings: Sequence[Finding], meta: dict[str, Any]) -> str:
    """The report as one HTML page (no script, no external resource)."""
    e = html.escape
    body = [f'<h1>{e(TITLE)}</h1>',
            f'<p>Code version <code>{e(meta["version"])}</code>, written {e(meta["written"])}, '
            f'{"quick" if meta["quick"] else "full"} report (<code>{e(meta["command"])}</code>).'
            '</p>', '<h2 id="verdicts">Every claim and its verdict</h2>',
            '<table><tr><th>claim</th><th>place in the paper</th><th>verdict</th></tr>']
    for f in findings:
        body.append(f'<tr><td><a href="#{anchor(f)}">{e(f.title)}</a></td><td>{e(f.place)}'
                    f'</td><td><b>{e(f.verdict)}</b></td></tr>')
    body.append('</table>')
    for heading, group in (('The paper\'s claims', [f for f in findings if not f.beyond_paper]),
                           ('Beyond the paper (the project\'s findings, not the paper\'s)',
                            [f for f in findings if f.beyond_paper])):
        if not group:
            continue
        body.append(f'<h2>{e(heading)}</h2>')
        for f in group:
            body += [f'<h3 id="{anchor(f)}">{e(f.title)}</h3>',
                     f'<p><i>{e(f.place)}.</i> {e(f.claim)}</p><ul>',
                     f'<li><b>The paper:</b> {e(f.paper)}</li>',
                     '<li><b>The project:</b> ' + e('; '.join(f'{n.label} {n.text()}'
                                                           for n in f.numbers)) + '</li>']
            if f.ablation:
                body.append('<li><b>Ablation:</b> ' + e('; '.join(
                    f'{n.label} {n.text()}' for n in f.ablation)) + '</li>')
            body.append(f'<li><b>Verdict: {e(f.verdict)}.</b> {e(f.why)}</li>')
            body += [f'<li>{e(note)}</li>' for note in f.notes]
            if f.study:
                body.append(f'<li><b>Regenerate:</b> <code>{e(meta["commands"][f.study])}'
                            '</code></li>')
            body.append('</ul>')
            body += [f'<p><img src="{e(fig)}" alt="{e(f.title)}" style="max-width:100%"></p>'
                     for fig in f.figures]
    body += ['<h2>Deviations and readings</h2>', f'<pre>{e(meta["readings_md"])}</pre>',
             '<h2>The runs</h2>', '<table><tr><th>study</th><th>command</th><th>code version'
             '</th><th>wall s</th><th>reused</th></tr>']
    for r in meta['runs']:
        body.append(f'<tr><td>{e(r["study"])}</td><td><code>{e(r["command"])}</code></td>'
                    f'<td><code>{e(r["version"])}</code></td><td>{r["wall_s"]:.0f}</td>'
                    f'<td>{"yes" if r["reused"] else "no"}</td></tr>')
    body.append('</table>')
    if meta['quick']:
        body.append('<p>Reductions of <code>--quick</code>:</p><ul>' + ''.join(
            f'<li>{e(r["study"])}: {e(r["reduced"])}</li>' for r in meta['runs']) + '</ul>')
    style = ('body{font-family:sans-serif;max-width:60em;margin:auto;padding:1em}'
             'table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 6px}')
    return ('<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f'<title>{e(TITLE)}</title><style>{style}</style></head><body>\n'
            + '\n'.join(body) + '\n</body></html>\n')

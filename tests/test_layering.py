"""Which package may import which, and no import cycle between the project's modules.

Every import statement of every module under src/ counts, at any depth (function-level lazy
imports and ``if TYPE_CHECKING:`` blocks included), parsed with ``ast``; an import of
``a.b.c`` counts as importing the project module it names (or its nearest project package).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / 'src'

FORBIDDEN: dict[str, tuple[str, ...]] = {
    'soaring_sim.core': ('soaring_sim.nodes', 'soaring_sim.graph', 'soaring_sim.jsbsim',
                         'soaring_sim.bags', 'soaring_sim.sweep', 'soaring_sim.studies',
                         'soaring_sim.vehicles', 'rclpy'),
    'esc_controller': ('wind_sensor', 'soaring_guidance'),
    'wind_sensor': ('esc_controller', 'soaring_guidance'),
    'soaring_guidance': ('esc_controller', 'wind_sensor', 'soaring_sim'),
    'bio_compare': ('rclpy', 'soaring_sim.nodes', 'soaring_sim.graph'),
}
"""Layer -> what it must never reach, directly or through other project modules (typed here
from the rules of the design, not read from the code)."""


def _modules() -> dict[str, Path]:
    """Every project module by dotted name (src/<package>/<package>/...)."""
    found = {}
    for init in SRC.glob('*/*/__init__.py'):
        top = init.parent
        for path in top.rglob('*.py'):
            parts = list(path.relative_to(top.parent).with_suffix('').parts)
            if parts[-1] == '__init__':
                parts.pop()
            found['.'.join(parts)] = path
    return found


MODULES = _modules()


def _imported(name: str, path: Path) -> set[str]:
    """Dotted names ``name`` imports anywhere in its file (relative imports resolved)."""
    package = name if path.name == '__init__.py' else name.rpartition('.')[0]
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:
                anchor = package.split('.')[:len(package.split('.')) - node.level + 1]
                base = '.'.join([*anchor, base] if base else anchor)
            names.add(base)
            names.update(f'{base}.{alias.name}' for alias in node.names)  # from pkg import mod
    return names


def _resolve(dotted: str) -> str | None:
    """The project module ``dotted`` names, or its nearest enclosing one; None outside."""
    parts = dotted.split('.')
    while parts:
        if '.'.join(parts) in MODULES:
            return '.'.join(parts)
        parts.pop()
    return None


def _graph() -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    """(project edges, raw imported names) per module."""
    edges, raw = {}, {}
    for name, path in MODULES.items():
        imported = _imported(name, path)
        raw[name] = imported
        edges[name] = {m for m in map(_resolve, imported) if m is not None and m != name}
    return edges, raw


EDGES, RAW = _graph()


def _within(name: str, prefix: str) -> bool:
    return name == prefix or name.startswith(prefix + '.')


def _path_to(start: str, bad: str) -> list[str] | None:
    """A chain of imports from ``start`` to a module or name within ``bad``, or None."""
    seen, stack = {start}, [[start]]
    while stack:
        chain = stack.pop()
        here = chain[-1]
        if any(_within(n, bad) for n in RAW[here]) or _within(here, bad) and here != start:
            return chain + ([bad] if not _within(here, bad) else [])
        for nxt in sorted(EDGES[here] - seen):
            seen.add(nxt)
            stack.append([*chain, nxt])
    return None


def test_the_project_has_its_packages() -> None:
    for module in ('soaring_sim.core.climb', 'soaring_sim.nodes.dynamics_node',
                   'esc_controller.law', 'wind_sensor.faults', 'bio_compare'):
        assert module in MODULES


@pytest.mark.parametrize('layer', sorted(FORBIDDEN))
def test_a_layer_never_reaches_what_it_must_not(layer: str) -> None:
    broken = []
    for name in sorted(m for m in MODULES if _within(m, layer)):
        for bad in FORBIDDEN[layer]:
            chain = _path_to(name, bad)
            if chain is not None:
                broken.append(' -> '.join(chain))
    assert not broken, 'forbidden imports:\n' + '\n'.join(broken)


def _cycles() -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(EDGES[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(EDGES):
        if v not in index:
            visit(v)
    return found


def test_no_import_cycle_between_the_projects_modules() -> None:
    cycles = _cycles()
    assert not cycles, 'import cycles:\n' + '\n'.join(' <-> '.join(c) for c in cycles)


def test_the_cycle_finder_finds_a_cycle_it_is_given() -> None:
    saved = dict(EDGES)
    try:
        EDGES.clear()
        EDGES.update({'a': {'b'}, 'b': {'c'}, 'c': {'a'}, 'd': {'a'}})
        assert _cycles() == [['a', 'b', 'c']]
    finally:
        EDGES.clear()
        EDGES.update(saved)

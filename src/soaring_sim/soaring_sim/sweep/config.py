"""Sweep configs (supplement Table 2): the grid axes, the fixed settings, the selection.

A sweep flies every combination of its axes (each given as min, max, step, so with
n = 1 + (max - min)/step values, as the paper defines its discretisation) for every species and
objective. Combination c of the grid is the C-order (last axis fastest) unravelling of c over the
axes; climb id = group index * combinations + c, where the groups are (species, objective) pairs,
species-major. A bad config is refused with a one-line ValueError naming the faulty entry.
"""

from __future__ import annotations

import copy
import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from soaring_common.settings import Setting, with_suggestions
from soaring_sim.core.batch import SAMPLE_ORDERS, SHARED_FIELDS, shared_settings
from soaring_sim.core.config import CLIMB_SETTINGS, OBJECTIVES, ClimbConfig, config_from_mapping
from soaring_sim.core.species import get_airframe

SAMPLE_FILTERS = ('all', 'upwind', 'airspeed_floor')
"""Which instants of a climb may be drawn (see soaring_sim.core.batch)."""
PAPER_NET_GAIN_CLIMBS = 10_691
"""Net-energy-gaining climbs the paper keeps over its whole dataset (both sweeps)."""
MAX_RESAMPLES = 999
"""Sample stamps put the resample index in the nanoseconds below a climb's microsecond."""
_WHOLE_TOL = 1e-9
_TOP_KEYS = {'name', 'species', 'objectives', 'axes', 'fixed', 'selection', 'samples',
             'chunk_size', 'paper'}
_REQUIRED = ('species', 'objectives', 'axes')
_AXIS_KEYS = ('min', 'max', 'step')
SELECTION_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='complete_only', kind=bool, default=True,
            doc="keep only complete climbs (ended 'climb_end', the top of the climb)"),
    Setting(name='n_max_below', kind=float, default=3.0, nullable=True,
            doc='keep climbs whose largest load factor is below this (null: any)'),
    Setting(name='VW_ref_below_mps', kind=float, default=None, nullable=True, unit='m/s',
            doc='keep climbs whose VW_ref is below this (null: any)'),
    Setting(name='sample_filter', kind=str, default='all', choices=SAMPLE_FILTERS,
            doc='which instants may be drawn as data points'),
)}
"""The selection: ``selection:`` of a sweep YAML (with ``airspeed_floor_mps``, a floor in m/s
per species for the 'airspeed_floor' filter)."""
SAMPLE_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='resamples', kind=int, default=10, low=1, high=MAX_RESAMPLES,
            doc='independent draws of one instant per kept climb'),
    Setting(name='seed', kind=int, default=0, low=0, doc='seed of the draws'),
    Setting(name='every_steps', kind=int, default=1, low=1,
            doc='candidate instants every this many steps'),
    Setting(name='order', kind=str, default=SAMPLE_ORDERS[0], choices=SAMPLE_ORDERS,
            doc="draw among all candidates then filter (the paper's), or filter then draw"),
)}
"""``samples:`` of a sweep YAML."""
CHUNK_SIZE = Setting(name='chunk_size', kind=int, default=4000, low=1,
                     doc='climbs flown per task (one batch)')
PAPER_SETTINGS: dict[str, Setting] = {s.name: s for s in (
    Setting(name='combinations', kind=int, default=None, nullable=True, low=0,
            doc='grid points per species-objective the paper states'),
    Setting(name='simulations', kind=int, default=None, nullable=True, low=0,
            doc='simulations the paper states'),
)}
"""``paper:`` of a sweep YAML: the totals the paper prints, compared with the grid's."""
_NUMBER = Setting(name='number', kind=float, default=0.0, doc='a finite number')
_NOT_FIXED = ('species', 'objective')
_FLOAT_FIELDS = tuple(name for name, s in CLIMB_SETTINGS.items() if s.kind is float)


@dataclass(frozen=True, kw_only=True)
class Axis:
    """One grid axis: ``n = 1 + (max - min)/step`` values ``min + i step``."""

    name: str
    min: float
    max: float
    step: float

    @property
    def n(self) -> int:
        return 1 + round((self.max - self.min) / self.step)

    def values(self) -> np.ndarray:
        return self.min + self.step * np.arange(self.n, dtype=np.float64)


@dataclass(frozen=True, kw_only=True)
class Selection:
    """Which climbs are kept: net energy gain, complete (ended at the top of the climb,
    'climb_end') when ``complete_only``, n_max below ``n_max_below`` (None: any), VW_ref below
    ``VW_ref_below_mps`` (None: any), and at least one data point: a sampled instant passing
    ``sample_filter`` (with ``airspeed_floor_mps`` per species for 'airspeed_floor')."""

    complete_only: bool = SELECTION_SETTINGS['complete_only'].field()
    n_max_below: float | None = SELECTION_SETTINGS['n_max_below'].field()
    VW_ref_below_mps: float | None = SELECTION_SETTINGS['VW_ref_below_mps'].field()
    sample_filter: str = SELECTION_SETTINGS['sample_filter'].field()
    airspeed_floor_mps: dict[str, float] = field(default_factory=dict)


@dataclass(frozen=True, kw_only=True)
class SweepConfig:
    """A whole sweep; see the module docstring for how climbs are numbered."""

    name: str
    species: tuple[str, ...]
    objectives: tuple[str, ...]
    axes: tuple[Axis, ...]
    fixed: dict[str, Any]
    selection: Selection
    resamples: int = SAMPLE_SETTINGS['resamples'].field()
    sample_seed: int = SAMPLE_SETTINGS['seed'].field()
    every_steps: int = SAMPLE_SETTINGS['every_steps'].field()
    sample_order: str = SAMPLE_SETTINGS['order'].field()
    chunk_size: int = CHUNK_SIZE.field()
    paper_combinations: int | None = PAPER_SETTINGS['combinations'].field()
    paper_simulations: int | None = PAPER_SETTINGS['simulations'].field()

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(axis.n for axis in self.axes)

    def combinations(self) -> int:
        """Grid points per species-objective."""
        return math.prod(self.shape)

    def groups(self) -> list[tuple[str, str]]:
        """(species, objective) pairs in climb-id order."""
        return list(itertools.product(self.species, self.objectives))

    def simulations(self) -> int:
        return self.combinations() * len(self.groups())

    def base_config(self, group: int) -> ClimbConfig:
        """The ClimbConfig of a group with the fixed settings and the axes at their minimum."""
        species, objective = self.groups()[group]
        values = {axis.name: axis.min for axis in self.axes}
        return config_from_mapping(self.fixed | values | {'species': species,
                                                         'objective': objective})

    def axis_values(self, combos: np.ndarray) -> dict[str, np.ndarray]:
        """Each axis' value at the given combination indices."""
        index = np.unravel_index(np.asarray(combos, dtype=np.int64), self.shape)
        return {axis.name: axis.values()[i] for axis, i in zip(self.axes, index)}

    def setting_values(self, group: int, combos: np.ndarray,
                       names: tuple[str, ...]) -> dict[str, np.ndarray]:
        """Settings ``names`` of the given combinations: the axis value, or the fixed one."""
        axes = self.axis_values(combos)
        base = self.base_config(group)
        return {name: axes[name] if name in axes else
                np.full(len(combos), float(getattr(base, name))) for name in names}

    def climb_configs(self, group: int, start: int, stop: int) -> list[ClimbConfig]:
        """Configs of combinations start..stop-1 of one group (checked at load, so not again)."""
        return self.climb_configs_at(group, np.arange(start, stop))

    def climb_configs_at(self, group: int, combos: np.ndarray) -> list[ClimbConfig]:
        """Configs of the given combinations of one group, in their order."""
        base = self.base_config(group)
        columns = self.axis_values(combos)
        names = list(columns)
        rows = zip(*(columns[n].tolist() for n in names))
        configs = []
        for row in rows:
            # A copy with the axis values written in: dataclasses.replace re-runs __init__ per
            # climb, a third of a chunk's time on the compiled engine; the values are the same.
            config = copy.copy(base)
            config.__dict__.update(zip(names, row, strict=True))
            configs.append(config)
        return configs

    def floor_mps(self, species: str) -> float:
        """The species' airspeed floor (0 unless the filter is 'airspeed_floor')."""
        if self.selection.sample_filter != 'airspeed_floor':
            return 0.0
        return self.selection.airspeed_floor_mps[_canonical(species)]

    def as_dict(self) -> dict[str, Any]:
        """The config as plain data, in the YAML layout (loads back to an equal config)."""
        sel = self.selection
        out: dict[str, Any] = {
            'name': self.name, 'species': list(self.species),
            'objectives': list(self.objectives),
            'axes': {a.name: {'min': a.min, 'max': a.max, 'step': a.step} for a in self.axes},
            'fixed': dict(self.fixed),
            'selection': {'complete_only': sel.complete_only,
                          'n_max_below': sel.n_max_below,
                          'VW_ref_below_mps': sel.VW_ref_below_mps,
                          'sample_filter': sel.sample_filter,
                          'airspeed_floor_mps': dict(sel.airspeed_floor_mps)},
            'samples': {'resamples': self.resamples, 'seed': self.sample_seed,
                        'every_steps': self.every_steps, 'order': self.sample_order},
            'chunk_size': self.chunk_size,
        }
        paper = {'combinations': self.paper_combinations, 'simulations': self.paper_simulations}
        if any(v is not None for v in paper.values()):
            out['paper'] = {k: v for k, v in paper.items() if v is not None}
        return out


def load_sweep_config(path: Path) -> SweepConfig:
    """Read and check a sweep config YAML file (ValueError with one line on any fault)."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ValueError(f'no such config file: {path}') from None
    except OSError as exc:
        raise ValueError(f'cannot read {path}: {exc.strerror}') from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, 'problem_mark', None)
        where = f' (line {mark.line + 1})' if mark is not None else ''
        problem = getattr(exc, 'problem', None) or 'invalid YAML'
        raise ValueError(f'{path}: bad YAML{where}: {problem}') from None
    if not isinstance(data, dict):
        raise ValueError(f'{path}: a sweep config must be a YAML mapping')
    data.setdefault('name', path.stem)
    return sweep_config_from_mapping(data)


def sweep_config_from_mapping(data: Mapping[str, Any]) -> SweepConfig:
    """Build and check a SweepConfig from the YAML layout."""
    _known(data, _TOP_KEYS, 'config')
    for key in _REQUIRED:
        if key not in data:
            raise ValueError(f'config: missing {key!r}')
    species = _names(data['species'], 'species')
    for name in species:
        get_airframe(name)  # unknown species raises, naming the known ones
    objectives = _names(data['objectives'], 'objectives')
    for name in objectives:
        if name not in OBJECTIVES:
            raise ValueError(f'unknown objective {name!r} (known: {", ".join(OBJECTIVES)})')
    axes = _axes(data['axes'])
    fixed = _fixed(data.get('fixed') or {}, {a.name for a in axes})
    samples = _section(data, 'samples', SAMPLE_SETTINGS)
    paper = _section(data, 'paper', PAPER_SETTINGS)
    config = SweepConfig(
        name=str(data.get('name') or 'sweep'), species=species, objectives=objectives,
        axes=axes, fixed=fixed, selection=_selection(data.get('selection') or {}, species),
        resamples=samples['resamples'], sample_seed=samples['seed'],
        every_steps=samples['every_steps'], sample_order=samples['order'],
        chunk_size=CHUNK_SIZE.check(data.get('chunk_size', CHUNK_SIZE.default)),
        paper_combinations=paper['combinations'], paper_simulations=paper['simulations'],
    )
    _check_climbs(config)
    return config


def _known(data: Mapping[str, Any], allowed: set[str], where: str,
           hint: str | None = None) -> None:
    unknown = sorted(str(k) for k in set(data) - allowed)
    if unknown:
        named = with_suggestions(unknown, allowed, quote=True)
        raise ValueError(f'{where}: unknown key(s) {named} '
                         f'({hint or "known: " + ", ".join(sorted(allowed))})')


def _mapping(value: Any, where: str) -> dict[str, Any]:
    if not isinstance(value, dict):
        raise ValueError(f'{where} must be a mapping, got {value!r}')
    return value


def _names(value: Any, where: str) -> tuple[str, ...]:
    items = [value] if isinstance(value, str) else value
    if not isinstance(items, list) or not items or not all(isinstance(v, str) for v in items):
        raise ValueError(f'{where} must be a non-empty list of names, got {value!r}')
    if len(set(items)) != len(items):
        raise ValueError(f'{where} lists a name twice: {items!r}')
    return tuple(items)


def _section(data: Mapping[str, Any], key: str,
             settings: Mapping[str, Setting]) -> dict[str, Any]:
    """A section of the YAML: every declared setting, checked, with its default when absent."""
    section = _mapping(data.get(key) or {}, key)
    _known(section, set(settings), key)
    return {name: s.check(section.get(name, s.default), f'{key}.{name}')
            for name, s in settings.items()}


def _number(value: Any, where: str) -> float:
    return _NUMBER.check(value, where)


def _axes(value: Any) -> tuple[Axis, ...]:
    data = _mapping(value, 'axes')
    if not data:
        raise ValueError('axes: give at least one axis')
    axes = []
    for name, spec in data.items():
        where = f'axis {name}'
        if name not in _FLOAT_FIELDS:
            raise ValueError(f'{where}: not a numeric ClimbConfig setting')
        if name in SHARED_FIELDS:
            raise ValueError(f'{where}: every climb of a batch shares {name}; set it under fixed')
        spec = _mapping(spec, where)
        _known(spec, set(_AXIS_KEYS), where)
        for key in _AXIS_KEYS:
            if key not in spec:
                raise ValueError(f'{where}: missing {key!r}')
        low, high, step = (_number(spec[k], f'{where} {k}') for k in _AXIS_KEYS)
        if step <= 0.0:
            raise ValueError(f'{where}: step must be > 0, got {step:g}')
        if low > high:
            raise ValueError(f'{where} is empty: min {low:g} > max {high:g}')
        count = (high - low) / step
        if abs(count - round(count)) > _WHOLE_TOL * max(1.0, count):
            raise ValueError(f'{where}: (max - min)/step = {count:g} is not a whole number')
        axes.append(Axis(name=name, min=low, max=high, step=step))
    return tuple(axes)


def _fixed(value: Any, axis_names: set[str]) -> dict[str, Any]:
    data = dict(_mapping(value, 'fixed'))
    for name in data:
        if name in _NOT_FIXED:
            raise ValueError(f'fixed: {name} is set by the top-level species/objectives lists')
        if name in axis_names:
            raise ValueError(f'fixed: {name} is also an axis')
    known = set(CLIMB_SETTINGS)
    _known(data, known - set(_NOT_FIXED), 'fixed', 'any ClimbConfig setting')
    for name in _FLOAT_FIELDS:
        if name in data and isinstance(data[name], str):
            data[name] = _number(data[name], f'fixed {name}')
    return data  # the values are checked with the axes, in _check_climbs


def _selection(value: Any, species: tuple[str, ...]) -> Selection:
    data = dict(_mapping(value, 'selection'))
    floors_in = _mapping(data.pop('airspeed_floor_mps', None) or {},
                         'selection.airspeed_floor_mps')
    checked = _section({'selection': data}, 'selection', SELECTION_SETTINGS)
    sample_filter = checked['sample_filter']
    floors = {}
    for name, floor in floors_in.items():
        get_airframe(str(name))
        floors[_canonical(str(name))] = _number(floor, f'selection.airspeed_floor_mps.{name}')
    if sample_filter == 'airspeed_floor':
        missing = [s for s in species if _canonical(s) not in floors]
        if missing:
            raise ValueError(f'selection.airspeed_floor_mps: no floor for {", ".join(missing)}')
    return Selection(**checked, airspeed_floor_mps=floors)


def _canonical(species: str) -> str:
    return get_airframe(species).name


def _check_climbs(config: SweepConfig) -> None:
    """Every corner of the grid, for every group, is a valid climb the batch can fly."""
    for group, (species, objective) in enumerate(config.groups()):
        try:
            base = config.base_config(group)
            shared_settings([base])  # sensor faults are refused here
        except ValueError as exc:
            raise ValueError(f'{species} {objective}: {exc}') from None
        for corner in itertools.product(*((a.min, a.max) for a in config.axes)):
            values = dict(zip((a.name for a in config.axes), corner))
            try:
                config_from_mapping(base.as_dict() | values)
            except ValueError as exc:
                raise ValueError(f'grid corner {values} of {species} {objective}: {exc}') \
                    from None

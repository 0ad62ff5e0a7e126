"""A run bag's settings: what its nodes reported on /run/settings, as custom_data['soaring.run']
holds them, and how the tools read them without filling in defaults.

The recorder writes ``run_metadata(reports)``: the settings every node reported (each node its
own), the derived airframe and wind when the vehicle reported them, which node reported what,
the settings no node reported (``settings_unknown``) and any conflict. A bag of a graph that has
no such reports (a foreign graph) therefore says so; a bag of a recorder from before the reports
existed carries no ``settings_unknown`` key and is read as it is.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from esc_controller.law import GAIN_SETTINGS, ROLL_GAIN_SETTINGS
from soaring_common.node_set import nodes_of
from soaring_common.run_settings import RunSettings, merge_reports
from soaring_guidance.cycle_esc import CYCLE_ESC_SETTINGS
from soaring_guidance.law import GUIDANCE_SETTINGS
from soaring_sim.core.config import CLIMB_SETTINGS
from soaring_sim.core.species import get_airframe
from soaring_sim.core.version import code_version
from wind_sensor.faults import FAULT_SETTINGS, SEED_SETTING
from wind_sensor.measurement import OBJECTIVE_SETTING

UNKNOWN = 'unknown'
"""What a table shows for a setting no node reported."""
GAIN_NAMES = tuple(GAIN_SETTINGS)
SENSOR_NAMES = (OBJECTIVE_SETTING.name, *FAULT_SETTINGS, SEED_SETTING.name)
ESC_NAMES = (*GAIN_NAMES, *ROLL_GAIN_SETTINGS)
GUIDANCE_NAMES = (*GUIDANCE_SETTINGS, *CYCLE_ESC_SETTINGS)
ROLE_SETTINGS: dict[str, tuple[str, ...]] = {
    'vehicle': tuple(n for n in CLIMB_SETTINGS
                     if n not in (*ESC_NAMES, *SENSOR_NAMES, *GUIDANCE_NAMES)),
    'sensor': SENSOR_NAMES,
    'esc': ESC_NAMES,
    'guidance': GUIDANCE_NAMES,
}
"""Which node reports which setting of a flight (each node reads its own)."""
ROLE_NODES = {'vehicle': '/dynamics', 'sensor': '/wind_sensor', 'esc': '/esc_controller',
              'guidance': '/guidance'}


def flight_settings(flight: str) -> tuple[str, ...]:
    """The settings a ``flight``'s nodes report (a climb has no guidance to report its)."""
    roles = {n.role for n in nodes_of(flight) if n.role is not None}
    return tuple(n for role, names in ROLE_SETTINGS.items() if role in roles for n in names)


def run_metadata(reports: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """The JSON object stored under custom_data['soaring.run'] from the nodes' reports."""
    run = merge_reports(reports)
    known = {k: v for k, v in run.values.items() if k in CLIMB_SETTINGS}
    meta: dict[str, Any] = dict(known)
    if 'species' in known:
        try:
            base = get_airframe(str(known['species']))
        except ValueError:
            base = None
        if base is not None:
            meta |= {name: known.get(name) or getattr(base, name)
                     for name in ('m_kg', 'S_m2', 'AR')}
    for alias, name in (('VW_ref', 'VW_ref_mps'), ('z_ref', 'z_ref_m'), ('h0', 'h0_m')):
        if name in known:
            meta[alias] = known[name]
    if all(name in known for name in GAIN_NAMES[:3]):
        meta['esc_gains'] = {name: known[name] for name in GAIN_NAMES if name in known}
    flight = str(known.get('flight', 'climb'))
    return meta | {'settings_reported_by': run.nodes,
                   'settings_unknown': run.unknown(flight_settings(flight)),
                   'settings_conflicts': run.conflicts, 'code_version': code_version()}


def node_reports(values: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The reports the graph's nodes make of a run whose settings are ``values`` (a
    ClimbConfig's as_dict): for bags written without a graph."""
    roles = {n.role for n in nodes_of(str(values.get('flight', 'climb')))}
    return [{'node': ROLE_NODES[role], 'role': role,
             'settings': {n: values[n] for n in names}} for role, names in ROLE_SETTINGS.items()
            if role in roles]


def unknown_settings(run: Mapping[str, Any]) -> list[str]:
    """The settings a run bag's metadata says no node reported ([] for a bag from before the
    reports, whose recorder wrote every setting itself)."""
    if 'settings_unknown' in run:
        return list(run['settings_unknown'])
    return [] if run else list(CLIMB_SETTINGS)


def setting_or_unknown(run: Mapping[str, Any], name: str) -> Any:
    """A setting of the run, or UNKNOWN when no node reported it."""
    return UNKNOWN if name in unknown_settings(run) or name not in run else run[name]


def require(run: Mapping[str, Any], names: Sequence[str], what: str, bag: object) -> dict:
    """The settings ``names`` of the run, or ValueError naming those unknown (one line). A bag
    from before the reports gives the settings it holds, and the defaults of settings added
    since (what its code flew: the dither phase, say)."""
    legacy = bool(run) and 'settings_unknown' not in run
    missing = [n for n in names if n in unknown_settings(run)
               or (n not in run and not (legacy and n in CLIMB_SETTINGS))]
    if missing:
        raise ValueError(f'{bag}: settings unknown ({", ".join(missing)}): the bag does not '
                         f'say {what}')
    return {n: run[n] if n in run else CLIMB_SETTINGS[n].default for n in names}


__all__ = ['UNKNOWN', 'RunSettings', 'node_reports', 'require', 'run_metadata',
           'setting_or_unknown', 'unknown_settings']

"""The benchmarks' set-ups: rounds rotate the order, and every alternative is one switch that
the nodes declare, whose value differs from the default."""

from __future__ import annotations

from soaring_common.hop import HOP_SETTINGS
from soaring_sim.bench.graph import ALTERNATIVES
from soaring_sim.bench.setups import DEFAULT, HOP_ALTERNATIVES, rounds


def test_rounds_rotate_so_that_each_set_up_takes_each_place() -> None:
    assert list(rounds(['a', 'b'], 3)) == [
        (0, 'default'), (0, 'a'), (0, 'b'),
        (1, 'a'), (1, 'b'), (1, 'default'),
        (2, 'b'), (2, 'default'), (2, 'a')]


def test_each_alternative_changes_one_declared_switch_away_from_its_default() -> None:
    assert DEFAULT.pin_cpus and not DEFAULT.node_params
    for name, setup in HOP_ALTERNATIVES.items():
        (param, value), = setup.node_params.items()
        assert param in HOP_SETTINGS, name
        assert HOP_SETTINGS[param].check(value) != HOP_SETTINGS[param].default, name
    assert not ALTERNATIVES['os-placed'].pin_cpus

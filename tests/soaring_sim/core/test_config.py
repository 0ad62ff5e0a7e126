"""ClimbConfig checks: every bad value is refused with a ValueError naming the field."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import pytest

from soaring_sim.core.config import ClimbConfig, config_from_mapping, validate


def _via_validate(values: dict[str, Any]) -> ClimbConfig:
    """Build the dataclass directly and validate it."""
    return validate(ClimbConfig(**values))


Builder = Callable[[dict[str, Any]], ClimbConfig]
BUILDERS: list[Builder] = [_via_validate, config_from_mapping]
BUILDER_IDS = ['validate', 'config_from_mapping']

BAD_VALUES: list[tuple[dict[str, Any], str]] = [
    ({'species': 'Dodo'}, r"^unknown species 'Dodo' \(known: WAN_a, BBA, GHA, WAN_b"),
    ({'m_kg': math.nan}, r'^m_kg must be finite'),
    ({'m_kg': -1.0}, r'^m_kg must be >= 0'),
    ({'VW_ref_mps': math.nan}, r'^VW_ref_mps must be finite'),
    ({'VW_ref_mps': -2.0}, r'^VW_ref_mps must be >= 0'),
    ({'z0_m': 1e-3}, r'^z0_m \(0\.001\) must be above h0_m'),
    ({'z0_m': 5e-4}, r'^z0_m \(0\.0005\) must be above h0_m'),
    ({'dt_s': 0.0}, r'^dt_s must be > 0'),
    ({'dt_s': -0.005}, r'^dt_s must be > 0'),
    ({'omega_radps': 0.0}, r'^omega_radps must be > 0'),
    ({'omega_radps': -20.0}, r'^omega_radps must be > 0'),
    ({'seed': 1.5}, r'^seed must be'),
]


@pytest.mark.parametrize('build', BUILDERS, ids=BUILDER_IDS)
@pytest.mark.parametrize(
    ('values', 'match'),
    BAD_VALUES,
    ids=[next(iter(v)) + '=' + repr(v[next(iter(v))]) for v, _ in BAD_VALUES],
)
def test_bad_value_is_refused_by_name(build: Builder, values: dict[str, Any], match: str) -> None:
    """Both entry points refuse the value with a one-line reason naming the field."""
    with pytest.raises(ValueError, match=match) as info:
        build(values)
    assert '\n' not in str(info.value)


def test_unknown_key_is_refused_by_name() -> None:
    """A mapping with a setting ClimbConfig does not have is refused, naming the key."""
    with pytest.raises(ValueError, match=r'^unknown setting\(s\): wingspan_m$'):
        config_from_mapping({'wingspan_m': 3.0, 'phi_deg': 15.0})


def test_defaults_validate() -> None:
    """The defaults are a valid climb, through both entry points."""
    assert validate(ClimbConfig()) == ClimbConfig()
    assert config_from_mapping({}) == ClimbConfig()
    assert config_from_mapping(ClimbConfig().as_dict()) == ClimbConfig()


def test_int_for_float_field_is_accepted_as_float() -> None:
    """phi_deg=20 (an int, as a YAML or CLI value may arrive) is taken as 20.0."""
    config = config_from_mapping({'phi_deg': 20})
    assert config.phi_deg == 20.0
    assert isinstance(config.phi_deg, float)
    assert validate(ClimbConfig(phi_deg=20)).phi_deg == 20


def test_mapping_values_are_coerced_to_field_types() -> None:
    """Strings from a command line become the field's type; an integral int seed is kept."""
    config = config_from_mapping({'dt_s': '0.01', 'seed': 3, 'species': 'BBA'})
    assert (config.dt_s, config.seed, config.species) == (0.01, 3, 'BBA')
    assert config.airframe().m_kg == 3.79


def test_the_relations_at_their_edges() -> None:
    """Equal is allowed where the bound is inclusive (t_max = dt; C_L0 on either limit) and
    refused where it is strict (z_ref = h0; V0 = V_min, given as equal values of separate
    objects)."""
    assert validate(ClimbConfig(dt_s=0.01, t_max_s=0.01)).t_max_s == 0.01
    assert validate(ClimbConfig(CL_min=0.2, CL0=0.2, CL_max=1.2)).CL0 == 0.2
    assert validate(ClimbConfig(CL_min=0.2, CL0=1.2, CL_max=1.2)).CL0 == 1.2
    with pytest.raises(ValueError, match='z_ref_m .* must be above h0_m'):
        validate(ClimbConfig(z_ref_m=0.5, h0_m=0.5, z0_m=1.0))
    with pytest.raises(ValueError, match='V0_mps .* must exceed V_min_mps'):
        validate(ClimbConfig(V0_mps=float('7.5'), V_min_mps=float('7.5')))
    # and beyond the edge: below a bound, or limits crossed (each refused by its own words)
    with pytest.raises(ValueError, match='V0_mps .* must exceed V_min_mps'):
        validate(ClimbConfig(V0_mps=5.0, V_min_mps=6.0))
    for z_ref in (float('0.5'), 0.4):
        with pytest.raises(ValueError, match='z_ref_m .* must be above h0_m'):
            validate(ClimbConfig(z_ref_m=z_ref, h0_m=float('0.5'), z0_m=1.0))
    for low, high in ((float('0.8'), float('0.8')), (1.0, 0.5)):
        with pytest.raises(ValueError, match='CL_min .* must be below CL_max'):
            validate(ClimbConfig(CL_min=low, CL_max=high, CL0=high))


@pytest.mark.parametrize('name', ['phi_deg', 'gamma0_deg'])
def test_angles_lie_strictly_within_90_deg(name: str) -> None:
    for inside in (-89.9, 89.9):
        assert getattr(config_from_mapping({name: inside}), name) == inside
    for outside in (-90.0, 90.0, -90.5, 90.5):
        with pytest.raises(ValueError, match=name):
            config_from_mapping({name: outside})


def test_rates_are_positive_and_at_most_1000_Hz() -> None:
    assert config_from_mapping({'rate_hz': 1000.0}).rate_hz == 1000.0
    for bad in (0.0, 1000.5):
        with pytest.raises(ValueError, match='rate_hz'):
            config_from_mapping({'rate_hz': bad})
    assert config_from_mapping({'rate_hz': 0.5}).rate_hz == 0.5


def test_the_defaults_the_paper_gives() -> None:
    """A pure windward climb (psi0 = 90 deg, the wind toward -y) at the paper's featured roll
    angle (phi = 10 deg), C_L within the paper's [0, 1.5]; stall below 4 m/s and a 30 s limit
    (the project's, docs/nodes.md)."""
    c = ClimbConfig()
    assert (c.psi0_deg, c.phi_deg, c.CL_min, c.CL_max) == (90.0, 10.0, 0.0, 1.5)
    assert (c.V_min_mps, c.t_max_s, c.rate_hz) == (4.0, 30.0, 200.0)
    assert config_from_mapping({'V_min_mps': 0.5}).V_min_mps == 0.5
    with pytest.raises(ValueError, match='V_min_mps'):
        config_from_mapping({'V_min_mps': -0.5})

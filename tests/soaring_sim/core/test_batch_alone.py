"""Each climb of a batch is the climb ``fly_climb`` flies alone (the one-at-a-time loop of the
graph's cores), on either batch engine: climbs drawn from both shipped sweep grids and a few
hand-picked species, roll angles, headings and winds."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from esc_controller.averaging import trajectory_in_phase
from soaring_sim.core.compiled import ENGINES, fly_batch_with
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.model import CL
from soaring_sim.sweep.config import load_sweep_config
from soaring_sim.sweep.step_study import grid_points, point_config
from soaring_sim.vehicles import fly_climb

CONFIGS = Path(__file__).resolve().parents[3] / 'configs'
BASE = ClimbConfig(dt_s=0.01)
HAND_PICKED = [dataclasses.replace(BASE, species=s, phi_deg=phi, psi0_deg=psi, VW_ref_mps=vw)
               for s, phi, psi, vw in [('WAN', 0.0, 90.0, 8.0), ('BBA', 20.0, 60.0, 12.0),
                                       ('GHA', -30.0, 120.0, 6.0), ('WAN_b', 10.0, 45.0, 10.0)]]
TOLERANCE = {'rel': 1e-9, 'abs': 1e-9}
"""fly_climb works on Python floats (math's libm), the numpy engine on numpy's sin, cos and log,
which may differ in the last bit on some CPUs (soaring_sim.core.compiled.equality)."""


def _groups() -> dict[str, list[ClimbConfig]]:
    groups = {'hand-picked': HAND_PICKED,
              # ended by the time limit mid-climb: the batch's end step is the climb's own
              'time-limited': [dataclasses.replace(c, t_max_s=0.37) for c in HAND_PICKED],
              # the one sensor fault a batch flies, per climb, beside a dither swinging C_L
              # onto its limits and a J-weighted term that acts
              'biased': [dataclasses.replace(c, bias=b, omega_radps=4.0, a1=0.5, a2=3.0,
                                             dither_phase_deg=p)
                         for c, b, p in zip(HAND_PICKED, (0.4, -0.7, 1.5, 0.0),
                                            (0.0, 90.0, 200.0, 315.0), strict=True)]}
    for name in ('pennycuick', 'richardson'):
        config = load_sweep_config(CONFIGS / f'{name}.yaml')
        climbs = [dataclasses.replace(point_config(config, g, c), dt_s=0.01)
                  for g, c in grid_points(config, 6, seed=7)]
        for objective in sorted({c.objective for c in climbs}):
            groups[f'{name}-{objective}'] = [c for c in climbs if c.objective == objective]
    return groups


GROUPS = _groups()


@pytest.mark.parametrize('group', sorted(GROUPS))
@pytest.mark.parametrize('engine', ENGINES)
def test_each_climb_of_a_batch_is_the_climb_flown_alone(engine: str, group: str) -> None:
    climbs = GROUPS[group]
    batch = fly_batch_with(engine, climbs)
    for i, config in enumerate(climbs):
        alone = fly_climb(config)
        E = alone.column('E')
        assert batch.delta_E_J[i] == pytest.approx(E[-1] - E[0], **TOLERANCE)
        assert batch.end_reasons()[i] == alone.end_reason
        assert batch.steps[i] == len(alone.t_s) - 1
        assert batch.t_f_s[i] == pytest.approx(alone.t_s[-1], rel=1e-12)
        assert batch.n_max[i] == pytest.approx(alone.column('n').max(), **TOLERANCE)
        assert batch.CL_min[i] == pytest.approx(alone.x[:, CL].min(), **TOLERANCE)
        assert batch.CL_max[i] == pytest.approx(alone.x[:, CL].max(), **TOLERANCE)
        at_limit = (alone.x[:, CL] <= config.CL_min) | (alone.x[:, CL] >= config.CL_max)
        assert batch.limit_steps[i] == int(at_limit.sum())
        assert batch.J_in_phase[i] == pytest.approx(trajectory_in_phase(
            alone.t_s, alone.J, config.dt_s, config.omega_radps, config.dither_phase_deg),
            **TOLERANCE)


def test_the_biased_climbs_hit_the_limits_and_feel_the_bias() -> None:
    """The 'biased' group is what it claims: C_L sits on a limit in most of its climbs, and a
    bias changes the climb (the sensor's offset reaches the law)."""
    biased = GROUPS['biased']
    batch = fly_batch_with('numpy', biased)
    assert (batch.limit_steps > 0).sum() >= 3
    plain = fly_batch_with('numpy', [dataclasses.replace(c, bias=0.0) for c in biased])
    assert (batch.delta_E_J[:3] != plain.delta_E_J[:3]).all()

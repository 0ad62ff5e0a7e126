"""The three-way judgement of a climb (ESC, dither alone, constant C_L), against climbs flown
one at a time with the gains set by hand."""

from __future__ import annotations

import dataclasses
import math
from functools import partial

import numpy as np
import pytest

from soaring_sim.core.ablation import Ablation, ablate, feedback_share, with_part
from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.fly_many import fly_each, fly_many
from soaring_sim.vehicles import fly_climb


def _gain(config: ClimbConfig) -> float:
    E = fly_climb(config).column('E')
    return float(E[-1] - E[0])


BASE = ClimbConfig(species='BBA', phi_deg=5.0, VW_ref_mps=8.0, z0_m=0.5, V0_mps=16.0,
                   dt_s=0.005, omega_radps=6.0, a1=0.8, a2=0.6)


def test_the_parts_set_the_gains_as_stated() -> None:
    assert with_part(BASE, 'esc') is BASE
    assert (with_part(BASE, 'dither').a1, with_part(BASE, 'dither').a2) == (0.0, 0.6)
    assert (with_part(BASE, 'constant').a1, with_part(BASE, 'constant').a2) == (0.0, 0.0)
    with pytest.raises(ValueError, match="unknown ESC part 'half'"):
        with_part(BASE, 'half')


@pytest.mark.parametrize('fly', [partial(fly_many, engine='numpy'),
                                 partial(fly_many, engine='compiled'), fly_each],
                         ids=['numpy', 'compiled', 'one-at-a-time'])
def test_ablation_columns_are_climbs_flown_with_the_gains_set_by_hand(fly: object) -> None:
    """Each engine's ablation gains equal fly_climb's with a1 = 0 and with a1 = a2 = 0 (and
    the share and the gain over constant are the hand formulas of those)."""
    configs = [BASE, dataclasses.replace(BASE, objective='wdot', species='WAN', phi_deg=15.0)]
    for config, ab in zip(configs, ablate(configs, fly=fly), strict=True):
        esc = _gain(config)
        dither = _gain(dataclasses.replace(config, a1=0.0))
        constant = _gain(dataclasses.replace(config, a1=0.0, a2=0.0))
        assert ab.esc_J == pytest.approx(esc, rel=1e-9)
        assert ab.dither_J == pytest.approx(dither, rel=1e-9)
        assert ab.constant_J == pytest.approx(constant, rel=1e-9)
        columns = ab.columns()
        assert columns['feedback_share'] == pytest.approx((esc - dither) / abs(dither), rel=1e-9)
        assert columns['gain_over_constant_J'] == pytest.approx(esc - constant, rel=1e-9)


def test_constant_C_L_holds_C_L0_and_the_dither_swings_by_a2_over_sqrt_omega() -> None:
    """C_L held exactly at C_L0 with a1 = a2 = 0; the dither alone (omega 6, a2 0.6) swings C_L
    by 0.6 / sqrt(6) = 0.245 about C_L0 over its first period (by hand)."""
    held = fly_climb(with_part(BASE, 'constant'))
    assert np.all(held.x[:, 7] == BASE.CL0)
    swung = fly_climb(dataclasses.replace(with_part(BASE, 'dither'), dt_s=0.0005))
    period = swung.t_s <= 2 * math.pi / 6.0
    CL = swung.x[period, 7]
    assert (CL.max() - CL.min()) / 2 == pytest.approx(0.6 / math.sqrt(6.0), rel=2e-3)


def test_feedback_share_by_hand_and_its_undefined_cases() -> None:
    assert feedback_share(110.0, 100.0) == pytest.approx(0.10)
    assert feedback_share(-30.0, -20.0) == pytest.approx(-0.5)  # worse than a losing dither
    assert feedback_share(10.0, -20.0) == pytest.approx(1.5)
    assert math.isnan(feedback_share(5.0, 0.0))
    assert math.isnan(feedback_share(math.nan, 3.0))
    assert Ablation(esc_J=125.0, dither_J=100.0, constant_J=90.0).met_by() == 'ESC'  # +25%
    assert Ablation(esc_J=124.0, dither_J=100.0, constant_J=90.0).met_by() == 'dither'

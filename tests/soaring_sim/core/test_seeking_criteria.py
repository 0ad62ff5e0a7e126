"""The criteria of a seeking tuning on hand-built figures: the gap closures worked out by hand,
each criterion failed by changing the one figure it reads, and the starts that are not scored."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from soaring_sim.core.seeking_criteria import (
    CRITERIA,
    Floors,
    StartFigures,
    judge,
    seeks,
)

# Starts 0.75, 1.0, 1.25, 1.5 and 0.5 (a descent: load factor 0.9); the best constant C_L
# gains 100 J. Constant C_L from each start: 20, 95, 70, 40 and -900 J, so the gaps are 80, 5,
# 30, 60 and 1000 J; 1.0 (gap 5 < 10% of 100) is not poor, 0.5 is not scored.
SEEKER = StartFigures(
    esc_J=np.array([90.0, 100.0, 97.0, 90.0, -50.0]),
    dither_J=np.array([40.0, 95.0, 80.0, 50.0, -40.0]),
    constant_J=np.array([20.0, 95.0, 70.0, 40.0, -900.0]),
    complete=np.array([True, True, True, True, False]),
    limit_share=np.array([0.0, 0.01, 0.02, 0.04, 0.9]),
    J_in_phase=np.array([0.3, 0.1, -0.2, -0.4, 0.5]),
    start_load=np.array([1.3, 1.8, 2.2, 2.6, 0.9]),
    gradient_sign=np.array([1, 1, -1, -1, 1]),
    best_J=np.array(100.0), dither_swing=np.array(0.3))


def test_the_closures_are_the_hand_formulas() -> None:
    closure = SEEKER.closure()
    assert closure[:4] == pytest.approx([70 / 80, 5 / 5, 27 / 30, 50 / 60])
    assert SEEKER.feedback_closure()[:4] == pytest.approx([50 / 80, 5 / 5, 17 / 30, 40 / 60])
    assert SEEKER.poor(Floors()).tolist() == [True, False, True, True, False]
    assert SEEKER.scored(Floors()).tolist() == [True, True, True, True, False]
    assert float(SEEKER.worst_closure()) == pytest.approx(50 / 60)
    assert float(SEEKER.worst_feedback_closure()) == pytest.approx(17 / 30)
    assert float(SEEKER.ratio()) == pytest.approx(90 / 100)  # the descent's -50 J not scored


def test_a_tuning_passing_every_criterion_seeks() -> None:
    checks = judge(SEEKER, Floors())
    assert set(checks) == set(CRITERIA) and all(bool(v) for v in checks.values())
    assert bool(seeks(checks))


@pytest.mark.parametrize('criterion, change', [
    ('completes', {'complete': np.array([True, True, False, True, False])}),
    ('adapts', {'esc_J': np.array([70.0, 100.0, 97.0, 90.0, -50.0])}),     # 70 / 100 < 0.75
    ('closes', {'esc_J': np.array([90.0, 100.0, 80.0, 90.0, -50.0]),       # 10 / 30 < 0.5
                'dither_J': np.array([40.0, 95.0, 70.0, 50.0, -40.0])}),
    ('feedback_closes', {'dither_J': np.array([40.0, 95.0, 95.0, 50.0, -40.0])}),  # 2 / 30
    ('right_sign', {'J_in_phase': np.array([-0.3, 0.1, -0.2, -0.4, 0.5])}),
    ('off_limits', {'limit_share': np.array([0.0, 0.06, 0.02, 0.04, 0.9])}),
    ('perturbs', {'dither_swing': np.array(0.8)}),
])
def test_each_criterion_fails_alone_on_its_own_figure(criterion: str, change: dict) -> None:
    checks = judge(dataclasses.replace(SEEKER, **change), Floors())
    assert [name for name in CRITERIA if not checks[name]] == [criterion]
    assert not bool(seeks(checks))


def test_what_an_unscored_or_undetermined_start_does_not_decide() -> None:
    """The descent from 0.5 fails to complete, closes nothing and sits on a limit: not
    scored. A start whose gradient has no sign is not sign-tested. The sign test off passes
    a wrong sign."""
    assert bool(seeks(judge(SEEKER, Floors())))
    scored = judge(SEEKER, Floors(start_load_floor=0.8))
    assert not scored['completes'] and not scored['off_limits']
    undetermined = dataclasses.replace(SEEKER, gradient_sign=np.array([0, 1, -1, -1, 1]),
                                       J_in_phase=np.array([-0.3, 0.1, -0.2, -0.4, 0.5]))
    assert bool(judge(undetermined, Floors())['right_sign'])
    wrong = dataclasses.replace(SEEKER, J_in_phase=-SEEKER.J_in_phase)
    assert not judge(wrong, Floors())['right_sign']
    assert judge(wrong, Floors(sign_test=False))['right_sign']


def test_a_climb_with_no_poor_start_is_not_scored() -> None:
    """Every start within 10% of the best: nothing to close, so nothing passes."""
    near = dataclasses.replace(SEEKER, constant_J=np.array([95.0, 96.0, 97.0, 98.0, -900.0]))
    checks = judge(near, Floors())
    assert not any(bool(v) for v in checks.values())
    assert np.isnan(near.worst_closure())


def test_the_criteria_broadcast_over_tunings_phases_and_climbs() -> None:
    """Figures of shape (2 tunings, 3 phases, 1 climb, 5 starts) against per-climb constants:
    the second tuning's one bad phase fails it there only."""
    esc = np.broadcast_to(SEEKER.esc_J, (2, 3, 1, 5)).copy()
    esc[1, 2, 0, 3] = 60.0
    many = dataclasses.replace(SEEKER, esc_J=esc,
                               dither_J=np.broadcast_to(SEEKER.dither_J, esc.shape),
                               constant_J=SEEKER.constant_J[None, :],
                               complete=np.broadcast_to(SEEKER.complete, esc.shape),
                               limit_share=np.broadcast_to(SEEKER.limit_share, esc.shape),
                               J_in_phase=np.broadcast_to(SEEKER.J_in_phase, esc.shape),
                               start_load=SEEKER.start_load[None, :],
                               gradient_sign=SEEKER.gradient_sign[None, :],
                               best_J=np.array([100.0]),
                               dither_swing=np.array([0.3, 0.3])[:, None, None])
    passed = seeks(judge(many, Floors()))
    assert passed.shape == (2, 3, 1)
    assert passed[:, :, 0].tolist() == [[True, True, True], [True, True, False]]


def test_floors_refuse_values_out_of_range_by_name() -> None:
    with pytest.raises(ValueError, match='adaptation_floor'):
        Floors(adaptation_floor=1.5)
    with pytest.raises(ValueError, match='dither_swing_max'):
        Floors(dither_swing_max=0.0)
    with pytest.raises(ValueError, match='poor_gap_min'):
        Floors(poor_gap_min=0.0)
    with pytest.raises(ValueError, match='limit_share_max'):
        Floors(limit_share_max=1.5)

"""A finished lockstep run whose bag lacks some of the vehicle's messages is named, not passed
over: the vehicle publishes /clock, /bird/state and /bird/odom at step 0 and after each step."""

from __future__ import annotations

from soaring_sim.graph.command import lost_messages


def test_a_bag_with_every_message_loses_nothing() -> None:
    counts = {'/clock': 2815, '/bird/state': 2815, '/bird/odom': 2815, '/esc/command': 2815}
    assert lost_messages(counts, steps=2814) == {}


def test_the_missing_tail_of_one_topic_is_counted() -> None:
    # The case seen under CPU load: the recorder lagged and the vehicle's /clock tail was lost.
    counts = {'/clock': 2325, '/bird/state': 2815, '/bird/odom': 2815}
    assert lost_messages(counts, steps=2814) == {'/clock': 490}


def test_a_topic_absent_from_the_bag_is_missing_whole() -> None:
    assert lost_messages({'/bird/state': 11, '/clock': 11}, steps=10) == {'/bird/odom': 11}


def test_no_step_count_means_nothing_to_check() -> None:
    assert lost_messages({}, steps=None) == {}

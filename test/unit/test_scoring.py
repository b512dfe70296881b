"""Scoring a mission report against the world (hand-made reports)."""
import math

import pytest

from minitask5.evaluation.scoring import score_objects
from minitask5.world import open_world

WORLD = open_world("comp4034_training")  # green (-1.366, -3.386), (1.979, -3.46); red (1.026, -0.236), (3.27, 0.157)


def test_perfect_report_matches_every_object():
    reported = [{"class": o.kind, "x": o.center[0] + 0.1, "y": o.center[1]} for o in WORLD.objects]
    score = score_objects(WORLD, reported)
    assert score.all_found and score.false_positives == 0
    assert score.max_error == pytest.approx(0.1)


def test_wrong_class_far_report_and_repeat_are_false_positives():
    reported = [{"class": "red", "x": -1.366, "y": -3.386},  # a green box reported as red
                {"class": "green", "x": 0.0, "y": 0.0},  # nothing there
                {"class": "red", "x": 1.0, "y": -0.2}, {"class": "red", "x": 1.05, "y": -0.25}]  # one hydrant twice
    score = score_objects(WORLD, reported)
    assert score.objects_found == 1 and score.false_positives == 3
    assert not score.all_found and math.isclose(score.localisation_errors[0], math.hypot(0.026, 0.036), abs_tol=1e-6)


def test_match_radius_is_respected():
    far = [{"class": "red", "x": 1.026 + 0.6, "y": -0.236}]
    assert score_objects(WORLD, far).false_positives == 1
    assert score_objects(WORLD, far, match_radius=0.7).objects_found == 1


def test_repeats_are_counted_and_matches_name_report_and_object():
    reported = [{"class": "red", "x": 1.0, "y": -0.2}, {"class": "green", "x": 0.0, "y": 0.0},
                {"class": "red", "x": 1.05, "y": -0.25}]
    score = score_objects(WORLD, reported)
    assert score.false_positives == 2 and score.repeats == 1  # the third repeats the first
    assert [(r, WORLD.objects[o].id) for r, o, _ in score.matches] == [(0, "fire_hydrant")]

"""The tuner's pure parts: search dimensions from the ParamSpecs, the score, and the Optuna loop over a scripted
mission runner whose time to all objects is a known function of the policy (the real missions: test/launch/
test_tune_missions.py)."""
import math
from pathlib import Path

import pytest
import yaml

from minitask5.common.params import ParamSpec
from minitask5.evaluation.tune import (FAIL_FACTOR, Missions, Tuning, compare_on_holdout, dimension, policy_score,
                                       study_markdown)
from minitask5.world import open_world

SPECS = (ParamSpec("ratio", float, 0.5, "-", "bounded", 0.0, 1.0),
         ParamSpec("gain_weight", float, 1.5, "m/m^2", "open", 0.0),
         ParamSpec("count", int, 3, "-", "int", 1), ParamSpec("flag", bool, True, "-", "bool"),
         ParamSpec("mode", str, "a", "-", "choice", choices=("a", "b")), ParamSpec("name", str, "x", "-", "text"),
         ParamSpec("offset", float, 0.0, "m", "zero default"))


def test_dimensions_take_their_type_and_range_from_the_param_specs():
    assert (dimension("ratio", SPECS).low, dimension("ratio", SPECS).high) == (0.0, 1.0)  # declared
    wide = dimension("gain_weight", SPECS)
    assert (wide.low, wide.high, wide.kind) == (0.75, 3.0, float)  # default / 2 .. default x 2
    given = dimension("gain_weight=0.5:2.5", SPECS)
    assert (given.low, given.high) == (0.5, 2.5)
    assert dimension("ratio=-1:0.5", SPECS).low == 0.0  # clipped to the declared limits
    assert dimension("count", SPECS).kind is int and dimension("count", SPECS).high == 6
    assert dimension("flag", SPECS).choices == (False, True) and dimension("mode", SPECS).choices == ("a", "b")
    for text, says in (("nope", "no parameter ~nope"), ("name", "not a number"), ("offset", "declares no range"),
                       ("ratio=2:3", "empty range"), ("ratio=a:b", "LOW:HIGH"), ("mode=1:2", "takes no range")):
        with pytest.raises(ValueError, match=says):
            dimension(text, SPECS)
    assert "gain_weight in [0.75, 3] m/m^2" == wide.describe()


def result(world="w", seed=1, time_to_all=100.0, found=3, limit=600.0):
    return {"world": world, "seed": seed, "finished": "explored", "objects_found": found, "objects_total": 3,
            "collisions": 0, "tile_entries": 0, "false_positives": 0, "premature": False,
            "time_to_all_objects_s": time_to_all if found == 3 else None, "time_limit_s": limit, "oracle_time_s": 50.0}


def test_a_mission_that_fails_counts_at_twice_its_time_limit():
    assert policy_score([result(time_to_all=100.0), result(time_to_all=200.0)]) == 150.0
    assert policy_score([result(time_to_all=100.0), result(found=2)]) == (100.0 + FAIL_FACTOR * 600.0) / 2
    assert math.isinf(policy_score([]))


def scripted_runner(calls):
    """Missions whose time to all objects is 100 + 200 (gain_weight - 1.2)^2 s; gain_weight > 2.4 fails."""
    def run(specs, oracles, jobs):
        values = yaml.safe_load(Path(specs[0].policy).read_text()) or {}
        weight = values.get("gain_weight", 1.5)
        calls.append((weight, len(specs), jobs))
        return [result(spec.world.name, spec.seed, 100.0 + 200.0 * (weight - 1.2) ** 2, 3 if weight <= 2.4 else 2)
                for spec in specs]
    return run


def test_the_study_finds_the_fastest_policy_and_writes_its_parameters(tmp_path):
    pytest.importorskip("optuna", reason="Optuna is not installed (Debian 12: python3-optuna; Noetic: pip)")
    pytest.importorskip("matplotlib", reason="matplotlib is not installed (the study's plots)")
    world = open_world("comp4034_training")
    missions = Missions({"comp4034_training": (world, Path("training.yaml"))}, seeds=2, time_limit=600.0,
                        wall_limit=60.0, jobs=2)
    calls, lines = [], []
    tuning = Tuning([dimension("gain_weight=0.2:3.0")], missions, tmp_path, seed=3, runner=scripted_runner(calls),
                    log=lines.append)
    tuning.run(14)
    assert len(calls) == 14 and all(n == 2 and jobs == 2 for _, n, jobs in calls)  # world x 2 seeds a trial
    assert abs(tuning.best_values()["gain_weight"] - 1.2) < 0.3
    assert tuning.best_values()["gain_weight"] == round(tuning.best_values()["gain_weight"], 4)
    assert lines[-1].startswith("tune: 14/14 trials, best") and "ETA 0.0 min" in lines[-1]
    best = yaml.safe_load(tuning.write_best().read_text())
    assert best == tuning.best_values()
    assert (tmp_path / "trials" / "0013" / "policy.yaml").exists()
    again = Tuning([dimension("gain_weight=0.2:3.0")], missions, tmp_path, seed=3, runner=scripted_runner(calls),
                   log=lines.append)
    again.run(16)  # --resume: the study goes on from where it was
    assert len(calls) == 16 and again.finished() == 16
    assert len({weight for weight, _, _ in calls}) == 16  # a resumed study does not suggest its first trials again
    compared = compare_on_holdout(again, missions, tmp_path)
    assert lines[-1].startswith("tune: tuned on the held-out worlds: 2 missions, success 100 %")  # progress
    assert compared["tuned"]["score"] <= compared["default"]["score"]
    assert compared["default"]["time_vs_oracle"] == pytest.approx((100.0 + 200.0 * 0.09) / 50.0)
    text = study_markdown(again, compared, "tune --param gain_weight")
    assert text.count("\n| ") >= 16 + 2 and "| tuned | 2 | 100 % |" in text
    assert [p.name for p in again.write_plots()] == ["history.png"]  # one dimension: no importances

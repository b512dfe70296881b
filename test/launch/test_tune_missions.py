"""``rosrun minitask5 tune`` end to end on real in-process missions: two trials on the scenario room, the default
and the best policy on one held-out generated world, then ``--resume`` adds a trial to the same study."""
import json
import subprocess
from pathlib import Path

import yaml

from test_evaluate import ROOM, leftover_processes


def tune(out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(["rosrun", "minitask5", "tune", "--param", "gain_weight", "--param", "unseen_join=0.5:1.5",
                           "--world", str(ROOM), "--random", "0", "--holdout", "1", "--holdout-seed", "2",
                           "--time-limit", "20", "--jobs", "2", "--out", str(out), *extra],
                          capture_output=True, text=True, timeout=900)


def test_tune_runs_trials_of_real_missions_and_compares_the_best_on_a_held_out_world(tmp_path):
    out = tmp_path / "tuning"
    done = tune(out, "--trials", "2")
    assert done.returncode == 0, done.stderr[-3000:]
    assert "tune: 2/2 trials, best" in done.stderr
    best = yaml.safe_load((out / "best.yaml").read_text())
    assert set(best) == {"gain_weight", "unseen_join"}
    assert 0.75 <= best["gain_weight"] <= 3.0 and 0.5 <= best["unseen_join"] <= 1.5  # default 1.5 / 2 .. x 2
    for trial in ("0000", "0001"):
        policy = yaml.safe_load((out / "trials" / trial / "policy.yaml").read_text())
        result = json.loads((out / "trials" / trial / "room_red_ahead" / "1" / "result.json").read_text())
        assert result["engine"] == "inprocess" and result["objects_found"] == 1 and result["collisions"] == 0
        assert set(policy) == set(best)
    study = json.loads((out / "study.json").read_text())
    assert study["best"]["params"] == best
    assert set(study["holdout"]) == {"default", "tuned"}
    assert all(h["results"][0]["world"] == "generated_2" for h in study["holdout"].values())
    text = (out / "study.md").read_text()
    assert "| default | 1 |" in text and "| tuned | 1 |" in text
    assert (out / "history.png").stat().st_size > 5000
    assert leftover_processes(out) == []
    again = tune(out, "--trials", "3", "--holdout", "0", "--resume")
    assert again.returncode == 0, again.stderr[-3000:]
    assert "tune: 3/3 trials" in again.stderr and sorted(p.name for p in (out / "trials").iterdir()) == [
        "0000", "0001", "0002"]
    refused = tune(out, "--trials", "3")  # a study is there: not overwritten without --resume
    assert refused.returncode == 2 and "--resume continues it" in refused.stderr

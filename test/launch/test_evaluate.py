"""``rosrun minitask5 evaluate`` end to end on a small subset (the full runs are in docs/benchmarks.md):
the scenario room and one generated world, two policies, two missions at a time."""
import json
import os
import subprocess
from pathlib import Path

ROOM = Path(__file__).resolve().parents[1] / "data" / "worlds" / "room_red_ahead.yaml"


def leftover_processes(folder: Path):
    """PIDs whose ROS_LOG_DIR lies under ``folder``: nodes the evaluator failed to end."""
    marker = str(folder).encode()
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                variables = (entry / "environ").read_bytes().split(b"\0")
            except OSError:
                continue
            if any(v.startswith(b"ROS_LOG_DIR=") and marker in v for v in variables):
                found.append(int(entry.name))
    return found


def test_evaluate_runs_scores_and_summarises_missions(tmp_path):
    out = tmp_path / "evaluation"
    done = subprocess.run(["rosrun", "minitask5", "evaluate", "--world", str(ROOM), "--random", "1",
                           "--random-seed", "2", "--policy", "default", "--policy", "original", "--jobs", "2",
                           "--time-limit", "40", "--out", str(out)], capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "4/4 missions" in done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert len(summary["missions"]) == 4
    for result in summary["missions"]:
        assert result["finished"] in ("explored", "unreachable", "time_limit", "stuck"), result
        folder = out / result["world"] / result["policy"] / str(result["seed"])
        assert (folder / "result.json").exists() and (folder / "map.png").stat().st_size > 1000
    room = [r for r in summary["missions"] if r["world"] == "room_red_ahead"]
    assert all(r["objects_found"] == 1 and r["collisions"] == 0 for r in room)
    assert (out / "worlds" / "generated_2.yaml").exists()
    assert "| all | default | 2 |" in (out / "summary.md").read_text()
    assert leftover_processes(out) == []
    # --resume runs only what is missing (here one mission whose result is gone) and summarises all four
    rerun = out / "room_red_ahead" / "original" / "1"
    (rerun / "result.json").unlink()
    done = subprocess.run(["rosrun", "minitask5", "evaluate", "--world", str(ROOM), "--random", "1",
                           "--random-seed", "2", "--policy", "default", "--policy", "original", "--jobs", "2",
                           "--time-limit", "40", "--out", str(out), "--resume"], capture_output=True, text=True,
                          timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "3 missions already in" in done.stderr and "4/4 missions" in done.stderr
    assert (rerun / "result.json").exists()
    assert len(json.loads((out / "summary.json").read_text())["missions"]) == 4
    assert leftover_processes(out) == []


def test_sigterm_ends_the_running_missions_and_keeps_nothing_running(tmp_path):
    import signal
    import time

    out = tmp_path / "evaluation"
    proc = subprocess.Popen(["rosrun", "minitask5", "evaluate", "--world", str(ROOM), "--seeds", "3", "--jobs", "2",
                             "--time-limit", "300", "--speed", "1", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while not leftover_processes(out) and time.monotonic() < deadline:
            time.sleep(0.5)
        assert leftover_processes(out), "no mission started"
        time.sleep(5.0)
        proc.send_signal(signal.SIGTERM)
        _, stderr = proc.communicate(timeout=90)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert "evaluate: interrupted; ended 2 running missions" in stderr, stderr[-2000:]
    assert leftover_processes(out) == []

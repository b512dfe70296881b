"""``evaluate --ray``: missions as tasks on a local Ray instance of two workers give the results a local run
gives (the in-process engine is deterministic: all but the wall time), the same files in the same folders.
Ray is an optional extra; tools/ray_venv.sh puts it in .ws/ray-venv (a venv that sees the system's packages)."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from test_evaluate import ROOM, leftover_processes

REPO = Path(__file__).resolve().parents[2]
ARGS = ["--world", str(ROOM), "--random", "1", "--random-seed", "2", "--engine", "inprocess", "--jobs", "2",
        "--time-limit", "20"]


@pytest.fixture(scope="module")
def ray_python() -> str:
    made = subprocess.run([str(REPO / "tools" / "ray_venv.sh")], capture_output=True, text=True, timeout=600)
    if made.returncode != 0:
        pytest.skip(f"tools/ray_venv.sh could not install Ray (no package index?): {made.stderr[-500:]}")
    return made.stdout.strip().splitlines()[-1]


def evaluate(python: str, out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run([python, str(REPO / "scripts" / "evaluate"), *ARGS, "--out", str(out), *extra],
                          capture_output=True, text=True, timeout=900)


def test_missions_on_a_local_ray_instance_give_a_local_runs_results(ray_python, tmp_path):
    local = evaluate(sys.executable, tmp_path / "local")
    assert local.returncode == 0, local.stderr[-3000:]
    on_ray = evaluate(ray_python, tmp_path / "ray", "--ray")
    assert on_ray.returncode == 0, on_ray.stderr[-3000:]
    assert "evaluate: Ray at local with 2 CPUs" in on_ray.stderr and "2/2 missions" in on_ray.stderr
    for world in ("room_red_ahead", "generated_2"):
        folders = [tmp_path / run / world / "default" / "1" for run in ("local", "ray")]
        results = [json.loads((folder / "result.json").read_text()) for folder in folders]
        for result in results:
            result.pop("wall_time_s")
        assert results[0] == results[1]
        assert [sorted(p.name for p in folder.iterdir()) for folder in folders][0] == sorted(
            p.name for p in folders[1].iterdir())
        assert (folders[1] / "map.png").read_bytes() == (folders[0] / "map.png").read_bytes()
    summaries = [json.loads((tmp_path / run / "summary.json").read_text())["per_policy"] for run in ("local", "ray")]
    assert summaries[0][0]["success_rate"] == summaries[1][0]["success_rate"]
    assert leftover_processes(tmp_path) == []


def test_without_ray_the_option_says_how_to_install_it(tmp_path):
    if subprocess.run([sys.executable, "-c", "import ray"], capture_output=True).returncode == 0:
        pytest.skip("this Python has Ray")
    refused = evaluate(sys.executable, tmp_path / "out", "--ray")
    assert refused.returncode == 2 and "Ray is not installed: 'pip install ray'" in refused.stderr
    assert "tools/ray_venv.sh" in refused.stderr

"""The package as ``catkin_make install`` lays it out (issue 17): scripts, Python modules, config, worlds and the
benchmark's bag found through the install's share folder, not beside the sources. Builds an install tree of this
repository in a temporary workspace and runs ``evaluate --policy original`` (one short in-process mission, which
reads config/original_design.yaml and the world's prebuilt map) and ``benchmark bags`` from it, in an environment
that holds nothing of the source tree's workspace."""
import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def install_tree(tmp_path_factory) -> Path:
    """The install prefix of a workspace whose only package links to this repository."""
    ws = tmp_path_factory.mktemp("install_ws")
    (ws / "src").mkdir()
    (ws / "src" / "minitask5").symlink_to(REPO)
    done = subprocess.run(["catkin_make", "install", "-DPYTHON_EXECUTABLE=/usr/bin/python3",
                           "-DCATKIN_ENABLE_TESTING=OFF", f"-DCMAKE_INSTALL_PREFIX={ws / 'install'}"],
                          cwd=ws, capture_output=True, text=True, timeout=600, env=clean_env())
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return ws / "install"


def clean_env() -> dict:
    """The environment of a shell that has sourced nothing of ROS or of this repository's workspace."""
    keep = ("HOME", "LANG", "TERM", "TMPDIR")
    env = {name: os.environ[name] for name in keep if name in os.environ}
    env.update(PATH="/usr/bin:/bin", PYENV_VERSION="system", ROS_IP="127.0.0.1", PYTHONDONTWRITEBYTECODE="1")
    return env


def in_install(prefix: Path, command: str, cwd: Path, timeout: float) -> subprocess.CompletedProcess:
    """``command`` (bash) run after sourcing only the install's setup.bash."""
    env = dict(clean_env(), ROS_HOME=str(cwd / "ros_home"))
    return subprocess.run(["bash", "-c", f"source {prefix / 'setup.bash'} && {command}"], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


def test_the_install_tree_holds_the_package_and_nothing_points_back_at_the_sources(install_tree, tmp_path):
    where = "rospack find minitask5 && python3 -c 'import minitask5; print(minitask5.__file__)'"
    done = in_install(install_tree, where, tmp_path, 60)
    assert done.returncode == 0, done.stderr
    share, module = done.stdout.split()
    assert Path(share) == install_tree / "share" / "minitask5"
    assert str(Path(module).resolve()).startswith(str(install_tree.resolve()) + os.sep), module  # not a link to src/
    for part in ("config/original_design.yaml", "worlds/comp4034_training.yaml", "launch/mission.launch",
                 "test/data/bags/pioneer_hokuyo_corridor.bag"):
        assert (Path(share) / part).is_file(), part


def test_evaluate_with_the_original_policy_runs_from_the_install_tree(install_tree, tmp_path):
    out = tmp_path / "evaluation"
    done = in_install(install_tree, f"rosrun minitask5 evaluate --world comp4034_training --policy original "
                      f"--seeds 1 --engine inprocess --time-limit 20 --out {out}", tmp_path, 600)
    assert done.returncode == 0, done.stderr[-3000:]
    missions = json.loads((out / "summary.json").read_text())["missions"]
    ran = [(m["world"], m["policy"], m["engine"]) for m in missions]
    assert ran == [("comp4034_training", "original", "inprocess")]
    assert missions[0]["error"] in (None, "") and missions[0]["sim_time_s"] >= 19.0
    assert missions[0]["path_length_m"] > 0.5 and missions[0]["collisions"] == 0


def test_the_bag_benchmark_runs_from_the_install_tree(install_tree, tmp_path):
    done = in_install(install_tree, "rosrun minitask5 benchmark bags", tmp_path, 600)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "scan-matched" in done.stdout and "odometry" in done.stdout

"""Bad files at launch: a parameter file with a misspelt key or a wrong type, a world file with a bad
field. Each launch is refused at start (roslaunch ends) with the file's field named in the output.

Each launch gets a roscore of its own, so the bad parameters it loads never reach other tests.
"""
import pytest

from conftest import run_launch


def launch(tmp_path, *args, timeout=90.0):
    """roslaunch minitask5 ``args`` on a master of its own; whether it ended by itself, and its output."""
    log_path = tmp_path / f"launch_{args[0]}.log"
    ended_by_itself = run_launch(log_path, *args, timeout=timeout)
    return ended_by_itself, log_path.read_text(errors="replace")


@pytest.mark.parametrize("content, text", [
    ("obstacle_distnace: 0.3\n",
     "~obstacle_distnace is not a parameter of /explorer; did you mean ~obstacle_distance?"),
    ("rate: fast\n", "parameter ~rate"),
    ("obstacle_distance: -1.0\n", "parameter ~obstacle_distance: must be >= 0.05"),
])
def test_a_bad_explorer_parameter_file_is_refused_with_the_key_named(tmp_path, content, text):
    overrides = tmp_path / "overrides.yaml"
    overrides.write_text(content)
    ended, output = launch(tmp_path, "explorer.launch", f"overrides:={overrides}")
    assert ended and text in output, output[-3000:]
    assert "mission started" not in output


def test_a_mission_on_a_bad_world_file_is_refused_with_the_field_named(tmp_path):
    world = tmp_path / "bad_world.yaml"
    world.write_text("name: bad\nrobot: {pose: [0, 0]}\n")
    ended, output = launch(tmp_path, "mission.launch", f"world:={world}")
    assert ended and "bad_world.yaml: robot: field 'pose'" in output, output[-3000:]

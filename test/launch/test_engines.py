"""The two mission engines agree (issue 18): six missions through ROS (``evaluate --engine ros``, the reference)
and in one process (``--engine inprocess``) find the same objects, succeed alike, and their mean times to all
objects are within 15 %.

The missions are scenario_pocket and scenario_retry, seeds 1-3: a room to finish past a pocket, and a hydrant
in a far room. scenario_slit is left out: its spawn puts the body 0.03 m from a wall, and how the first
seconds' turns away from it go decides the route (18 to 53 s to the hydrant between ROS runs of one seed).
"""
from pathlib import Path

from minitask5.bench.engines_bench import compare, run_both
from test_evaluate import leftover_processes

WORLDS = [str(Path(__file__).resolve().parents[1] / "data" / "worlds" / f"scenario_{name}.yaml")
          for name in ("pocket", "retry")]
AGREEMENT = 0.15  # the bound on the ratio of the mean times to all objects, ROS / in process


def test_the_ros_and_in_process_engines_agree_on_six_missions(tmp_path):
    ros, inprocess = run_both(WORLDS, 3, 2, 200.0, tmp_path, timeout=600)
    lines, ratio, differ = compare(ros, inprocess)
    table = "\n".join(lines)
    assert len(ros) == len(inprocess) == 6, table
    assert differ == 0, table  # the same objects found, the same success
    assert ratio is not None and abs(ratio - 1.0) <= AGREEMENT, f"ROS / in process {ratio}\n{table}"
    assert leftover_processes(tmp_path) == []

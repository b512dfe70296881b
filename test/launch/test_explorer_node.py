"""The explorer node against the simulator and a scripted fake move_base: client, services, report."""
import itertools
import json
import signal
import time

NAMES = itertools.count()


def wait_for(predicate, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.1)
    return False


def test_explorer_with_an_aborting_move_base_blacklists_answers_services_and_reports_on_ctrl_c(
        nodes, ros_client, tmp_path, clean_params):
    from std_srvs.srv import Trigger

    clean_params("/use_sim_time", True)  # for the nodes started here; removed afterwards
    report = tmp_path / "report.json"
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_x{n}", "_speed:=3.0", "_camera_width:=320",
                "_camera_height:=240")
    nodes.start("rosrun", "minitask5", "fake_move_base", "__name:=move_base", "_script:=[aborted]", "_delay:=0.5")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_x{n}", f"_report_path:={report}",
                           "_progress_log_period:=2.0")
    service = f"/explorer_x{n}/report"
    ros_client.wait_for_service(service, timeout=30)
    from visualization_msgs.msg import MarkerArray

    # The first messages may come before the first target search; some later one must hold targets for RViz.
    seen_targets = []
    subscriber = ros_client.Subscriber(
        f"/explorer_x{n}/frontiers", MarkerArray,
        lambda msg: seen_targets.extend(m for m in msg.markers if m.ns == "targets"))
    assert wait_for(lambda: seen_targets, 60), nodes.output(explorer)[-2000:]
    subscriber.unregister()
    assert wait_for(lambda: "aborted: blacklisted" in nodes.output(explorer), 60), nodes.output(explorer)[-2000:]
    answer = ros_client.ServiceProxy(service, Trigger)()
    assert answer.success and json.loads(answer.message)["finished"] is None
    assert ros_client.ServiceProxy(f"/explorer_x{n}/pause", Trigger)().message == "paused"
    assert ros_client.ServiceProxy(f"/explorer_x{n}/resume", Trigger)().message == "resumed"
    explorer.send_signal(signal.SIGINT)
    explorer.wait(30)
    written = json.loads(report.read_text())
    assert written["finished"] == "shutdown" and written["elapsed_s"] > 0
    assert (tmp_path / "report.png").exists()


def test_explorer_waits_and_warns_without_a_move_base(nodes, ros_client, tmp_path, clean_params):
    clean_params("/use_sim_time", True)
    n = next(NAMES)
    nodes.start("rosrun", "minitask5", "sim", f"__name:=sim_y{n}", "_speed:=3.0", "_camera_rate:=0.0")
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:=explorer_y{n}",
                           f"_report_path:={tmp_path / 'r.json'}", "_move_base_action:=/nobody_here")
    assert wait_for(lambda: "no move_base action server at /nobody_here" in nodes.output(explorer), 60), \
        nodes.output(explorer)[-2000:]
    assert explorer.poll() is None  # still running, waiting


def test_live_parameters_change_through_dynamic_reconfigure(nodes, ros_client, tmp_path):
    from dynamic_reconfigure.client import Client

    n = next(NAMES)
    name = f"/explorer_z{n}"
    explorer = nodes.start("rosrun", "minitask5", "explorer", f"__name:={name[1:]}",
                           f"_report_path:={tmp_path / 'r.json'}")
    client = Client(name, timeout=30)
    assert client.get_configuration(timeout=10)["green_min_saturation"] == 120
    answer = client.update_configuration({"green_min_saturation": 90, "approach_speed": 0.15,
                                          "stop_distance": 99.0})
    assert answer["green_min_saturation"] == 90
    assert answer["stop_distance"] == 3.0  # clamped to the declared maximum
    assert wait_for(lambda: "parameters changed: approach_speed 0.2 -> 0.15, green_min_saturation 120 -> 90, "
                            "stop_distance 0.5 -> 3.0" in nodes.output(explorer), 20), nodes.output(explorer)[-2000:]
    assert ros_client.get_param(f"{name}/green_min_saturation") == 90
    client.close()

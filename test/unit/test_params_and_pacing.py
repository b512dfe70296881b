"""Declared parameters (validation, config files agree) and sim pacing."""
import sys
from pathlib import Path

import pytest
from ros_modules import ros_module

from minitask5.common.params import ParamError, ParamSpec, check_yaml_defaults, markdown_table, read_params
from minitask5.sim.pacing import PERIOD_MARGIN, Pacer, StartupGate
from minitask5.sim.settings import SIM_PARAMS, sim_config

REPO = Path(__file__).resolve().parents[2]


def param_tables():
    sys.path.insert(0, str(REPO / "tools"))
    import param_table

    return param_table


@pytest.mark.parametrize("node", ["sim", "navigator", "fake_move_base", "explorer"])
def test_config_yaml_holds_every_default(node):
    specs = param_tables().NODES[node]
    assert check_yaml_defaults(specs, REPO / "config" / f"{node}.yaml") == []


def test_the_api_doc_tables_are_the_generated_ones():
    tables = param_tables()
    doc = tables.API_DOC.read_text()
    for node, specs in tables.NODES.items():
        assert f"<!-- params:{node} " in doc, f"docs/ros_api.md has no parameter table for {node}"
        assert all(f"`~{s.name}`" in doc for s in specs)
    assert tables.with_tables(doc) == doc, "run tools/param_table.py docs"


def test_validation_names_the_parameter():
    spec = ParamSpec("speed", float, 1.0, "x", "", minimum=0.0)
    assert spec.validate(2) == 2.0 and isinstance(spec.validate(2), float)
    with pytest.raises(ParamError, match=r"/sim: parameter ~speed: must be >= 0.0 x, got -1"):
        spec.validate(-1, "/sim")
    with pytest.raises(ParamError, match=r"parameter ~speed: must be a number, got str 'fast'"):
        spec.validate("fast")
    with pytest.raises(ParamError, match=r"~flag: must be true or false"):
        ParamSpec("flag", bool, False, "-", "").validate(1)
    with pytest.raises(ParamError, match=r"~mode: must be one of a, b, got 'c'"):
        ParamSpec("mode", str, "a", "-", "", choices=("a", "b")).validate("c")
    with pytest.raises(ParamError, match=r"~count: must be an integer"):
        ParamSpec("count", int, 1, "-", "").validate(1.5)
    tristate = ParamSpec("no_return_zero", str, "auto", "-", "", choices=("auto", "true", "false"))
    assert tristate.validate(True) == "true" and tristate.validate(False) == "false"  # YAML's bare true/false
    with pytest.raises(ParamError, match=r"~mode: must be a string, got bool True"):
        ParamSpec("mode", str, "a", "-", "", choices=("a", "b")).validate(True)


def test_read_params_uses_the_getter_and_defaults():
    given = {"~speed": 0.0, "~world": "x"}
    values = read_params(SIM_PARAMS, lambda name, default: given.get(name, default))
    config, settings = sim_config(values)
    assert settings.speed == 0.0 and settings.world == "x"
    assert config.physics_dt == pytest.approx(0.01) and config.camera.width == 640
    table = markdown_table(SIM_PARAMS)
    assert "| `~speed` | float | x | `1.0` |" in table


def test_inverted_laser_limits_are_refused():
    values = read_params(SIM_PARAMS, lambda name, default: {"~laser_range_max": 0.1}.get(name, default))
    with pytest.raises(ValueError, match="~laser_range_max"):
        sim_config(values)


def test_realtime_pacing_waits_for_due_time():
    pacer = Pacer(speed=2.0)
    assert pacer.realtime_wait(0.0, wall_now=100.0) == 0.0
    assert pacer.realtime_wait(1.0, wall_now=100.1) == pytest.approx(0.4)
    assert pacer.realtime_wait(1.0, wall_now=101.0) == 0.0
    assert Pacer(speed=0.0).realtime_wait(50.0, 0.0) == 0.0


def test_sync_blocks_on_lagging_heartbeats_until_they_time_out():
    pacer = Pacer(speed=0.0, lag=0.1, timeout=2.0)
    assert pacer.blocking(5.0, wall_now=0.0) == []  # nobody registered yet
    pacer.beat("/explorer/heartbeat", 1.0, wall_time=10.0)
    pacer.beat("/navigator/heartbeat", 1.05, wall_time=10.0)
    assert pacer.blocking(1.08, wall_now=10.1) == []
    assert pacer.blocking(1.12, wall_now=10.1) == ["/explorer/heartbeat"]
    assert pacer.blocking(1.2, wall_now=10.1) == ["/explorer/heartbeat", "/navigator/heartbeat"]
    assert pacer.blocking(1.2, wall_now=12.5) == []  # both silent for 2.5 s: not waited for


def test_sync_waits_for_a_node_slower_than_the_lag_no_longer_than_its_period():
    """A 5 Hz node under a 0.12 s lag: its next cycle is due 0.2 s after its beat, so the bound is its period
    (+ PERIOD_MARGIN), or the simulator would wait for a cycle that cannot come until the timeout."""
    pacer = Pacer(speed=0.0, lag=0.12, timeout=2.0)
    for k in range(4):
        pacer.beat("/slow/heartbeat", 0.2 * k, wall_time=float(k))
    pacer.beat("/fast/heartbeat", 0.65, wall_time=3.0)
    pacer.beat("/fast/heartbeat", 0.75, wall_time=3.0)
    assert pacer.heartbeats["/slow/heartbeat"].period() == pytest.approx(0.2)
    assert pacer.blocking(0.6 + 0.2 + PERIOD_MARGIN - 1e-6, wall_now=3.0) == []
    assert pacer.blocking(0.6 + 0.2 + PERIOD_MARGIN + 1e-6, wall_now=3.0) == ["/slow/heartbeat"]
    assert pacer.blocking(0.75 + 0.12 + 1e-6, wall_now=3.0) == ["/fast/heartbeat", "/slow/heartbeat"]  # the lag


def test_the_wall_time_beats_before_a_first_cycle_leave_no_period_behind_a_late_start():
    pacer = Pacer(speed=0.0, lag=0.12, timeout=2.0)
    pacer.expect("/explorer/heartbeat", 0.0, wall_time=0.0)
    pacer.beat("/explorer/heartbeat", 0.0, wall_time=0.1)  # beats at sim time 0 while starting
    pacer.beat("/explorer/heartbeat", 0.0, wall_time=0.2)
    assert pacer.heartbeats["/explorer/heartbeat"].period() == 0.0
    assert pacer.blocking(0.13, wall_now=0.3) == ["/explorer/heartbeat"]
    pacer.beat("/explorer/heartbeat", 3.0, wall_time=0.4)  # one long gap (a stall) is not a period
    assert pacer.blocking(3.13, wall_now=0.5) == ["/explorer/heartbeat"]


def test_expected_nodes_hold_sim_time_from_the_start_until_startup_timeout():
    pacer = Pacer(speed=0.0, lag=0.25, timeout=2.0, startup_timeout=30.0)
    pacer.expect("/explorer/heartbeat", 0.0, wall_time=0.0)
    assert pacer.blocking(0.25, wall_now=5.0) == []
    assert pacer.blocking(0.26, wall_now=5.0) == ["/explorer/heartbeat"]  # not heard yet: still waited for
    assert pacer.blocking(0.26, wall_now=31.0) == []  # never came: the simulation goes on
    pacer.beat("/explorer/heartbeat", 0.2, wall_time=31.0)
    assert pacer.blocking(0.5, wall_now=32.0) == ["/explorer/heartbeat"]


def test_the_start_waits_for_the_heartbeats_and_every_subscriber_then_stays_open():
    pacer = Pacer(speed=0.0)
    pacer.expect("/explorer/heartbeat", 0.0, wall_time=0.0)
    gate = StartupGate(timeout=30.0)
    connected = {"/scan": (2, 2), "/tf": (2, 2)}
    assert gate.holds(pacer.all_heard(), connected, wall_now=0.0)  # the explorer not heard yet
    pacer.beat("/explorer/heartbeat", 0.0, wall_time=0.5)
    assert gate.holds(pacer.all_heard(), {"/scan": (2, 2), "/tf": (2, 1)}, wall_now=0.6)
    assert gate.waiting_for == ["/tf"]  # its tf listener registered, not connected yet
    assert not gate.holds(pacer.all_heard(), connected, wall_now=0.7) and not gate.timed_out
    assert not gate.holds(False, {"/tf": (3, 0)}, wall_now=0.8)  # once open, open for good


def test_the_start_is_held_no_longer_than_the_timeout():
    gate = StartupGate(timeout=30.0)
    assert gate.holds(True, {"/tf": (1, 0)}, wall_now=10.0)
    assert gate.holds(True, {"/tf": (1, 0)}, wall_now=39.9)
    assert not gate.holds(True, {"/tf": (1, 0)}, wall_now=40.0) and gate.timed_out and gate.waiting_for == ["/tf"]


def test_fake_move_base_schedule_cycles_through_its_script():
    from minitask5.navigation.fake_server import FakeSchedule

    schedule = FakeSchedule.from_params(["succeeded", "aborted", "hang"], delay=2.0)
    assert [schedule.outcome(i) for i in range(4)] == ["succeeded", "aborted", "hang", "succeeded"]
    assert schedule.result_due(0, received=10.0, now=11.0) is None
    assert schedule.result_due(0, received=10.0, now=12.0) == "succeeded"
    assert schedule.result_due(2, received=10.0, now=1000.0) is None
    with pytest.raises(ValueError, match="~script: unknown outcome 'crash'"):
        FakeSchedule.from_params(["crash"], 1.0)


def test_live_parameters_make_a_dynamic_reconfigure_config_type():
    encoding = ros_module("dynamic_reconfigure.encoding")
    encode_description, extract_params = encoding.encode_description, encoding.extract_params
    from minitask5.explorer.settings import EXPLORER_PARAMS
    from minitask5.reconfigure import changed_values, config_type

    values = {s.name: s.default for s in EXPLORER_PARAMS}
    values["red_min_saturation"] = 200  # the node's current value is where the server starts
    kind = config_type(EXPLORER_PARAMS, values)
    live = {s.name for s in EXPLORER_PARAMS if s.live}
    assert {"red_hue_low_max", "green_min_saturation", "blue_hue_min", "approach_speed", "stop_distance",
            "obstacle_distance"} <= live
    assert {p["name"] for p in extract_params(kind.config_description)} == live
    assert kind.defaults["red_min_saturation"] == 200 and kind.max["red_min_saturation"] == 255
    assert kind.type["approach_speed"] == "double" and kind.max["approach_speed"] == 0.26
    assert kind.all_level == 1
    assert len(encode_description(kind).groups[0].parameters) == len(live)  # what the server publishes
    assert changed_values(EXPLORER_PARAMS, values, {"red_min_saturation": 200, "approach_speed": 0.15,
                                                    "rate": 99.0}) == {"approach_speed": 0.15}  # rate is not live
    with pytest.raises(ParamError, match="~stop_distance"):
        changed_values(EXPLORER_PARAMS, values, {"stop_distance": float("nan")})


def test_colour_parameters_build_the_blob_classes():
    from minitask5.explorer.settings import EXPLORER_PARAMS, blob_config
    from minitask5.perception.blobs import DEFAULT_CLASSES, BlobConfig

    values = {s.name: s.default for s in EXPLORER_PARAMS}
    assert blob_config(values) == BlobConfig()  # the parameter defaults are the detector's defaults
    assert blob_config(values).classes == DEFAULT_CLASSES
    values.update(red_hue_low_max=8, red_hue_high_min=170, green_min_saturation=90, min_blob_area=0.002)
    tuned = blob_config(values)
    assert tuned.classes["red"].hue_bands == ((0, 8), (170, 180))
    assert tuned.classes["green"].min_saturation == 90 and tuned.min_area_fraction == 0.002


def test_the_original_design_overrides_are_valid_explorer_parameters():
    import yaml

    from minitask5.explorer.settings import EXPLORER_PARAMS

    specs = {s.name: s for s in EXPLORER_PARAMS}
    overrides = yaml.safe_load((REPO / "config" / "original_design.yaml").read_text())
    assert {"resolution", "frontier_scoring", "goal_hold_time", "spin_every_distance", "known_object_rule"} <= \
        set(overrides)
    for name, value in overrides.items():
        assert name in specs, f"config/original_design.yaml: {name} is not an explorer parameter"
        specs[name].validate(value, "config/original_design.yaml")


def test_the_tuned_policy_is_valid_explorer_parameters_and_named_for_evaluate():
    import yaml

    from minitask5.evaluation.runner import policy_file
    from minitask5.explorer.settings import EXPLORER_PARAMS

    specs = {s.name: s for s in EXPLORER_PARAMS}
    overrides = yaml.safe_load((REPO / "config" / "tuned.yaml").read_text())
    assert overrides and policy_file("tuned") == (REPO / "config" / "tuned.yaml").resolve()
    for name, value in overrides.items():
        assert name in specs, f"config/tuned.yaml: {name} is not an explorer parameter"
        specs[name].validate(value, "config/tuned.yaml")


def test_a_key_that_is_not_a_parameter_is_refused_with_the_nearest_name():
    from minitask5.explorer.settings import EXPLORER_PARAMS

    def getter(name, default):
        return default

    with pytest.raises(ParamError, match=r"~obstacle_distnace is not a parameter of /explorer; did you mean "
                                         r"~obstacle_distance\?"):
        read_params(EXPLORER_PARAMS, getter, "/explorer", present=["rate", "obstacle_distnace"])
    values = read_params(EXPLORER_PARAMS, getter, "/explorer", present=["rate", "fault_exited"], extra=["fault_exited"])
    assert values["rate"] == 10.0


@pytest.mark.parametrize("path, node", [("config/faults/sim_faults.yaml", "sim"),
                                        ("config/faults/navigator_faults.yaml", "navigator")])
def test_the_fault_files_are_valid_parameters_of_their_node(path, node):
    import yaml

    from minitask5.navigation.settings import NAV_PARAMS

    specs = {"sim": SIM_PARAMS, "navigator": NAV_PARAMS}[node]
    given = yaml.safe_load((REPO / path).read_text())
    values = read_params(specs, lambda name, default: given.get(name[1:], default), path, present=given)
    assert any(name.startswith("fault_") and values[name] for name in values)


@pytest.mark.parametrize("path", ["config/sim_noisy.yaml", "config/sim_tb3_real.yaml"])
def test_the_sim_profiles_are_complete_and_valid(path):
    import yaml

    given = yaml.safe_load((REPO / path).read_text())
    read_params(SIM_PARAMS, lambda name, default: given.get(name[1:], default), path, present=given)
    assert not {s.name for s in SIM_PARAMS} - set(given), f"{path} does not set every parameter"


def test_the_real_turtlebot3_profile_is_what_the_real_drivers_send():
    import yaml

    real = yaml.safe_load((REPO / "config" / "sim_tb3_real.yaml").read_text())
    assert real["laser_no_return_zero"] and real["camera_transport"] == "compressed"
    assert (real["camera_width"], real["camera_height"]) == (640, 480) and real["localization"] == "none"
    assert 0.01 <= real["odom_linear_scale_error"] <= 0.03 and real["laser_dark_dropout"] > 0


def test_a_listed_publisher_left_unconnected_for_the_patience_is_subscribed_to_again():
    from minitask5.common.watch import ConnectionWatch

    watch = ConnectionWatch(patience=5.0)
    assert not watch.update(0.0, connected=False, publisher_listed=True)  # the clock starts
    assert not watch.update(4.9, connected=False, publisher_listed=True)
    assert watch.update(5.0, connected=False, publisher_listed=True)  # subscribe again
    assert not watch.update(6.0, connected=False, publisher_listed=True)  # and wait afresh
    assert watch.update(11.0, connected=False, publisher_listed=True)
    assert not watch.update(12.0, connected=True, publisher_listed=True)  # connected: all is well
    assert not watch.update(30.0, connected=False, publisher_listed=False)  # no publisher: nothing to do
    assert not watch.update(40.0, connected=False, publisher_listed=True)  # the clock starts again


def test_the_explorer_parameters_reach_the_core_configs():
    from minitask5.explorer.settings import EXPLORER_PARAMS, model_config
    from minitask5.common.params import read_params

    given = {"~gain_weight": 1.5, "~gain_radius": 2.0, "~map_beams": 16, "~map_update_period": 1.0,
             "~one_blob_per_colour": True}
    values = read_params(EXPLORER_PARAMS, lambda name, default: given.get(name, default))
    config = model_config(values)
    assert (config.frontiers.gain_weight, config.frontiers.gain_radius) == (1.5, 2.0)
    assert config.map_update_period == 1.0 and config.blobs.one_per_class

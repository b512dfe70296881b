"""A decision cycle that raises ends that cycle, not the node: counted, logged (throttled), robot held."""
import pytest

from minitask5.guard import CycleGuard, InjectedErrors


def test_a_failing_cycle_is_counted_logged_with_what_it_was_doing_and_the_robot_is_held():
    logged, held, clock = [], [], [0.0]
    guard = CycleGuard("explorer", logged.append, on_error=lambda: held.append(True), log_period=5.0,
                       clock=lambda: clock[0])

    def cycle(value):
        guard.working_on = "the image on /camera/rgb/image_raw"
        raise ValueError(f"cannot reshape array of size {value} into shape (480,1920)")

    assert guard.run(lambda: None) is True and guard.count == 0
    assert guard.run(cycle, 100) is False
    assert guard.count == 1 and held == [True]
    assert guard.last == ("ValueError: cannot reshape array of size 100 into shape (480,1920) (while the image on "
                          "/camera/rgb/image_raw)")
    assert "a decision cycle failed (1 so far)" in logged[0] and "Traceback" in logged[0]
    clock[0] = 1.0
    guard.run(cycle, 101)  # within the log period: counted, not logged
    assert guard.count == 2 and len(logged) == 1 and len(held) == 2
    clock[0] = 6.0
    guard.run(cycle, 102)
    assert len(logged) == 2 and "1 more since the last report" in logged[1]
    assert guard.summary() == {"count": 3, "last": guard.last}
    guard.run(lambda: None)
    assert guard.working_on == "" and guard.count == 3  # each cycle starts afresh


def test_even_a_failing_hold_does_not_escape():
    logged = []

    def hold():
        raise RuntimeError("no publisher")

    guard = CycleGuard("navigator", logged.append, on_error=hold)
    assert guard.run(lambda: 1 / 0) is False
    assert "could not hold the robot after a failed cycle: RuntimeError: no publisher" in logged[-1]


def test_injected_errors_come_every_period_of_sim_time():
    errors = InjectedErrors(5.0)
    errors.check(4.9)
    with pytest.raises(RuntimeError, match="injected fault: a decision cycle raises every 5 s"):
        errors.check(5.0)
    errors.check(9.9)
    with pytest.raises(RuntimeError):
        errors.check(10.0)
    InjectedErrors(0.0).check(1e9)  # off


def test_a_cycle_that_fails_while_the_node_shuts_down_is_no_failure():
    """roslaunch ending a mission closes the navigator's topics under a running cycle ("topic was closed during
    publish()"): that is the end of the node, not an error of its to log."""
    logged, held = [], []
    ending = [False]
    guard = CycleGuard("navigator", logged.append, on_error=lambda: held.append(1), ending=lambda: ending[0])
    ending[0] = True

    def publish():
        raise RuntimeError("topic was closed during publish()")

    assert guard.run(publish) is False
    assert logged == [] and held == [] and guard.count == 0

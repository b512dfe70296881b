"""Launch-level fixtures: one roscore per pytest session on a free port, nodes ended by PID.

These tests need the workspace environment (``source tools/env.sh``; ``make test`` does it).
"""
from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path
from typing import Callable, Dict, Iterator, List, Optional, Tuple

import pytest

REPO = Path(__file__).resolve().parents[2]


def _interrupt(signum, frame) -> None:
    """SIGTERM as Ctrl-C: pytest then unwinds, so that run_launch's ``finally`` and the fixtures end what they
    started (by default SIGTERM ends the interpreter at once, and roslaunch, the master and the nodes of a test
    under way were left running)."""
    raise KeyboardInterrupt(f"signal {signum}")


def pytest_configure(config) -> None:
    signal.signal(signal.SIGTERM, _interrupt)


def free_port() -> int:
    """A TCP port on loopback that nothing listens on right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def descendants(pid: int) -> List[int]:
    """PIDs of every process below ``pid`` (children, their children, ...), from /proc."""
    children: Dict[int, List[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                ppid = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(entry.name))
    found, todo = [], [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.append(child)
            todo.append(child)
    return found


def end_process(proc: subprocess.Popen, timeout: float = 10.0) -> None:
    """Ask ``proc`` (and its process group) to stop with SIGINT, as Ctrl-C would; kill it if it lingers; then
    kill whatever it started that is still there: roslaunch starts each node in a session of its own, and a
    roslaunch killed before it has ended its nodes leaves them running."""
    if proc.poll() is not None:
        return
    family = descendants(proc.pid)
    for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 3.0), (signal.SIGKILL, 3.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            break
        try:
            proc.wait(wait)
            break
        except subprocess.TimeoutExpired:
            continue
    for pid in family:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def _wait_for_master(uri: str, proc: subprocess.Popen, timeout: float = 30.0) -> None:
    import xmlrpc.client

    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise RuntimeError(f"roscore exited with code {proc.returncode}")
        try:
            xmlrpc.client.ServerProxy(uri).getPid("/pytest")
            return
        except OSError:
            time.sleep(0.1)
    raise RuntimeError(f"roscore at {uri} did not answer within {timeout} s")


def run_launch(log_path: Path, *args: str, timeout: float) -> bool:
    """``roslaunch -p PORT minitask5 ARGS`` on a master of its own, output to ``log_path``, until it ends by
    itself (True) or ``timeout`` wall seconds pass (False); then ended by PID either way."""
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{port}")
    with open(log_path, "wb") as log:
        proc = subprocess.Popen(["roslaunch", "-p", str(port), "minitask5", *args], stdout=log,
                                stderr=subprocess.STDOUT, env=env, start_new_session=True)
        deadline = time.monotonic() + timeout
        try:
            while proc.poll() is None and time.monotonic() < deadline:
                time.sleep(0.2)
            return proc.poll() is not None
        finally:
            end_process(proc, timeout=20)


def run_mission(out: Path, launch: str, *args: str, timeout: float = 600) -> Tuple[dict, dict, str]:
    """Run ``launch`` with ARGS and report/stats paths in ``out`` (see :func:`run_launch`); returns the report,
    the simulator's statistics and the log. Fails with the log's tail when there is no report."""
    run_launch(out / "mission.log", launch, *args, f"report_path:={out / 'report.json'}",
               f"stats_path:={out / 'stats.json'}", timeout=timeout)
    text = (out / "mission.log").read_text(errors="replace")
    assert (out / "report.json").exists(), text[-3000:]
    return json.loads((out / "report.json").read_text()), json.loads((out / "stats.json").read_text()), text


@pytest.fixture(scope="session")
def ros_master(tmp_path_factory) -> Iterator[str]:
    """Start ``roscore`` on a free port for this session; yields its URI."""
    if shutil.which("rosrun") is None or subprocess.run(
            ["rospack", "find", "minitask5"], capture_output=True).returncode != 0:
        pytest.exit("launch-level tests need the workspace: run 'make setup' and 'source tools/env.sh'", 2)
    port = free_port()
    uri = f"http://127.0.0.1:{port}"
    os.environ["ROS_MASTER_URI"] = uri
    os.environ.setdefault("ROS_IP", "127.0.0.1")
    os.environ["ROS_HOME"] = str(tmp_path_factory.mktemp("ros_home"))
    log = open(Path(os.environ["ROS_HOME"]) / "roscore.out", "wb")
    proc = subprocess.Popen(["roscore", "-p", str(port)], stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    try:
        _wait_for_master(uri, proc)
        yield uri
    finally:
        end_process(proc)
        log.close()


@pytest.fixture(scope="session")
def ros_client(ros_master: str):
    """This test process as a ROS node (rospy allows one init per process)."""
    import rospy

    rospy.init_node("pytest_client", anonymous=True, disable_signals=True)
    yield rospy
    rospy.signal_shutdown("pytest session over")


class NodeRunner:
    """Starts processes for one test and ends each by PID afterwards."""

    def __init__(self, log_dir: Path):
        self.log_dir = log_dir
        self.procs: List[subprocess.Popen] = []

    def start(self, *args: str, env: Optional[Dict[str, str]] = None) -> subprocess.Popen:
        """Start ``args`` (e.g. "rosrun", "minitask5", "sim") with output captured to a log file."""
        log_path = self.log_dir / f"{len(self.procs)}_{Path(args[min(2, len(args) - 1)]).name}.log"
        log = open(log_path, "wb")
        proc = subprocess.Popen(list(args), stdout=log, stderr=subprocess.STDOUT,
                                env={**os.environ, **(env or {})}, start_new_session=True)
        proc.log_path = log_path  # type: ignore[attr-defined]
        log.close()
        self.procs.append(proc)
        return proc

    def output(self, proc: subprocess.Popen) -> str:
        return Path(proc.log_path).read_text(errors="replace")  # type: ignore[attr-defined]

    def end_all(self) -> None:
        for proc in reversed(self.procs):
            end_process(proc)
        if self.procs:
            forget_ended_nodes()


ROSOUT_PARAMETER = "/rosout_disable_topics_generation"


def forget_ended_nodes() -> None:
    """Unregister from the session's master every node but this process's client and rosout (each test's nodes
    end with it). A node killed stays registered; when a later test's node takes its name (``move_base``), the
    master sends a shutdown to the old node's XML-RPC port, which the OS may have handed to a live node since:
    CI saw a test's simulator shut down that way."""
    from xmlrpc.client import ServerProxy

    import rosgraph
    import rosnode

    master = rosgraph.Master("/pytest_cleanup")
    try:
        publishers, subscribers, services = master.getSystemState()
    except (OSError, rosgraph.MasterException):
        return  # no master (a test that runs its own): nothing to forget
    names = {node for _, registered in publishers + subscribers + services for node in registered}
    stale = sorted(n for n in names if n != "/rosout" and not n.startswith("/pytest_client"))
    params = ServerProxy(master.getUri())
    for name in stale:  # rospy's rosout handler subscribes to this parameter: the node is known till it goes
        try:
            params.unsubscribeParam(name, master.lookupNode(name), ROSOUT_PARAMETER)
        except (OSError, rosgraph.MasterException):
            pass
    if stale:
        rosnode.cleanup_master_blacklist(master, stale)


@pytest.fixture
def nodes(ros_master: str, tmp_path: Path) -> Iterator[NodeRunner]:
    runner = NodeRunner(tmp_path)
    try:
        yield runner
    finally:
        runner.end_all()


@pytest.fixture
def clean_params(ros_client):
    """Removes parameters a test set on the shared master."""
    names: List[str] = []

    def set_param(name: str, value) -> None:
        ros_client.set_param(name, value)
        names.append(name)

    yield set_param
    for name in names:
        if ros_client.has_param(name):
            ros_client.delete_param(name)


Setter = Callable[[str, object], None]

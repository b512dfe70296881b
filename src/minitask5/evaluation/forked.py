"""In-process missions forked from a server that has imported the engine once (``evaluate --engine inprocess``).

A fresh interpreter spends about a second importing numpy, SciPy, OpenCV and the engine before a mission's
first step; over the 99-mission table that was a minute and a half of two cores. multiprocessing's forkserver
imports them once, with the simulator's compiled kernels loaded (evaluation/preload.py), and forks a child per
mission, so each mission still runs in a process of its own (its own memory, its own log, a crash or a kill
ends only it) and starts at once. The child leads a session of its own, as
``subprocess.Popen(start_new_session=True)`` does, so that the runner ends it by process group, and a
ForkedMission is returned only once the child leads it and takes SIGINT as Ctrl-C: a SIGINT sent in the child's
first instants (the forkserver ignores SIGINT, and its children do until they set a handler) was lost, and the
mission ran on to its end.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import multiprocessing
import os
import signal
import subprocess
import sys
from typing import Any, List, Optional

PRELOAD_MODULE = "minitask5.evaluation.preload"  # the engine and the simulator's kernels, ready
M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # glibc's mallopt parameters
KEEP_FREED = 1 << 30  # bytes: mmap and trim thresholds (freed large blocks kept); runner.ALLOCATOR_ENV too
READY_TIMEOUT = 30.0  # s a new child may take to lead its session and take Ctrl-C

_context: Optional[multiprocessing.context.BaseContext] = None


def _forkserver() -> multiprocessing.context.BaseContext:
    global _context
    if _context is None:
        _context = multiprocessing.get_context("forkserver")
        _context.set_forkserver_preload([PRELOAD_MODULE])
    return _context


def _keep_freed_memory() -> None:
    """Set what runner.ALLOCATOR_ENV sets for a fresh process (the environment is read only at its start)."""
    name = ctypes.util.find_library("c")
    if name is None:
        return
    try:
        libc = ctypes.CDLL(name)
        libc.mallopt(M_MMAP_THRESHOLD, KEEP_FREED)
        libc.mallopt(M_TRIM_THRESHOLD, KEEP_FREED)
    except (OSError, AttributeError):  # not glibc: its defaults stay
        pass


def _run(argv: List[str], log_path: str, ready: Any) -> None:
    """The child: a session of its own that takes SIGINT as Ctrl-C (then ``ready`` is set), stdout and stderr
    into ``log_path``, then the engine's main."""
    os.setsid()
    signal.signal(signal.SIGINT, signal.default_int_handler)
    ready.set()
    log = os.open(log_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    os.dup2(log, 1)
    os.dup2(log, 2)
    os.close(log)
    _keep_freed_memory()
    from minitask5.evaluation.inprocess import main  # imported by the server already
    sys.exit(main(argv))


class ForkedMission:
    """One in-process mission run by a forked child, with what the runner uses of :class:`subprocess.Popen`
    (``pid``, ``poll``, ``wait``, ``returncode``: negative for a signal)."""

    def __init__(self, argv: List[str], log_path: str):
        context = _forkserver()
        ready = context.Event()
        self._process = context.Process(target=_run, args=(list(argv), str(log_path), ready), daemon=False)
        self._process.start()
        self.pid = self._process.pid
        ready.wait(READY_TIMEOUT)  # a child that died first (or never got there) is told by poll()
        self.args = argv

    @property
    def returncode(self) -> Optional[int]:
        return self._process.exitcode

    def poll(self) -> Optional[int]:
        return self._process.exitcode

    def wait(self, timeout: Optional[float] = None) -> int:
        self._process.join(timeout)
        if self._process.exitcode is None:
            raise subprocess.TimeoutExpired(self.args, timeout or 0.0)
        return self._process.exitcode

"""numba as an optional accelerator for the simulator's and the navigator's inner loops.

A kernel is written as plain Python loops over numpy arrays; :func:`compile_loops` compiles it where numba is
installed (Debian's python3-numba, or pip's numba) and hands the function back unchanged where it is not.
Callers keep the numpy (or scipy) code the kernel stands in for, run the kernel only when :data:`COMPILED`, and
a test checks that both give the same arrays. The explorer uses two, the path costs' (common/gridgraph.py) and
the camera coverage's rays (mapping/coverage.py), which give the same arrays bit for bit: on a robot's Python
without numba it decides as it does with it.
"""
from __future__ import annotations

import os
from typing import Callable, TypeVar

try:
    import numba
except ImportError:  # pragma: no cover - exercised on the Noetic tier, which has no numba
    numba = None

F = TypeVar("F", bound=Callable)
# MINITASK5_NUMPY_SIM=1 runs the numpy code even where numba is installed
COMPILED = numba is not None and os.environ.get("MINITASK5_NUMPY_SIM", "") != "1"


def compile_loops(function: F) -> F:
    """``function`` compiled by numba (cached on disk beside its module, or in numba's user cache), or itself."""
    return numba.njit(cache=True, nogil=True)(function) if numba is not None else function

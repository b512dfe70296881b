"""What the in-process missions' forkserver (evaluation/forked.py) imports once for all its children: the
engine, with the compiled kernels (the simulator's, the navigator's, the path costs' and the camera coverage's)
loaded from numba's cache or compiled, so no mission spends its first second on them."""
from minitask5.common import gridgeom, gridgraph
from minitask5.evaluation import inprocess  # noqa: F401 - imported for the children
from minitask5.mapping import coverage
from minitask5.sim import kernels

kernels.warm_up()
gridgeom.warm_up()
gridgraph.warm_up()
coverage.warm_up()

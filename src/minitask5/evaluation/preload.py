"""What the in-process missions' forkserver (evaluation/forked.py) imports once for all its children: the
engine, with the simulator's and the navigator's compiled kernels loaded (numba's cache) or compiled, so no
mission spends its first second on them."""
import numpy as np

from minitask5.common.gridgeom import GridGeometry, ray_cells
from minitask5.evaluation import inprocess  # noqa: F401 - imported for the children
from minitask5.sim import kernels

kernels.warm_up()
ray_cells(GridGeometry(0.05, 0.0, 0.0, 2, 2), np.zeros(2), np.ones((1, 2)))  # the navigator's raytrace kernel

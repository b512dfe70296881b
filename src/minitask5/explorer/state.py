"""What the explorer knew when its report was written, saved beside the report to ask it again later.

``report_state.npz`` holds the explorer's grid (log-odds and observed cells), the camera coverage
(seen and tile-checked floor), the tile hits, the driven path, the robot's last pose and the goals kept
out of the choice (visited, or failed and waiting). :func:`load_state` rebuilds a :class:`WorldModel`
from it, so that the target search that ended a mission (``explored`` with floor left unseen, say)
can be run again offline, on the same grid, without the robot:

    python3 -m minitask5.explorer.state report_state.npz [--params explorer_overrides.yaml]

prints the targets that search finds, and the laser frontiers before any goal is chosen. Positions in
metres in the global frame, headings in radians.
"""
from __future__ import annotations

import argparse
import io
import sys
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import yaml

from minitask5.common.geometry import Pose
from minitask5.common.gridgeom import GridGeometry
from minitask5.explorer.model import WorldModel
from minitask5.mapping.blacklist import Blacklist

STATE_VERSION = 1


def state_bytes(model: WorldModel, pose: Optional[Pose], kept_out: Blacklist) -> bytes:
    """The state of ``model`` (with the robot at ``pose`` and ``kept_out`` the goals not to choose) as npz."""
    g = model.grid.geometry
    buffer = io.BytesIO()
    np.savez_compressed(
        buffer, version=STATE_VERSION, geometry=np.array([g.resolution, g.origin_x, g.origin_y, g.width, g.height]),
        log_odds=model.grid.log_odds, observed=model.grid.observed, seen=model.coverage.seen,
        checked=model.coverage.checked, tile_hits=model.keepout.hits,
        path=np.array(model.path, dtype=float).reshape(-1, 2),
        pose=np.array(pose if pose is not None else (np.nan,) * 3, dtype=float),
        kept_out=np.array(kept_out.points, dtype=float).reshape(-1, 2), tolerance=kept_out.tolerance)
    return buffer.getvalue()


def load_state(path: Path, model: WorldModel) -> Tuple[WorldModel, Optional[Pose], Blacklist]:
    """``model`` (new, with the mission's ModelConfig) set to the state saved at ``path``; the robot's pose
    (None if it had none) and the goals kept out."""
    with np.load(path) as saved:
        if int(saved["version"]) != STATE_VERSION:
            raise ValueError(f"{path}: state version {int(saved['version'])}, this code reads {STATE_VERSION}")
        res, ox, oy, width, height = saved["geometry"]
        geometry = GridGeometry(float(res), float(ox), float(oy), int(width), int(height))
        grid = model.grid
        grid.geometry, grid.log_odds, grid.observed = geometry, saved["log_odds"], saved["observed"]
        grid.version += 1
        coverage, keepout = model.coverage, model.keepout  # laid on the saved grid whole, not grown onto it
        coverage.geometry, coverage.seen, coverage.checked = geometry, saved["seen"], saved["checked"]
        keepout.geometry, keepout.hits = geometry, saved["tile_hits"]
        model.keepout.version += 1
        model.path = [(float(x), float(y)) for x, y in saved["path"]]
        pose = tuple(float(v) for v in saved["pose"])
        kept_out = Blacklist(tuple((float(x), float(y)) for x, y in saved["kept_out"]), float(saved["tolerance"]))
    return model, (None if np.isnan(pose[0]) else pose), kept_out  # type: ignore[return-value]


def _model_for(params: Dict[str, Any]) -> WorldModel:
    from minitask5.common.params import read_params
    from minitask5.explorer.settings import EXPLORER_PARAMS, model_config

    values = read_params(EXPLORER_PARAMS, lambda name, default: params.get(name[1:], default),
                         source="--params", present=params.keys())
    return WorldModel(model_config(values))


def describe_state(path: Path, params: Optional[Dict[str, Any]] = None) -> List[str]:
    """Lines saying what the target search finds on the state saved at ``path``."""
    from minitask5.explorer.behaviours import describe
    from minitask5.mapping.frontiers import find_frontiers

    model, pose, kept_out = load_state(path, _model_for(params or {}))
    if pose is None:
        return [f"{path}: no pose was saved: nothing to search from"]
    grid = model.grid
    lines = [f"robot at ({pose[0]:.2f}, {pose[1]:.2f}, {pose[2]:.2f}); {len(kept_out)} goals kept out"]
    frontiers = find_frontiers(grid.frontier_free(), grid.unknown(), grid.geometry, pose[:2],
                               model.config.frontiers, occupied=grid.occupied())
    lines += [f"laser frontier at ({f.centroid[0]:.2f}, {f.centroid[1]:.2f}), {f.gain:.1f} m^2 unknown beyond it"
              for f in frontiers] or ["no laser frontier"]
    targets = model.targets(pose, kept_out)
    lines += [f"target: {describe(t)}" for t in targets] or ["no target: the mission would end here"]
    return lines


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(prog="python3 -m minitask5.explorer.state", description=__doc__.split("\n")[0])
    parser.add_argument("state", help="report_state.npz, written beside report.json")
    parser.add_argument("--params", default="", help="explorer parameters the mission ran with (YAML overrides)")
    args = parser.parse_args(argv)
    params = yaml.safe_load(Path(args.params).read_text(encoding="utf-8")) or {} if args.params else {}
    try:
        print("\n".join(describe_state(Path(args.state), params)))
    except (OSError, KeyError, ValueError) as err:
        print(f"{args.state}: {err}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

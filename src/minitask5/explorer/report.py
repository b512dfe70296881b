"""The mission report: JSON of what was found and how the mission ended, and a PNG of the map."""
from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Dict, Optional

import cv2
import numpy as np

from minitask5.explorer.model import WorldModel
from minitask5.files import write_atomic
from minitask5.maps import GridMap, save_map

COLORS_BGR = {"red": (40, 40, 230), "green": (40, 180, 40)}


def default_report_path() -> Path:
    """$ROS_HOME/minitask5/report.json (ROS_HOME defaults to ~/.ros)."""
    home = os.environ.get("ROS_HOME") or os.path.join(os.path.expanduser("~"), ".ros")
    return Path(home) / "minitask5" / "report.json"


def report_data(model: WorldModel, reason: Optional[str], elapsed: float,
                returned_home: Optional[bool] = None, errors: Optional[Dict[str, Any]] = None) -> Dict[str, Any]:
    """The report: ``returned_home`` is None when no return was tried (~return_home off, or not over yet);
    ``errors``: how many decision cycles failed and the latest failure (see minitask5.guard)."""
    return {
        "finished": reason,
        "returned_home": returned_home,
        "errors": errors or {"count": 0, "last": None},
        "elapsed_s": round(elapsed, 2),
        "path_length_m": round(model.path_length, 2),
        "camera_coverage": round(model.camera_coverage(), 4),
        "mapped_free_m2": round(float(model.grid.free().sum()) * model.grid.geometry.resolution ** 2, 2),
        "objects": [{"class": o.cls, "number": o.number, "x": round(o.x, 3), "y": round(o.y, 3),
                     "found_at_s": round(o.found_at or 0.0, 2), "sightings": o.sightings}
                    for o in model.found_objects()],
        "path": _thinned_path(model.path),
    }


def _report_json(data: Dict[str, Any]) -> str:
    """The report as indented JSON, with the long path on one line."""
    head = json.dumps({k: v for k, v in data.items() if k != "path"}, indent=2)
    return head[:-2] + ',\n  "path": ' + json.dumps(data["path"], separators=(",", ":")) + "\n}\n"


def trinary_map(model: WorldModel) -> GridMap:
    """The explorer's grid as a map_server map: 0 free, 100 occupied, -1 unknown or undecided."""
    g = model.grid.geometry
    data = np.full(g.shape, -1, dtype=np.int8)
    data[model.grid.free()] = 0
    data[model.grid.occupied()] = 100
    return GridMap(data, g.resolution, (g.origin_x, g.origin_y))


def _thinned_path(path, step: float = 0.1) -> list:
    """The driven path (m, in the global frame) with points at least ``step`` m apart, to the centimetre."""
    kept: list = []
    for x, y in path:
        if not kept or math.hypot(x - kept[-1][0], y - kept[-1][1]) >= step:
            kept.append([round(x, 2), round(y, 2)])
    if path and kept[-1] != [round(path[-1][0], 2), round(path[-1][1], 2)]:
        kept.append([round(path[-1][0], 2), round(path[-1][1], 2)])
    return kept


def map_image(model: WorldModel, scale: int = 4) -> np.ndarray:
    """A BGR picture of the grid (north up) with tiles in blue, the path, and each object labelled."""
    g = model.grid.geometry
    data = model.grid.to_int8().astype(int)
    gray = np.where(data < 0, 160, 255 - data * 255 // 100).astype(np.uint8)
    image = cv2.cvtColor(gray, cv2.COLOR_GRAY2BGR)
    image[model.keepout.mask()] = (230, 120, 30)
    image = cv2.resize(np.flipud(image), None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)

    def pixel(x: float, y: float):
        return (int((x - g.origin_x) / g.resolution * scale), int((g.height - (y - g.origin_y) / g.resolution) * scale))

    if len(model.path) > 1:
        cv2.polylines(image, [np.array([pixel(x, y) for x, y in model.path], np.int32)], False, (200, 60, 160), 2)
    for obj in model.found_objects():
        centre = pixel(obj.x, obj.y)
        cv2.circle(image, centre, 3 * scale, COLORS_BGR.get(obj.cls, (0, 0, 0)), -1)
        cv2.putText(image, f"{obj.cls} {obj.number}", (centre[0] + 4 * scale, centre[1]), cv2.FONT_HERSHEY_SIMPLEX,
                    0.5, (0, 0, 0), 1, cv2.LINE_AA)
    return image


def write_report(model: WorldModel, path: Path, reason: Optional[str], elapsed: float,
                 returned_home: Optional[bool] = None, errors: Optional[Dict[str, Any]] = None) -> Dict[str, Any]:
    """Write the JSON report, its PNG and the grid (map_server files ``<stem>_map.yaml/.pgm``) beside it,
    each atomically; returns the report."""
    data = report_data(model, reason, elapsed, returned_home, errors)
    write_atomic(path, _report_json(data))
    save_map(trinary_map(model), path.parent, f"{path.stem}_map")
    ok, png = cv2.imencode(".png", map_image(model))
    if ok:
        write_atomic(path.with_suffix(".png"), png.tobytes())
    return data

"""The mission report: JSON of what was found and how the mission ended, and a PNG of the map."""
from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import cv2
import numpy as np

from minitask5.explorer.giveup import Unreached
from minitask5.explorer.model import WorldModel
from minitask5.common.files import write_atomic
from minitask5.maps import GridMap, save_map

COLORS_BGR = {"red": (40, 40, 230), "green": (40, 180, 40)}
PATH_BGR, TILE_BGR, UNKNOWN_BGR, UNREACHED_BGR = (200, 60, 160), (230, 120, 30), (160, 160, 160), (0, 140, 255)
CAMERA_UNSEEN_BGR = (140, 230, 250)  # pale yellow
FONT = cv2.FONT_HERSHEY_SIMPLEX


def default_report_path() -> Path:
    """$ROS_HOME/minitask5/report.json (ROS_HOME defaults to ~/.ros)."""
    home = os.environ.get("ROS_HOME") or os.path.join(os.path.expanduser("~"), ".ros")
    return Path(home) / "minitask5" / "report.json"


def report_data(model: WorldModel, reason: Optional[str], elapsed: float,
                returned_home: Optional[bool] = None, errors: Optional[Dict[str, Any]] = None,
                unreached: Sequence[Unreached] = ()) -> Dict[str, Any]:
    """The report: ``returned_home`` is None when no return was tried (~return_home off, or not over yet);
    ``errors``: how many decision cycles failed and the latest failure (see minitask5.guard);
    ``unreached``: the regions left when the mission ended ``unreachable`` (where, m^2, why)."""
    return {
        "finished": reason,
        "returned_home": returned_home,
        "errors": errors or {"count": 0, "last": None},
        "elapsed_s": round(elapsed, 2),
        "path_length_m": round(model.path_length, 2),
        "camera_coverage": round(model.camera_coverage(), 4),
        "camera_unseen_m2": round(model.camera_unseen_m2(), 2),  # drivable floor the camera has not seen
        "mapped_free_m2": round(float(model.grid.free().sum()) * model.grid.geometry.resolution ** 2, 2),
        "objects": [{"class": o.cls, "number": o.number, "x": round(o.x, 3), "y": round(o.y, 3),
                     "found_at_s": round(o.found_at or 0.0, 2), "sightings": o.sightings}
                    for o in model.found_objects()],
        "unreached": [{"x": round(u.x, 2), "y": round(u.y, 2), "area_m2": round(u.area_m2, 2), "kind": u.kind,
                       "why": u.why} for u in unreached],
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


def map_image(model: WorldModel, scale: int = 4, title: str = "", unreached: Sequence[Unreached] = ()
              ) -> np.ndarray:
    """A BGR picture of the grid (north up, cropped to what was observed plus half a metre) with tiles in
    blue, drivable floor the camera has not seen in yellow, the path, each object labelled, the unreached
    regions ringed; ``title`` above, a 1 m scale bar in the corner and a legend below."""
    g = model.grid.geometry
    data = model.grid.to_int8().astype(int)
    gray = np.where(data < 0, UNKNOWN_BGR[0], 255 - data * 255 // 100).astype(np.uint8)
    image = cv2.cvtColor(gray, cv2.COLOR_GRAY2BGR)
    camera_unseen = model.camera_unseen_mask()
    image[camera_unseen] = CAMERA_UNSEEN_BGR
    image[model.keepout.mask()] = TILE_BGR
    rows, cols = _observed_window(model.grid.observed, margin=int(round(0.5 / g.resolution)))
    image = image[rows, cols]
    row0, col0, height = rows.start, cols.start, rows.stop - rows.start
    image = cv2.resize(np.flipud(image), None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
    per_metre = scale / g.resolution

    def pixel(x: float, y: float):
        return (int(((x - g.origin_x) / g.resolution - col0) * scale),
                int((height - ((y - g.origin_y) / g.resolution - row0)) * scale))

    if len(model.path) > 1:
        cv2.polylines(image, [np.array([pixel(x, y) for x, y in model.path], np.int32)], False, PATH_BGR, 2)
    for region in unreached:
        radius = max(0.2, math.sqrt(max(region.area_m2, 0.0) / math.pi))
        cv2.circle(image, pixel(region.x, region.y), int(radius * per_metre), UNREACHED_BGR, 2, cv2.LINE_AA)
    for obj in model.found_objects():
        centre = pixel(obj.x, obj.y)
        cv2.circle(image, centre, 3 * scale, COLORS_BGR.get(obj.cls, (0, 0, 0)), -1)
        cv2.putText(image, f"{obj.cls} {obj.number}", (centre[0] + 4 * scale, centre[1]), FONT, 0.5, (0, 0, 0), 1,
                    cv2.LINE_AA)
    _scale_bar(image, per_metre)
    legend = _legend(image.shape[1], bool(unreached), bool(camera_unseen.any()))
    return np.vstack([_text_band(image.shape[1], title), image, legend])


def _observed_window(observed: np.ndarray, margin: int) -> Tuple[slice, slice]:
    """Row and column slices of the grid round its observed cells, ``margin`` cells wider (all if none)."""
    rows, cols = np.nonzero(observed)
    if rows.size == 0:
        return slice(0, observed.shape[0]), slice(0, observed.shape[1])
    return (slice(max(0, rows.min() - margin), min(observed.shape[0], rows.max() + margin + 1)),
            slice(max(0, cols.min() - margin), min(observed.shape[1], cols.max() + margin + 1)))


def _scale_bar(image: np.ndarray, per_metre: float) -> None:
    """A 1 m bar with its label in the bottom-left corner, in place."""
    height = image.shape[0]
    x0, y = 10, height - 12
    cv2.rectangle(image, (x0 - 4, y - 20), (x0 + int(per_metre) + 4, y + 6), (255, 255, 255), -1)
    cv2.line(image, (x0, y), (x0 + int(per_metre), y), (0, 0, 0), 3)
    cv2.putText(image, "1 m", (x0, y - 6), FONT, 0.45, (0, 0, 0), 1, cv2.LINE_AA)


def _text_band(width: int, text: str, height: int = 26) -> np.ndarray:
    band = np.full((height, width, 3), 255, np.uint8)
    (text_width, _), _ = cv2.getTextSize(text, FONT, 0.5, 1)
    size = 0.5 * min(1.0, (width - 12) / max(text_width, 1))  # shrunk to fit a small map
    cv2.putText(band, text, (6, height - 8), FONT, size, (0, 0, 0), 1, cv2.LINE_AA)
    return band


def _legend(width: int, with_unreached: bool, with_camera_unseen: bool = False, row_height: int = 22,
            item_width: int = 120) -> np.ndarray:
    """Swatches and names of what the map shows, in as many rows as the width needs."""
    items: List[Tuple[str, str, Tuple[int, int, int]]] = [
        ("line", "path", PATH_BGR), ("square", "blue tile", TILE_BGR), ("disc", "red object", COLORS_BGR["red"]),
        ("disc", "green object", COLORS_BGR["green"]), ("square", "unknown", UNKNOWN_BGR)]
    if with_camera_unseen:
        items.append(("square", "camera unseen", CAMERA_UNSEEN_BGR))
    if with_unreached:
        items.append(("ring", "unreached", UNREACHED_BGR))
    per_row = max(1, width // item_width)
    rows = -(-len(items) // per_row)
    band = np.full((rows * row_height, width, 3), 255, np.uint8)
    for index, (shape, name, colour) in enumerate(items):
        x, y = 6 + (index % per_row) * item_width, (index // per_row) * row_height + row_height // 2
        if shape == "line":
            cv2.line(band, (x, y), (x + 16, y), colour, 2)
        elif shape == "square":
            cv2.rectangle(band, (x, y - 6), (x + 12, y + 6), colour, -1)
        else:
            cv2.circle(band, (x + 7, y), 6, colour, -1 if shape == "disc" else 2, cv2.LINE_AA)
        cv2.putText(band, name, (x + 22, y + 5), FONT, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    return band


def report_title(data: Dict[str, Any]) -> str:
    """One line on how the mission ended: reason, time, objects found."""
    found = ", ".join(f"{o['class']} {o['number']}" for o in data["objects"]) or "none"
    return f"{data['finished'] or 'under way'} after {data['elapsed_s']:.0f} s: " \
           f"{len(data['objects'])} objects found ({found})"


def write_report(model: WorldModel, path: Path, reason: Optional[str], elapsed: float,
                 returned_home: Optional[bool] = None, errors: Optional[Dict[str, Any]] = None,
                 unreached: Sequence[Unreached] = ()) -> Dict[str, Any]:
    """Write the JSON report, its PNG and the grid (map_server files ``<stem>_map.yaml/.pgm``) beside it,
    each atomically; returns the report."""
    data = report_data(model, reason, elapsed, returned_home, errors, unreached)
    write_atomic(path, _report_json(data))
    save_map(trinary_map(model), path.parent, f"{path.stem}_map")
    ok, png = cv2.imencode(".png", map_image(model, title=report_title(data), unreached=unreached))
    if ok:
        write_atomic(path.with_suffix(".png"), png.tobytes())
    return data

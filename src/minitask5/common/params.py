"""Declared node parameters: type, default, unit, range and meaning, validated in one place.

Each node lists its ``~private`` parameters as :class:`ParamSpec` rows. The ROS layer reads
them through :func:`read_params` with a getter (``rospy.get_param``); the same rows feed the
the tables of docs/ros_api.md (``tools/param_table.py``) and are checked against config/*.yaml by the tests.
No ROS imports.
"""
from __future__ import annotations

import difflib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple

import yaml


class ParamError(ValueError):
    """A parameter has the wrong type or lies outside its range; the message names ``~name``."""


@dataclass(frozen=True)
class ParamSpec:
    """One ``~name`` parameter: Python type, default, unit (``-`` if none), limits or choices, meaning.

    ``live`` parameters may also be changed on a running node (dynamic_reconfigure).
    """

    name: str
    kind: type
    default: Any
    unit: str
    doc: str
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    choices: Optional[Tuple[Any, ...]] = None
    live: bool = False

    def validate(self, value: Any, source: str = "") -> Any:
        """``value`` converted to this parameter's type, or a :class:`ParamError` naming it."""
        where = f"{source}: " if source else ""
        label = f"{where}parameter ~{self.name}"
        value = self._convert(value, label)
        if self.kind in (int, float):
            if not math.isfinite(value):
                raise ParamError(f"{label}: must be finite, got {value}")
            if self.minimum is not None and value < self.minimum:
                raise ParamError(f"{label}: must be >= {self.minimum} {self.unit}, got {value}")
            if self.maximum is not None and value > self.maximum:
                raise ParamError(f"{label}: must be <= {self.maximum} {self.unit}, got {value}")
        if self.choices is not None and value not in self.choices:
            raise ParamError(f"{label}: must be one of {', '.join(map(str, self.choices))}, got {value!r}")
        return value

    def _convert(self, value: Any, label: str) -> Any:
        if self.kind is bool:
            if isinstance(value, bool):
                return value
            raise ParamError(f"{label}: must be true or false, got {type(value).__name__} {value!r}")
        if self.kind in (int, float):
            is_number = isinstance(value, (int, float)) and not isinstance(value, bool)
            if not is_number or (self.kind is int and not float(value).is_integer()):
                raise ParamError(f"{label}: must be {'an integer' if self.kind is int else 'a number'}, "
                                 f"got {type(value).__name__} {value!r}")
            return self.kind(value)
        if self.kind is list:
            if isinstance(value, (list, tuple)):
                return list(value)
            raise ParamError(f"{label}: must be a list, got {type(value).__name__} {value!r}")
        if self.kind is str:
            if isinstance(value, str):
                return value
            if isinstance(value, bool) and self.choices is not None and {"true", "false"} <= set(self.choices):
                return "true" if value else "false"  # YAML and roslaunch read a bare true/false as a bool
            raise ParamError(f"{label}: must be a string, got {type(value).__name__} {value!r}")
        return value


Getter = Callable[[str, Any], Any]


def read_params(specs: Sequence[ParamSpec], getter: Getter, source: str = "",
                present: Optional[Iterable[str]] = None, extra: Iterable[str] = ()) -> Dict[str, Any]:
    """Every parameter of ``specs`` read through ``getter("~name", default)`` and validated.

    ``present`` (the names set in the node's private namespace) are checked too: one that is not a
    parameter of the node (a typo in a YAML file, a key from another node) is refused, with the
    nearest real name suggested; ``extra`` names are the node's own bookkeeping and allowed.
    """
    names = [spec.name for spec in specs]
    for name in sorted(set(present or ()) - set(names) - set(extra)):
        close = difflib.get_close_matches(name, names, n=1)
        hint = f"; did you mean ~{close[0]}?" if close else ""
        where = f" of {source}" if source else ""
        raise ParamError(f"~{name} is not a parameter{where}{hint} (the node's parameters are in docs/ros_api.md)")
    return {spec.name: spec.validate(getter(f"~{spec.name}", spec.default), source) for spec in specs}


def check_yaml_defaults(specs: Sequence[ParamSpec], yaml_path: Path) -> List[str]:
    """Differences between ``specs`` and a config YAML of ``name: default`` lines (empty when they agree)."""
    data = yaml.safe_load(Path(yaml_path).read_text(encoding="utf-8")) or {}
    problems = []
    names = {s.name for s in specs}
    for spec in specs:
        if spec.name not in data:
            problems.append(f"{yaml_path}: missing {spec.name}")
        elif data[spec.name] != spec.default:
            problems.append(f"{yaml_path}: {spec.name} is {data[spec.name]!r}, default is {spec.default!r}")
    problems += [f"{yaml_path}: {name} is not a parameter" for name in data if name not in names]
    return problems


def markdown_table(specs: Iterable[ParamSpec]) -> str:
    """A markdown table of ``specs``: name, type, unit, default, meaning."""
    rows = ["| parameter | type | unit | default | meaning |", "|---|---|---|---|---|"]
    for spec in specs:
        dumped = yaml.safe_dump(spec.default, default_flow_style=True).strip()
        default = "`" + (dumped[:-3] if dumped.endswith("...") else dumped).strip() + "`"
        limits = ""
        if spec.choices:
            limits = f" One of {', '.join(map(str, spec.choices))}."
        elif spec.minimum is not None or spec.maximum is not None:
            low = spec.minimum if spec.minimum is not None else "-inf"
            high = spec.maximum if spec.maximum is not None else "inf"
            limits = f" Range [{low}, {high}]."
        live = " Live (dynamic_reconfigure)." if spec.live else ""
        rows.append(f"| `~{spec.name}` | {spec.kind.__name__} | {spec.unit} | {default} | {spec.doc}{limits}{live} |")
    return "\n".join(rows)

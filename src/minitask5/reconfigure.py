"""Live parameters as dynamic_reconfigure expects them, built from the nodes' ParamSpec rows.

dynamic_reconfigure's server takes a "config type": the module that its ``.cfg`` generator
writes at build time (a description tree plus defaults, limits, levels and types per name).
Building the same data from the ParamSpecs keeps one declaration per parameter and needs no
generated code. No ROS imports.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Dict, List, Sequence

from minitask5.common.params import ParamSpec

_TYPES = {int: ("int", "int"), float: ("double", "double"), bool: ("bool", "bool"), str: ("str", "std::string")}
_INT_LIMITS = (-2 ** 31, 2 ** 31 - 1)


@dataclass(frozen=True)
class ConfigType:
    """What ``dynamic_reconfigure.server.Server`` reads from a generated config module."""

    config_description: Dict[str, Any]
    defaults: Dict[str, Any] = field(default_factory=dict)
    min: Dict[str, Any] = field(default_factory=dict)
    max: Dict[str, Any] = field(default_factory=dict)
    level: Dict[str, int] = field(default_factory=dict)
    type: Dict[str, str] = field(default_factory=dict)
    all_level: int = 0


def _limits(spec: ParamSpec):
    if spec.kind is bool:
        return False, True
    if spec.kind is str:
        return "", ""
    low, high = (_INT_LIMITS if spec.kind is int else (-float("inf"), float("inf")))
    return (spec.kind(spec.minimum) if spec.minimum is not None else low,
            spec.kind(spec.maximum) if spec.maximum is not None else high)


def _describe(spec: ParamSpec, value: Any) -> Dict[str, Any]:
    kind, ctype = _TYPES[spec.kind]
    low, high = _limits(spec)
    edit = ""
    if spec.choices:
        edit = repr({"enum": [{"name": str(c), "type": kind, "value": c, "description": str(c), "srcline": 0,
                               "srcfile": "", "ctype": ctype, "cconsttype": f"const {ctype}"} for c in spec.choices],
                     "enum_description": spec.doc})
    unit = f" [{spec.unit}]" if spec.unit != "-" else ""
    return {"name": spec.name, "type": kind, "default": value, "level": 1, "description": spec.doc + unit,
            "min": low, "max": high, "srcline": 0, "srcfile": "", "edit_method": edit, "ctype": ctype,
            "cconsttype": f"const {ctype}"}


def live_specs(specs: Sequence[ParamSpec]) -> List[ParamSpec]:
    return [spec for spec in specs if spec.live]


def config_type(specs: Sequence[ParamSpec], values: Dict[str, Any]) -> ConfigType:
    """The config type of the ``live`` specs, with the node's current ``values`` as defaults."""
    parameters = [_describe(spec, values.get(spec.name, spec.default)) for spec in live_specs(specs)]
    description = {"name": "Default", "type": "", "state": True, "cstate": "true", "id": 0, "parent": 0,
                   "parameters": parameters, "groups": [], "srcline": 0, "srcfile": "", "class": "DEFAULT",
                   "parentclass": "", "parentname": "Default", "field": "default", "upper": "DEFAULT",
                   "lower": "groups"}
    by_name = {param["name"]: param for param in parameters}
    return ConfigType(description,
                      defaults={n: p["default"] for n, p in by_name.items()},
                      min={n: p["min"] for n, p in by_name.items()},
                      max={n: p["max"] for n, p in by_name.items()},
                      level={n: p["level"] for n, p in by_name.items()},
                      type={n: p["type"] for n, p in by_name.items()},
                      all_level=1 if parameters else 0)


def changed_values(specs: Sequence[ParamSpec], current: Dict[str, Any], requested: Dict[str, Any]
                   ) -> Dict[str, Any]:
    """The live parameters whose requested value differs from ``current``, validated (ParamError names one)."""
    changes = {}
    for spec in live_specs(specs):
        if spec.name in requested:
            value = spec.validate(requested[spec.name], "dynamic_reconfigure")
            if value != current.get(spec.name):
                changes[spec.name] = value
    return changes

#!/usr/bin/python3
"""Print README parameter tables, or write config YAML defaults, from the nodes' ParamSpecs.

    tools/param_table.py table sim     # markdown table for the README
    tools/param_table.py yaml sim      # config/sim.yaml content
"""
import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from minitask5.params import markdown_table  # noqa: E402
from minitask5.sim.settings import SIM_PARAMS  # noqa: E402

NODES = {"sim": SIM_PARAMS}


def main() -> int:
    if len(sys.argv) != 3 or sys.argv[1] not in ("table", "yaml") or sys.argv[2] not in NODES:
        print(__doc__, file=sys.stderr)
        return 2
    specs = NODES[sys.argv[2]]
    if sys.argv[1] == "table":
        print(markdown_table(specs))
    else:
        for spec in specs:
            print(f"# {spec.doc} [{spec.unit}]")
            print(yaml.safe_dump({spec.name: spec.default}, default_flow_style=False).strip())
    return 0


if __name__ == "__main__":
    sys.exit(main())

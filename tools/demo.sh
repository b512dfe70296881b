#!/usr/bin/env bash
# The main job until the simulator and explorer land: export the training world's map and print
# what it holds. Replaced by a full mission in the embedded simulator (issue 3, issue 6).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck disable=SC1091
source "$repo/tools/env.sh"
out="$repo/out/demo"
mkdir -p "$out"
echo "[demo] rasterising world comp4034_training into a map_server map in $out"
rosrun minitask5 world_to_map comp4034_training "$out"

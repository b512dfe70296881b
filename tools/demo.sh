#!/usr/bin/env bash
# The main job: the whole search mission on the COMP4034 training world in the embedded simulator
# (sim + navigator + explorer), headless, sim time as fast as the nodes keep up. Prints each find,
# the final report and where it was written, then exits.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck disable=SC1091
source "$repo/tools/env.sh"
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port"
out="$repo/out/demo"
mkdir -p "$out"
echo "[demo] mission on comp4034_training: simulator + navigator + explorer, as fast as they keep up"
echo "[demo] starting a roscore on port $port and the three nodes (a few seconds)"
SECONDS=0
roslaunch -p "$port" minitask5 mission.launch report_path:="$out/report.json" stats_path:="$out/sim_stats.json" 2>&1 \
  | grep --line-buffered -E "explorer: (Found|mission (started|over)|[0-9]+ s, camera coverage)|^  (red|green) object|^  (report|no objects)|\[(ERROR|FATAL)\]|sim: ([0-9]|world)|navigator: serving" \
  || true
echo "[demo] done in $SECONDS s of wall time; report: $out/report.json, map: $out/report.png, sim: $out/sim_stats.json"

#!/usr/bin/env bash
# The main job until the explorer lands (issue 6): the embedded simulator on the COMP4034 training
# world, headless and faster than real time, with a short reactive drive that prints what the
# laser and camera saw and what the simulator counted.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck disable=SC1091
source "$repo/tools/env.sh"
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port"
echo "[demo] simulator + demo_drive on comp4034_training (40 s of sim time, as fast as possible)"
SECONDS=0
roslaunch -p "$port" minitask5 demo_drive.launch 2>&1 | grep --line-buffered -E '^\[demo_drive\]|\[(FATAL|ERROR)\]|sim: ' || true
echo "[demo] done in $SECONDS s of wall time"

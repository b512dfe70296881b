#!/usr/bin/env bash
# Ray, the optional extra of 'evaluate --ray' and 'tune --ray', for Debian 12, whose system Python takes no pip
# installs: a venv .ws/ray-venv that also sees the system's packages (ROS, OpenCV, numpy, Optuna) with Ray in it.
# Idempotent: made again only when the Ray version below changes. Prints the venv's python on success.
#   tools/ray_venv.sh && .ws/ray-venv/bin/python scripts/evaluate --ray --engine inprocess ...
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv="$repo/.ws/ray-venv"
want="ray==2.61.0"
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$venv/.ray" 2>/dev/null)" != "$want" ]; then
  rm -rf "$venv"
  mkdir -p "$(dirname "$venv")"
  /usr/bin/python3 -m venv --system-site-packages "$venv" >&2
  # pip's notes about this machine's unused local index folders are noise here
  "$venv/bin/pip" install -q --disable-pip-version-check "$want" 2> >(grep -v '^WARNING: Location' >&2)
  echo "$want" > "$venv/.ray"
fi
echo "$venv/bin/python"

#!/usr/bin/env bash
# The Noetic-version tier: the unit tier under Python 3.8 with Ubuntu 20.04's numpy, OpenCV, SciPy and
# PyYAML (tools/noetic-requirements.txt), in a virtual environment .ws/noetic-venv made from the
# machine's Python 3.8 (pyenv's where present). Tests that need a ROS module are skipped there, naming
# it; vermin checks that no file needs a Python newer than 3.8. Without a Python 3.8 it says why it did
# not run and exits 0. The venv is made again only when the requirements change.
set -uo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv="$repo/.ws/noetic-venv"
requirements="$repo/tools/noetic-requirements.txt"
say() { printf '[noetic] %s\n' "$*"; }

find_python38() {
  local candidate root
  if command -v pyenv >/dev/null 2>&1 && root=$(pyenv root 2>/dev/null); then
    for candidate in "$root"/versions/3.8*/bin/python3.8; do
      [ -x "$candidate" ] && { echo "$candidate"; return 0; }
    done
  fi
  for candidate in /usr/bin/python3.8 /usr/local/bin/python3.8; do
    [ -x "$candidate" ] && { echo "$candidate"; return 0; }
  done
  return 1
}

if ! python38=$(find_python38); then
  say "NOT RUN: no Python 3.8 on this machine (looked for pyenv's versions/3.8*, /usr/bin/python3.8,"
  say "/usr/local/bin/python3.8); install one (e.g. 'pyenv install 3.8') to check the core against Noetic's Python"
  exit 0
fi
stamp="$venv/.requirements"
if [ ! -x "$venv/bin/python" ] || ! cmp -s "$requirements" "$stamp"; then
  say "making $venv from $python38 ($("$python38" --version 2>&1))"
  rm -rf "$venv"
  mkdir -p "$(dirname "$venv")"
  # pip's notes about this machine's unused local index folders are noise here
  if ! "$python38" -m venv "$venv" || ! "$venv/bin/pip" install -q --disable-pip-version-check -r "$requirements" \
      2> >(grep -v -e '^WARNING: Location' -e 'DEPRECATION: PyYAML' >&2); then
    say "FAILED to make the venv from $requirements"
    rm -rf "$venv"
    exit 1
  fi
  cp "$requirements" "$stamp"
fi
cd "$repo"
say "$("$venv/bin/python" -c 'import sys, numpy, cv2, scipy, yaml; print("Python %s, numpy %s, OpenCV %s, SciPy %s, PyYAML %s" % (sys.version.split()[0], numpy.__version__, cv2.__version__, scipy.__version__, yaml.__version__))')"
say "vermin: no file may need a Python newer than 3.8"
if ! "$venv/bin/vermin" -q -t=3.8- --no-tips --violations src scripts tools/*.py test; then
  say "FAILED: vermin found code that needs a Python newer than 3.8 (above)"
  exit 1
fi
say "unit tier under Python 3.8 (tests that need ROS modules are skipped)"
MINITASK5_WITHOUT_ROS=1 "$venv/bin/python" -m pytest -q -p no:randomly -p no:cacheprovider -rs -n 2 --dist loadfile \
  test/unit "$@"

#!/usr/bin/env bash
# Idempotent set-up for Debian 12: installs the Debian packages in tools/debian-packages.txt that
# are missing (apt-get update once, only when something is missing), then creates and builds the
# catkin workspace .ws/ whose src/minitask5 links to this repository. Safe to run again: on a
# set-up machine it only rebuilds the workspace.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
ws="$repo/.ws"
export PYENV_VERSION=system
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"

say() { printf '[setup %s] %s\n' "$(date +%T)" "$*"; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"
  elif command -v sudo >/dev/null 2>&1; then sudo "$@"
  else say "need root for: $*"; exit 1
  fi
}

install_debian_packages() {
  local wanted missing=()
  wanted=$(sed -e 's/#.*//' -e '/^\s*$/d' "$repo/tools/debian-packages.txt")
  for pkg in $wanted; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$pkg")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    say "Debian packages: all $(echo "$wanted" | wc -w) present"
    return
  fi
  say "Debian packages: installing ${#missing[@]} missing: ${missing[*]}"
  as_root env DEBIAN_FRONTEND=noninteractive apt-get update -q
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

# .ws/src/minitask5 is a folder of links to the repository's top-level entries rather than one
# link to the repository itself: the repository holds .ws, and a single link would make a loop
# that rosrun's 'find -L' walks into (it then sees every script several times).
link_package() {
  local pkg="$ws/src/minitask5" entry name
  if [ -L "$pkg" ]; then rm "$pkg"; fi
  mkdir -p "$pkg"
  for entry in "$pkg"/* "$pkg"/.[!.]*; do
    if [ -L "$entry" ] && [ ! -e "$entry" ]; then rm "$entry"; fi
  done
  for entry in "$repo"/* "$repo"/.[!.]*; do
    name=$(basename "$entry")
    case "$name" in .ws|.git|'.[!.]*'|'*') continue ;; esac
    [ -e "$pkg/$name" ] || ln -s "$entry" "$pkg/$name"
  done
}

build_workspace() {
  link_package
  cd "$ws"
  say "catkin workspace: building $ws with /usr/bin/python3"
  local log="$ws/catkin_make.log"
  if ! catkin_make -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON >"$log" 2>&1; then
    tail -n 40 "$log"
    say "catkin_make failed: full log in $log"
    exit 1
  fi
  say "catkin workspace: built; run 'source $ws/devel/setup.bash' to use it"
}

install_debian_packages
build_workspace

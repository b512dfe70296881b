#!/usr/bin/env bash
# The import contracts of setup.cfg ([importlinter]: the layers, the explorer blind to the simulator and the
# evaluator, the core without ROS), checked by import-linter from PyPI (not packaged for Debian 12) in a
# virtual environment .ws/lint-venv made from Debian's python3; made again only when
# tools/lint-requirements.txt changes. import-linter reads the sources; it imports nothing of the package.
set -uo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv="$repo/.ws/lint-venv"
requirements="$repo/tools/lint-requirements.txt"
say() { printf '[lint-imports] %s\n' "$*"; }

stamp="$venv/.requirements"
if [ ! -x "$venv/bin/lint-imports" ] || ! cmp -s "$requirements" "$stamp"; then
  say "making $venv ($(cat "$requirements"))"
  rm -rf "$venv"
  mkdir -p "$(dirname "$venv")"
  if ! /usr/bin/python3 -m venv "$venv" || ! "$venv/bin/pip" install -q --disable-pip-version-check -r "$requirements" \
      2> >(grep -v -e '^WARNING: Location' >&2); then
    say "FAILED to make the venv from $requirements"
    rm -rf "$venv"
    exit 1
  fi
  cp "$requirements" "$stamp"
fi
cd "$repo"
PYTHONPATH="$repo/src" "$venv/bin/lint-imports" --config "$repo/setup.cfg" --no-cache

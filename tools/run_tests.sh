#!/usr/bin/env bash
# Every test tier, in order: lint (flake8, catkin_lint, the import contracts), the Noetic-version unit tier,
# rostest through catkin (checked with catkin_test_results, since 'catkin_make run_tests' exits 0 on failures), then pytest's unit and
# launch-level tiers last, so that the closing line is pytest's summary. Exits non-zero when any
# tier fails. Expects 'tools/setup.sh' to have run (make test does it).
set -uo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# shellcheck disable=SC1091
source "$repo/tools/env.sh"
cd "$repo"
failed=()

say() { printf '[test %s] %s\n' "$(date +%T)" "$*"; }

say "lint: flake8"
if ! flake8 src test scripts/* tools/*.py; then failed+=(flake8); fi

say "lint: catkin_lint"
if ! catkin_lint -W2 --strict --quiet "$repo/.ws/src/minitask5" 2> >(grep -v -e rosdep -e 'unknown dependencies' >&2); then
  failed+=(catkin_lint)
fi

say "lint: import contracts (tools/lint_imports.sh)"
if ! bash "$repo/tools/lint_imports.sh"; then failed+=(lint-imports); fi

say "noetic: the unit tier under Python 3.8 and Ubuntu 20.04's library versions (tools/test_noetic.sh)"
if ! bash "$repo/tools/test_noetic.sh"; then failed+=(test-noetic); fi

say "rostest: catkin_make run_tests (log in .ws/run_tests.log)"
rm -rf "$repo/.ws/build/test_results"
(cd "$repo/.ws" && catkin_make run_tests -DPYTHON_EXECUTABLE=/usr/bin/python3 >"$repo/.ws/run_tests.log" 2>&1) \
  || failed+=("catkin_make run_tests")
if ! catkin_test_results --verbose "$repo/.ws/build/test_results"; then
  failed+=(rostest)
  grep -h -B2 -A20 -e '<failure' -e '<error' "$repo"/.ws/build/test_results/minitask5/*.xml 2>/dev/null | head -60
fi

if [ ${#failed[@]} -gt 0 ]; then
  say "FAILED before pytest: ${failed[*]}"
fi
say "pytest: unit and launch-level tiers, two test files at a time (pytest-xdist; each worker starts a roscore of its own)"
/usr/bin/python3 -m pytest -q -rs -p no:randomly -n 2 --dist loadfile --durations=12 "$@"
status=$?
if [ $status -eq 5 ]; then status=1; fi  # no tests collected is a failure, not a pass
if [ ${#failed[@]} -gt 0 ] && [ $status -eq 0 ]; then status=1; fi
exit $status

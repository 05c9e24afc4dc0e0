#!/usr/bin/env bash
# Builds, runs every gtest and rostest, prints each suite's result, and ends with one line
# `tests: N passed, M failed` counted from the result files. Exits non-zero when any test failed,
# errored, or none ran.
set -uo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$ROOT/scripts/build.sh" && "$ROOT/scripts/build.sh" tests || { echo "tests: 0 passed, 1 failed"; exit 1; }
source "$ROOT/scripts/env.sh"
RESULTS="$ROOT/.ws/build/test_results"
rm -rf "$RESULTS"
cd "$ROOT/.ws"
echo "test.sh: running gtests and rostests"
catkin_make run_tests -j1 > "$ROOT/.ws/test.log" 2>&1
/usr/bin/python3 "$ROOT/scripts/count_results.py" "$RESULTS" || { echo "(full log: $ROOT/.ws/test.log)"; exit 1; }

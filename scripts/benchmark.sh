#!/usr/bin/env bash
# The benchmark of docs/benchmark.md in one command: one `bench` process per shipped scene,
# JOBS of them at a time (a scene's runs do not depend on the other scenes, so this gives the
# same runs as one process over all scenes), then `bench --merge` into docs/benchmark/ and
# docs/benchmark.md. Run it on an otherwise idle machine: the times are wall-clock.
# Usage: scripts/benchmark.sh [--jobs N] [--runs N] [--calibration-runs N] [--out DIR]
#                             [--report FILE] [SCENARIO.yaml ...]
#   defaults: --jobs = the number of cores, --runs 20, --calibration-runs 3,
#             --out docs/benchmark, --report docs/benchmark.md, every config/scenarios/*.yaml
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BIN="$ROOT/.ws/devel/lib/humanoid_mldof"
JOBS=$(nproc)
RUNS=20
CAL=3
OUT=docs/benchmark
REPORT=docs/benchmark.md
SCENES=()
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) JOBS=$2; shift 2 ;;
    --runs) RUNS=$2; shift 2 ;;
    --calibration-runs) CAL=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --report) REPORT=$2; shift 2 ;;
    -h|--help) sed -n 2,9p "$0"; exit 0 ;;
    -*) echo "benchmark.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) SCENES+=("$1"); shift ;;
  esac
done
[ -x "$BIN/bench" ] || { echo "benchmark.sh: no $BIN/bench; run scripts/build.sh first" >&2; exit 1; }
cd "$ROOT"
[ ${#SCENES[@]} -gt 0 ] || SCENES=(config/scenarios/*.yaml)
PARTS=$(mktemp -d /tmp/humanoid_bench.XXXXXX)
echo "benchmark.sh: ${#SCENES[@]} scenes, $JOBS at a time, --runs $RUNS --calibration-runs $CAL; parts in $PARTS"
dirs=()
failed=0
for scene in "${SCENES[@]}"; do
  name=$(basename "$scene" .yaml)
  dirs+=("$PARTS/$name/")
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n || failed=1; done
  echo "benchmark.sh: $(date -u +%H:%M:%S) start $name"
  "$BIN/bench" --runs "$RUNS" --calibration-runs "$CAL" --out "$PARTS/$name" \
    --report "$PARTS/$name/benchmark.md" "$scene" > "$PARTS/$name.log" 2>&1 &
done
while [ "$(jobs -rp | wc -l)" -gt 0 ]; do wait -n || failed=1; done
if [ "$failed" -ne 0 ]; then
  echo "benchmark.sh: a bench process failed; its log is in $PARTS/*.log" >&2
  exit 1
fi
"$BIN/bench" --merge "${dirs[@]}" --out "$OUT" --report "$REPORT"
echo "benchmark.sh: $(date -u +%H:%M:%S) wrote $OUT and $REPORT"

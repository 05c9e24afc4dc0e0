#!/usr/bin/env bash
# The large-map table of README "Collision checking": pillar floors from 10 x 10 m to 100 x 100 m
# at 0.02 m (scripts/gen_pillar_scene.py, seed 1, the same central 10 x 10 m in every map),
# each row one bench_maps process (so its peak RSS is the scene's), then the ingestion of a
# 60 x 40 m octomap_server-like floor at 0.05 m.
# usage: bash scripts/bench_maps.sh [SEEDS]   (planning seeds per scene, default 5)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
tool="$here/.ws/devel/lib/humanoid_mldof/bench_maps"
[ -x "$tool" ] || { echo "bench_maps: build first (bash scripts/build.sh)" >&2; exit 1; }
seeds="${1:-5}"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
header=--header
for spec in "10 12" "45 250" "60 100" "60 300" "100 300" "100 600"; do
  set -- $spec
  f="$dir/pillars_$1_$2.yaml"
  python3 "$here/scripts/gen_pillar_scene.py" --size "$1" "$1" --pillars "$2" --seed 1 -o "$f"
  (cd "$here" && "$tool" --scenario "$f" --seeds "$seeds" $header)
  header=
done
echo
(cd "$here" && "$tool" --ingest --header)

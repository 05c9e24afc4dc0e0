#!/usr/bin/env bash
# The pictures of docs/walks/: the paper scene's plan (tree path grey, post-processed walk black)
# and the footsteps of its walk before (the tree's own inputs, shortcut: false) and after the
# post-processing; a doorway scene's walk from above with the sole rectangles.
# Usage: scripts/walk_pictures.sh [SEED]   (after scripts/build.sh; default seed 1)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BIN="$ROOT/.ws/devel/lib/humanoid_mldof"
SEED=${1:-1}
OUT="$ROOT/docs/walks"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$OUT"
cd "$ROOT"
sed 's/^shortcut: true/shortcut: false/' config/planner.yaml > "$TMP/tree_inputs.yaml"
grep -q '^shortcut: false' "$TMP/tree_inputs.yaml"
paper=config/scenarios/paper_table1.yaml
"$BIN/plan" --scenario $paper --seed "$SEED" --png "$OUT/paper_plan.png" > /dev/null
"$BIN/plan" --scenario $paper --seed "$SEED" --json > "$TMP/paper.json"
"$BIN/plan" --scenario $paper --seed "$SEED" --config "$TMP/tree_inputs.yaml" --json > "$TMP/paper_tree.json"
"$BIN/walk" --plan-json "$TMP/paper.json" --scenario $paper --png "$OUT/paper_walk_after.png" | tail -1
"$BIN/walk" --plan-json "$TMP/paper_tree.json" --scenario $paper --png "$OUT/paper_walk_before.png" | tail -1
door=config/scenarios/furnished_doorway.yaml
"$BIN/plan" --scenario $door --seed "$SEED" --png "$OUT/furnished_doorway_plan.png" > /dev/null
"$BIN/plan" --scenario $door --seed "$SEED" --json > "$TMP/door.json"
"$BIN/walk" --plan-json "$TMP/door.json" --scenario $door --png "$OUT/furnished_doorway_walk.png" | tail -1
ls -1 "$OUT"

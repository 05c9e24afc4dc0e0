#!/usr/bin/env bash
# The main job: builds (installing what is missing), then runs the paper's scene end to end:
# the robot model, the map, the multi-level RRT plan (Fig. 9-style picture), the walk it makes
# (ZMP preview control, 200 Hz joint angles, checked frame by frame against the map).
# Usage: scripts/demo.sh [SCENARIO.yaml] [OUT_DIR]     (defaults: paper_table1, demo_out/)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SCENARIO=$(realpath "${1:-$ROOT/config/scenarios/paper_table1.yaml}")
OUT=$(realpath -m "${2:-$ROOT/demo_out}")
"$ROOT/scripts/build.sh"
source "$ROOT/scripts/env.sh"
mkdir -p "$OUT"
name=$(basename "$SCENARIO" .yaml)

echo "== 1. the robot model =="
rosrun humanoid_mldof model_info | tail -n 4

echo "== 2. the map: $SCENARIO =="
rosrun humanoid_mldof scenario_to_octomap "$SCENARIO" "$OUT/$name.bt" | grep -v "^Writing" || true

echo "== 3. the multi-level DOF RRT (multilevel-connect, seed 1) =="
rosrun humanoid_mldof plan --scenario "$SCENARIO" --planner multilevel-connect --seed 1 \
  --png "$OUT/$name-plan.png" --json > "$OUT/$name-plan.json"
/usr/bin/python3 - "$OUT/$name-plan.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
if not d["solved"]:
    sys.exit("plan failed: %s" % d["error"])
waist = [c for c in d["commands"] if c["type"] == "waist"]
print("solved in %.1f ms: %d nodes, %d collision checks, %d previews, %d level switches" %
      (d["time_s"] * 1e3, d["nodes"], d["collision_checks"], d["preview_checks"], d["level_switches"]))
print("path %.2f m, %d commands (%d waist-height changes), lowest waist %.3f m" %
      (d["path_length_m"], len(d["commands"]), len(waist), min(s["z"] for s in d["path"])))
PY

echo "== 4. the walk (footsteps -> ZMP preview control -> joint angles every 5 ms) =="
rosrun humanoid_mldof walk --plan-json "$OUT/$name-plan.json" --scenario "$SCENARIO" \
  --png "$OUT/$name-walk.png" --csv "$OUT/$name-walk.csv" --json > "$OUT/$name-walk.json"
/usr/bin/python3 - "$OUT/$name-walk.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print("%d steps, %.1f s of walking (%d frames) generated in %.0f ms" %
      (d["steps"], d["duration_s"], d["frames"], d["generation_time_s"] * 1e3))
print("ZMP tracking error max %.1f mm; multibody ZMP margin min %.1f mm; joint-limit violations %d;"
      " joint velocity <= %.0f%% of the limits" %
      (d["max_zmp_tracking_error_m"] * 1e3, d["min_zmp_support_margin_m"] * 1e3,
       d["joint_limit_violations"], d["max_joint_velocity_ratio"] * 100))
print("executed motion vs the map: %s" %
      ("collision-free" if d["collision"] is None else "COLLIDES: %s" % d["collision"]))
PY
echo "== outputs in $OUT =="
ls -1 "$OUT"
echo "The node suite: roslaunch humanoid_mldof planner.launch rviz:=true, then"
echo '  rosservice call /planner_node/plan_to_goal "{goal: {x: 3.5, y: 1.0, theta: -1.5708}, seed: 1}"'

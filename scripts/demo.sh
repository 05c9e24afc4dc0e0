#!/usr/bin/env bash
# The main job: builds (installing what is missing), then runs the node suite on the paper's
# scene as a robot runs it, headless: demo.launch (map_publisher, planner_node, walking_node,
# robot_state_publisher), the goal sent through planner_node's walk_to action, progress while
# walking, a summary. Writes demo_out/: the tree and walk pictures, a rosbag of joint_states and
# tf, an rviz screenshot (Xvfb, config/demo.rviz), the logs.
# Usage: scripts/demo.sh [--scenario FILE] [--rviz] [--offline] [--out DIR]
#   --rviz     also open rviz on the desktop ($DISPLAY)
#   --offline  the offline pipeline only (model, map, plan + picture, walk + picture, checks)
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
SCENARIO=$ROOT/config/scenarios/paper_table1.yaml
OUT=$ROOT/demo_out
RVIZ=0
OFFLINE=0
while [ $# -gt 0 ]; do
  case "$1" in
    --scenario) SCENARIO=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --rviz) RVIZ=1; shift ;;
    --offline) OFFLINE=1; shift ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *.yaml) SCENARIO=$1; shift ;;  # the old positional form
    *) echo "demo.sh: unknown argument '$1' (--scenario FILE, --rviz, --offline, --out DIR)" >&2
       exit 2 ;;
  esac
done
SCENARIO=$(realpath "$SCENARIO")
OUT=$(realpath -m "$OUT")
"$ROOT/scripts/build.sh"
source "$ROOT/scripts/env.sh"
mkdir -p "$OUT"
name=$(basename "$SCENARIO" .yaml)
# The scene's start [m, m, rad] and goal [m, m, deg].
read -r SX SY STH GX GY GTH < <(/usr/bin/python3 - "$SCENARIO" <<'PY'
import sys, yaml
d = yaml.safe_load(open(sys.argv[1]))
s, g = d.get("start", {}), d.get("goal", {})
import math
print(s.get("x", 0), s.get("y", 0), math.radians(s.get("theta_deg", 0)), g.get("x", 0),
      g.get("y", 0), g.get("theta_deg", 0))
PY
)

offline_pictures() {  # the tree and walk pictures of the same plan (same scene, planner, seed)
  rosrun humanoid_mldof plan --scenario "$SCENARIO" --planner multilevel-connect --seed 1 \
    --png "$OUT/$name-plan.png" --json > "$OUT/$name-plan.json"
  rosrun humanoid_mldof walk --plan-json "$OUT/$name-plan.json" --scenario "$SCENARIO" \
    --png "$OUT/$name-walk.png" --csv "$OUT/$name-walk.csv" --json > "$OUT/$name-walk.json"
}

if [ "$OFFLINE" = 1 ]; then
  echo "== 1. the robot model =="
  rosrun humanoid_mldof model_info | tail -n 4
  echo "== 2. the map: $SCENARIO =="
  rosrun humanoid_mldof scenario_to_octomap "$SCENARIO" "$OUT/$name.bt" | grep -v "^Writing" || true
  echo "== 3. the multi-level DOF RRT (multilevel-connect, seed 1), 4. the walk =="
  offline_pictures
  /usr/bin/python3 - "$OUT/$name-plan.json" "$OUT/$name-walk.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
if not d["solved"]:
    sys.exit("plan failed: %s" % d["error"])
waist = [c for c in d["commands"] if c["type"] == "waist"]
print("solved in %.1f ms: %d nodes, %d collision checks, %d previews, %d level switches" %
      (d["time_s"] * 1e3, d["nodes"], d["collision_checks"], d["preview_checks"], d["level_switches"]))
print("path %.2f m, %d commands (%d waist-height changes), lowest waist %.3f m" %
      (d["path_length_m"], len(d["commands"]), len(waist), min(s["z"] for s in d["path"])))
d = json.load(open(sys.argv[2]))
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
  exit 0
fi

# ---- the node suite --------------------------------------------------------------------------
# A master of its own (not the rostests' port), logs in demo_out/.
export ROS_MASTER_URI=http://localhost:${DEMO_ROS_PORT:-11611}
export ROS_LOG_DIR="$OUT/ros_log"
pids=()
# Last started first, each gone before the next is stopped: rviz before the Xvfb it draws on
# (with its X server gone first it aborts on exit).
cleanup() {
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    local p=${pids[$i]}
    kill -INT "$p" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null || true
  done
}
trap cleanup EXIT
rm -f "$OUT"/*.bag "$OUT"/rviz.png

echo "== 1. demo.launch: map_publisher, planner_node, walking_node, robot_state_publisher =="
roslaunch humanoid_mldof demo.launch scenario:="$SCENARIO" rviz:=false \
  start_x:="$SX" start_y:="$SY" start_theta:="$STH" > "$OUT/launch.log" 2>&1 &
pids+=($!)
for _ in $(seq 300); do
  rostopic list 2>/dev/null | grep -q "^/planner_node/walk_to/goal$" && break
  sleep 0.2
done
rostopic list 2>/dev/null | grep -q "^/planner_node/walk_to/goal$" ||
  { tail -n 30 "$OUT/launch.log"; echo "demo.sh: the nodes did not come up"; exit 1; }
grep -E "ready|map_publisher:" "$OUT/launch.log" | sed 's/^\[ INFO\] \[[0-9.]*\]: /  /' || true

rosbag record -q -O "$OUT/walk.bag" /joint_states /tf /tf_static /walk_state > "$OUT/rosbag.log" 2>&1 &
pids+=($!)

# rviz under Xvfb (or on the desktop with --rviz) for the screenshot.
SHOT=""
if [ "$RVIZ" = 1 ] && [ -n "${DISPLAY:-}" ]; then
  rviz -d "$ROOT/config/demo.rviz" > "$OUT/rviz.log" 2>&1 &
  pids+=($!)
  SHOT=$DISPLAY
elif command -v Xvfb > /dev/null; then
  Xvfb :57 -screen 0 1100x800x24 -nolisten tcp > "$OUT/xvfb.log" 2>&1 &
  pids+=($!)
  sleep 1
  DISPLAY=:57 LIBGL_ALWAYS_SOFTWARE=1 rviz -d "$ROOT/config/demo.rviz" > "$OUT/rviz.log" 2>&1 &
  pids+=($!)
  SHOT=:57
else
  echo "demo.sh: no Xvfb (apt-get install xvfb): no rviz screenshot"
fi
sleep 2

echo "== 2. the goal through planner_node's walk_to action =="
echo "  goal ($GX, $GY, $GTH deg) in frame map; the same with the plan-only service:"
echo "  rosservice call /planner_node/plan_to_goal \"{goal: {x: $GX, y: $GY, theta: $(/usr/bin/python3 -c "import math; print(round(math.radians($GTH), 4))")}, seed: 1, time_limit: 5.0, execute: true}\""
status=0
/usr/bin/python3 "$ROOT/scripts/walk_to_client.py" "$GX" "$GY" "$GTH" --frame map --seed 1 \
  --time-limit 5 --json "$OUT/summary.json" || status=$?

if [ -n "$SHOT" ] && command -v import > /dev/null; then
  sleep 2
  DISPLAY=$SHOT import -window root "$OUT/rviz.png" 2> /dev/null && echo "  rviz screenshot: $OUT/rviz.png"
fi

echo "== 3. the tree and walk pictures of the same plan (offline tools, same scene and seed) =="
offline_pictures
/usr/bin/python3 - "$OUT/$name-plan.json" "$OUT/summary.json" <<'PY'
import json, sys
d, s = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
print("  offline plan: %d nodes, %d commands (the node's: %d nodes, %d commands)" %
      (d["nodes"], len(d["commands"]), s["nodes"], s["commands"]))
PY
cleanup
trap - EXIT
echo "== outputs in $OUT =="
ls -1 "$OUT" | grep -v ros_log
exit $status

#!/usr/bin/env bash
# The main job: builds (installing what is missing), then runs the demo.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$ROOT/scripts/build.sh"
source "$ROOT/scripts/env.sh"
echo "== the robot model =="
rosrun humanoid_mldof model_info

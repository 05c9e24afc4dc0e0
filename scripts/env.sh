# Source after scripts/build.sh: a shell where rosrun / roslaunch / rostest humanoid_mldof work.
#   source scripts/env.sh
_hm_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# ROS's Python tools must run on Debian's python3 (the first python3 on PATH may lack catkin_pkg).
export PATH=/usr/bin:/bin:$PATH
if [ ! -f "$_hm_root/.ws/devel/setup.bash" ]; then
  echo "env.sh: no build yet; run scripts/build.sh first" >&2
  return 1 2>/dev/null || exit 1
fi
# ROS's setup files read unset variables: source them without nounset, then restore it.
case $- in *u*) _hm_u=1; set +u ;; *) _hm_u= ;; esac
source "$_hm_root/.ws/devel/setup.bash"
[ -n "$_hm_u" ] && set -u
unset _hm_u
export ROS_LOG_DIR="${ROS_LOG_DIR:-$_hm_root/.ws/log}"
unset _hm_root

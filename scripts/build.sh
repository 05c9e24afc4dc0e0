#!/usr/bin/env bash
# Installs the Debian packages that are missing (scripts/packages.txt), then builds the package
# in Release in the git-ignored catkin workspace .ws/ (the repository's entries linked into
# .ws/src/humanoid_mldof).
# Extra arguments go to catkin_make (e.g. `scripts/build.sh tests`).
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# catkin must run on Debian's python3, whatever python3 comes first on PATH.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

mapfile -t packages < <(grep -v '^\s*#' "$ROOT/scripts/packages.txt" | sed '/^\s*$/d')
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "build.sh: installing ${#missing[@]} missing packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

WS="$ROOT/.ws"
# The package in the workspace is a directory of links to the repository's entries, not a link
# to the repository itself: that would contain .ws again, and rosrun's `find -L` reports the loop.
PKG="$WS/src/humanoid_mldof"
[ -L "$PKG" ] && rm "$PKG"
mkdir -p "$PKG"
for e in "$ROOT"/* "$ROOT"/.clang-format; do
  [ -e "$e" ] && ln -sfn "$e" "$PKG/$(basename "$e")"
done
for e in "$PKG"/*; do [ -e "$e" ] || rm -f "$e"; done  # entries since removed
cd "$WS"
# ccache, when installed (not required), shares objects between several clones or worktrees.
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(dirname "$ROOT")}" CCACHE_NOHASHDIR=1
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
echo "build.sh: building in $WS (Release)"
catkin_make -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 "${launcher[@]}" \
  -j"$(nproc)" "$@" > "$WS/build.log" 2>&1 || { tail -n 60 "$WS/build.log"; echo "build.sh: build failed (full log: $WS/build.log)"; exit 1; }
# Our warnings: every compiler warning not in a system header (ccache makes our paths relative).
grep -E "warning:" "$WS/build.log" | grep -v -E "^/usr/" | sort -u || true
echo "build.sh: ok"

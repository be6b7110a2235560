#!/usr/bin/env bash
# Run the robot: install what is missing, build, then launch.
# Without a display (no $DISPLAY) rviz is left out and everything else runs headless.
# Extra arguments go to roslaunch (e.g. rviz:=false).
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"
bash "$WS/ci/install_deps.sh"
bash "$WS/ci/build.sh"
ws_source
rviz=false
if [ -n "${DISPLAY:-}" ]; then
  rviz=true
else
  echo "run: no DISPLAY, starting without rviz (set DISPLAY, or use xvfb-run, to see the robot)"
fi
exec roslaunch quadruped_bringup sim.launch rviz:="$rviz" "$@"

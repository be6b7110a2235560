#!/usr/bin/env bash
# Run the robot: install what is missing, build, then launch.
# Without a display (no $DISPLAY) rviz is left out and everything else runs headless.
# It starts the simulated robot (sim.launch) with the scripted walking demo; extra arguments go to
# roslaunch and override those (e.g. demo:=false to stand and wait for /cmd_vel).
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
exec roslaunch quadruped_bringup sim.launch rviz:="$rviz" demo:=true "$@"

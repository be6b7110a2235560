#!/usr/bin/env bash
# Build the workspace with catkin_tools: Release, /usr/bin/python3, tests enabled.
# Extra arguments go to `catkin build` (e.g. a package name).
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$WS"
[ -d .catkin_tools ] || catkin init --workspace "$WS" > /dev/null
if [ -f /opt/ros/noetic/setup.bash ]; then
  catkin config --extend /opt/ros/noetic > /dev/null
fi
catkin config --cmake-args -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON > /dev/null
jobs="${BUILD_JOBS:-$(nproc)}"
catkin build --no-status --no-notify --summarize -j "$jobs" -p "$jobs" "$@"

#!/usr/bin/env bash
# Install what the workspace needs and is missing. Idempotent: does nothing when all is there.
#   Debian 12: apt by package name (ci/debian-packages.txt).
#   Ubuntu 20.04 + ROS Noetic (/opt/ros/noetic): rosdep from the package.xml files.
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/env.sh"

. /etc/os-release
if [ "${ID}" = "debian" ] && [ "${VERSION_ID%%.*}" -ge 12 ]; then
  mapfile -t wanted < <(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$WS/ci/debian-packages.txt")
  missing=()
  for p in "${wanted[@]}"; do
    status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
    [ "$status" = "install ok installed" ] || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "install_deps: all ${#wanted[@]} Debian packages present"
    exit 0
  fi
  echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
elif [ "${ID}" = "ubuntu" ] && [ -d /opt/ros/noetic ]; then
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends python3-rosdep python3-catkin-tools \
    catkin-lint clang-format xvfb
  [ -f /etc/ros/rosdep/sources.list.d/20-default.list ] || $SUDO rosdep init
  rosdep update
  set +u
  . /opt/ros/noetic/setup.bash
  set -u
  rosdep install --from-paths "$WS/src" --ignore-src -y -r
else
  echo "install_deps: unsupported system ${PRETTY_NAME:-unknown}: need Debian 12, or Ubuntu 20.04 with ROS Noetic" >&2
  exit 1
fi

# Sourced by every ci/ script: a clean, reproducible environment.
# PATH is reset so that /usr/bin/python3 is the interpreter catkin and rostest see (a pyenv or
# virtualenv python3 first on PATH breaks them; docs/architecture.md, ROS 1 on Debian 12).
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
unset PYTHONPATH PYTHONHOME VIRTUAL_ENV PYENV_VERSION PYENV_ROOT CONDA_PREFIX
unset CMAKE_PREFIX_PATH ROS_PACKAGE_PATH LD_LIBRARY_PATH PKG_CONFIG_PATH ROS_MASTER_URI
export LC_ALL=C.UTF-8
export DEBIAN_FRONTEND=noninteractive
WS="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export WS
# Keep ROS logs inside the workspace (ignored by git) so that runs do not write to $HOME.
export ROS_HOME="${ROS_HOME:-$WS/logs/ros}"
export ROS_LOG_DIR="${ROS_LOG_DIR:-$ROS_HOME/log}"
mkdir -p "$ROS_LOG_DIR"
if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
export SUDO

# Source the workspace overlay (only it: on Debian ROS lives in /usr, there is no /opt/ros).
ws_source()
{
  if [ -f /opt/ros/noetic/setup.bash ]; then
    set +u
    # shellcheck disable=SC1091
    . /opt/ros/noetic/setup.bash
  fi
  set +u
  # shellcheck disable=SC1091
  . "$WS/devel/setup.bash"
  set -u
}

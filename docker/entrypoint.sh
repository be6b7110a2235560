#!/usr/bin/env bash
# Source the workspace, then run the command (default: ci/run.sh).
set -e
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
# shellcheck disable=SC1091
. /ws/devel/setup.bash
exec "$@"

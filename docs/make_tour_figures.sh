#!/usr/bin/env bash
# Regenerates the README tour's figures in docs/img/ with the project's own tools:
#   1. one simulated assist trial (run_trial: sim.launch assist:=true, the walker human model pulling the handle at
#      0.10, 0.15 then 0.05 m/s, fixed seed), recorded by record.launch in its own master from its t = 0 state;
#   2. rosrun quadruped_trials analyze_trial on the bag: a selection of its plots and metrics;
#   3. rviz screenshots of the bag replayed by replay.launch on a virtual X server (Xvfb, Mesa software GL).
# Usage (after bash ci/build.sh): bash docs/make_tour_figures.sh [WORKDIR]   (default logs/tour, not committed)
#   TOUR_PORT (11471): the ROS master's port of the replay (step 3), so that it does not meet another master.
#   TOUR_SCREENSHOTS=0 skips step 3.
# Debian packages it needs beyond ci/debian-packages.txt (CI does not run this script):
#   xvfb (Xvfb), imagemagick (import), libgl1-mesa-dri (software OpenGL for rviz), python3-pil.
# The simulator runs in lockstep at real_time_factor 1: about 30 s of simulated time, 1-2 min of wall time.
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/../ci/env.sh"
ws_source
cd "$WS"
work="${1:-$WS/logs/tour}"
port="${TOUR_PORT:-11471}"
img="$WS/docs/img"
mkdir -p "$work" "$img"
work="$(cd "$work" && pwd)"
export ROS_MASTER_URI="http://localhost:$port"
export ROS_HOME="$work/ros" ROS_LOG_DIR="$work/ros/log"
mkdir -p "$ROS_LOG_DIR"

pids=()
stop_group()  # pid: SIGINT to its process group (roslaunch shuts down cleanly, the bag is closed), then TERM
{
  local pid="$1" i
  kill -INT -- "-$pid" 2> /dev/null || return 0
  for i in $(seq 1 150); do
    kill -0 "$pid" 2> /dev/null || return 0
    sleep 0.1
  done
  kill -TERM -- "-$pid" 2> /dev/null || true
  wait "$pid" 2> /dev/null || true
}
cleanup()
{
  local i
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do stop_group "${pids[i]}"; done
  pids=()
}
trap cleanup EXIT
start_group()  # logfile command...: runs the command in its own process group, appends its pid to pids
{
  local log="$1"
  shift
  setsid "$@" > "$log" 2>&1 &
  pids+=("$!")
}
wait_sim_time()  # T [LIMIT]: until /clock reaches T s (sim time), at most LIMIT (600) s of wall time
{
  for _ in $(seq 1 300); do
    rostopic list > /dev/null 2>&1 && break
    sleep 0.2
  done
  python3 - "$1" "${2:-600}" << 'EOF'
import sys, time
import rospy
from rosgraph_msgs.msg import Clock
target, deadline, now = float(sys.argv[1]), time.time() + float(sys.argv[2]), [0.0]
rospy.init_node("tour_wait_clock", anonymous=True, disable_signals=True)
rospy.Subscriber("/clock", Clock, lambda m: now.__setitem__(0, m.clock.to_sec()))
while now[0] < target:
    if time.time() > deadline:
        sys.exit("tour: /clock did not reach %.1f s (at %.1f s)" % (target, now[0]))
    time.sleep(0.2)
EOF
}

echo "tour: trial in $work"
rm -rf "$work/trial" "$work"/rviz_*.png
# The trial runner (quadruped_trials run_trial: its own master, the simulator held while the recorder connects, then
# /sim/reset) records the trial from its t = 0 state: the same figures every run. The walker starts at t = 8 s and
# steps its speed at 14 s and 20 s; the trial ends at 27 s (stand-up 1.5 s + 1 s standing + 24.5 s).
rosrun quadruped_trials run_trial --out "$work/trial" --profile '[[24.5, 0, 0, 0]]' --settle 5.5 \
  --param assist=true --param drive=none --param sim_node/physics/seed=1 --param sim_node/human/mode=walker \
  --param sim_node/human/profile=steps --param sim_node/human/start_time=8.0 \
  --param 'sim_node/human/step_times=[8.0, 14.0, 20.0]' --param 'sim_node/human/step_speeds=[0.10, 0.15, 0.05]' \
  --time-limit 600 > "$work/run_trial.log" 2>&1 || { echo "tour: the trial failed (see $work/run_trial.log)"; exit 1; }
bag="$work/trial/trial.bag"
test -s "$bag" || { echo "tour: no bag (see $work/trial/launch.log)"; exit 1; }

rm -rf "$work/analysis"
rosrun quadruped_trials analyze_trial "$bag" --out "$work/analysis" --leg fr

if [ "${TOUR_SCREENSHOTS:-1}" != 0 ]; then
  display=":${TOUR_DISPLAY:-71}"
  start_group "$work/xvfb.log" Xvfb "$display" -screen 0 1280x800x24 -nolisten tcp
  sleep 2
  # Replay at half speed from 6 s into the bag; capture at 17 s and 26 s of sim time (the bag's stamps and clock).
  start_group "$work/replay.log" env DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 \
    roslaunch -p "$port" quadruped_bringup replay.launch bag:="$bag" rate:=0.5 start:=6
  n=0
  for t in 17.0 26.0; do
    wait_sim_time "$t" 120
    n=$((n + 1))
    import -display "$display" -window root -crop 1200x800+0+0 +repage "$work/rviz_$n.png"
  done
  cleanup
fi

# Copy a selection into docs/img: plots as 64-colour PNGs, screenshots at 3/4 size as 128-colour PNGs.
python3 - "$work" "$img" << 'EOF'
import json, os, sys
from PIL import Image
work, img = sys.argv[1], sys.argv[2]
files = {"speed.png": "tour_speed.png", "heading.png": "tour_heading.png", "force_speed.png": "tour_force_speed.png",
         "foot_fr.png": "tour_foot_fr.png", "gait_phases.png": "tour_gait_phases.png"}
for src, dst in files.items():
    Image.open(os.path.join(work, "analysis", src)).convert("RGB").quantize(64).save(os.path.join(img, dst),
                                                                                   optimize=True)
for n in (1, 2):
    src = os.path.join(work, "rviz_%d.png" % n)
    if os.path.exists(src):
        im = Image.open(src).convert("RGB")
        im = im.resize((im.width * 3 // 4, im.height * 3 // 4), Image.LANCZOS)
        im.quantize(128).save(os.path.join(img, "tour_rviz_%d.png" % n), optimize=True)
m = json.load(open(os.path.join(work, "analysis", "metrics.json")))
keys = ["mean_speed", "mean_cmd_vx", "speed_error_rel", "speed_tracking_rms", "heading_rms_deg",
        "heading_drift_deg_per_m", "force_mean", "force_ripple_rms", "cmd_ripple_rms", "falls", "control_rate",
        "unanswered_cycles", "missed_deadlines_reported"]
excerpt = {k: m["metrics"].get(k) for k in keys}
excerpt = {k: (round(v, 4) if isinstance(v, float) else v) for k, v in excerpt.items()}
with open(os.path.join(img, "tour_metrics.json"), "w") as f:
    json.dump({"window": m.get("window"), "metrics": excerpt}, f, indent=2)
    f.write("\n")
print(json.dumps(excerpt, indent=2))
EOF
ls -l "$img"

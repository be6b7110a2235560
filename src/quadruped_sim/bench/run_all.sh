#!/usr/bin/env bash
# Every simulator figure of the README in one run (on a quiet machine; ~2 min): the core's real-time
# factor, sim_node with all publishers free-running, and the whole lockstep loop with nodelets and with
# processes. Usage: bash bench/run_all.sh [seconds per launch, default 20]
set -euo pipefail
s="${1:-20}"
d=$(rospack find quadruped_description)
cfg=config:=$(rospack find quadruped_bringup)/config/sim.yaml
sim=sim_launch:=$(rospack find quadruped_bringup)/launch/sim.launch
echo "== core (sim_benchmark, 20 s of sim)"
rosrun quadruped_sim sim_benchmark "$d/urdf/quadruped.urdf" "$d/config/nominal_stance.yaml" 20
echo "== sim_node, all publishers, free-running (no controller)"
roslaunch quadruped_sim lockstep_benchmark.launch "$cfg" echo:=false seconds:="$s" 2>&1 | grep measure_rtf:
echo "== sim_node lockstep with echo_controller (two processes)"
roslaunch quadruped_sim lockstep_benchmark.launch "$cfg" echo:=true seconds:="$s" 2>&1 | grep measure_rtf:
echo "== whole loop, walking 0.1 m/s, nodelets (one process)"
roslaunch quadruped_sim loop_benchmark.launch "$sim" nodelet:=true seconds:="$s" 2>&1 | grep measure_rtf:
echo "== whole loop, walking 0.1 m/s, separate processes"
roslaunch quadruped_sim loop_benchmark.launch "$sim" nodelet:=false seconds:="$s" 2>&1 | grep measure_rtf:

#!/usr/bin/env bash
# A whole simulated scoop-grasp trial over two hosts: deployments/two-hosts.yaml with a
# perception host (segmenter, selector) and a robot host (simulator and its camera,
# planner, controller, gripper, task) in two network namespaces made here, joined by a
# veth pair; each runs 'ssg run FILE --host NAME'. Every depth frame (2.6 MB) and every
# lock-step acknowledgement crosses the veth. Checks that the trial succeeds, that the
# veth carried the traffic, and that DDS used only the interfaces the file names: each
# namespace has a decoy interface with an address and the default route, whose packet
# counter must not move. The namespaces are deleted at the end, whatever happens.
# Exit 77 (skipped) without root or ip netns.
set -euo pipefail
build_dir=$1
src_dir=$2
ssg="$build_dir/bin/ssg"
. "$src_dir/tests/network/netns_helpers.sh"

netns_require
per="ssgdep-per-$$"; rob="ssgdep-rob-$$"
log=$(mktemp -d)
netns_cleanup_add "rm -rf '$log'"
netns_pair "$per" "$rob" veth-per veth-rob 10.231.79.1 10.231.79.2
# The decoy: a veth pair inside each namespace, one end with an address and the
# default route (what unconfigured Cyclone would pick), both ends counted.
for ns in "$per" "$rob"; do
  ip -n "$ns" link add ssgdecoy type veth peer name ssgdecoy2
  ip -n "$ns" addr add 10.231.80.1/24 dev ssgdecoy
  ip -n "$ns" link set ssgdecoy up
  ip -n "$ns" link set ssgdecoy2 up
  ip -n "$ns" route add default via 10.231.80.2 dev ssgdecoy
done
stat() { ip netns exec "$1" cat "/sys/class/net/$2/statistics/$3"; }
decoy_tx() {
  echo $(( $(stat "$per" ssgdecoy tx_packets) + $(stat "$per" ssgdecoy2 tx_packets) \
         + $(stat "$rob" ssgdecoy tx_packets) + $(stat "$rob" ssgdecoy2 tx_packets) ))
}

# The shipped file, with a trial recorder on the robot host (wall clock, not a lock-step
# participant): the verdict as a JSON line.
file="$log/two-hosts.yaml"
# (its cell path is relative to the deployment: made absolute for the copy)
{ sed "s|^cell: \.\./data/cells/|cell: $src_dir/data/cells/|" "$src_dir/deployments/two-hosts.yaml"; cat; } \
  > "$file" <<YAML
  - name: recorder
    host: robot_pc
    components:
      - name: recorder
        plugin: ssg.util.trial_recorder
        parameters: {object: cbox, out_file: $log/trial.jsonl}
YAML

decoy_before=$(decoy_tx)
veth_before=$(stat "$per" veth-per rx_bytes)
cd "$src_dir"   # the deployment's data paths are relative to the repository root
domain=180
start=$(date +%s%N)
# The robot host first: the simulator waits (start_timeout_s) for the perception host.
ip netns exec "$rob" timeout -s KILL 150 "$ssg" run "$file" --host robot_pc --domain $domain \
  > "$log/robot.log" 2>&1 &
robot=$!
netns_cleanup_add "kill -9 $robot 2> /dev/null"
sleep 1
ip netns exec "$per" timeout -s KILL 150 "$ssg" run "$file" --host perception_pc --domain $domain \
  > "$log/perception.log" 2>&1 &
perception=$!
netns_cleanup_add "kill -9 $perception 2> /dev/null"
rc_robot=0
wait $robot || rc_robot=$?
wall=$(( ($(date +%s%N) - start) / 1000000 ))
# The perception host runs until stopped; SIGTERM stops it cleanly (exit code 143).
kill -TERM $perception 2> /dev/null || true
rc_perception=0
wait $perception || rc_perception=$?
echo "--- perception_pc"; tail -n 40 "$log/perception.log"
echo "--- robot_pc"; tail -n 60 "$log/robot.log"

decoy_after=$(decoy_tx)
veth_after=$(stat "$per" veth-per rx_bytes)
echo "robot_pc exit code $rc_robot, perception_pc $rc_perception (stopped by SIGTERM), ${wall} ms wall"
echo "veth-per received $((veth_after - veth_before)) bytes; decoy interfaces sent $((decoy_after - decoy_before)) packet(s)"
grep -h "real-time factor" "$log/robot.log" || true

[ -s "$log/trial.jsonl" ] || { echo "FAIL: no trial record"; exit 1; }
record=$(tail -n 1 "$log/trial.jsonl")
echo "trial: $record" | cut -c1-400
echo "$record" | grep -q '"outcome": true, "success": true' || { echo "FAIL: the trial did not succeed"; exit 1; }
[ $rc_robot -eq 0 ] || { echo "FAIL: robot_pc exit code $rc_robot (0 = the grasp succeeded)"; exit 1; }
[ $rc_perception -eq 143 ] || { echo "FAIL: perception_pc exit code $rc_perception, expected 143 (SIGTERM)"; exit 1; }
# Every frame crossed: four 2.6 MB frames at least (the task asks for one every 0.25 s
# while it looks).
[ $((veth_after - veth_before)) -gt 10000000 ] || { echo "FAIL: the depth frames did not cross the veth"; exit 1; }
[ "$decoy_after" -eq "$decoy_before" ] || { echo "FAIL: DDS sent on an interface the deployment does not name"; exit 1; }
echo "two_hosts_sim_test: OK"

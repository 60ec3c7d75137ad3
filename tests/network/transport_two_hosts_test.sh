#!/usr/bin/env bash
# Two hosts: two network namespaces made here, joined by a veth pair, each running its
# half of deployments/transport_two_hosts.yaml with 'ssg run --host'. Every sample must
# cross. Exit 77 (skipped) without root or ip netns.
set -euo pipefail
build_dir=$1
src_dir=$2
ssg="$build_dir/bin/ssg"
file="$src_dir/deployments/transport_two_hosts.yaml"
. "$src_dir/tests/network/netns_helpers.sh"

netns_require
a="ssg-cam-$$"; b="ssg-arm-$$"
log=$(mktemp -d)
netns_cleanup_add "rm -rf '$log'"
netns_pair "$a" "$b" veth-cam veth-arm 10.231.78.1 10.231.78.2

ip netns exec "$b" timeout -s KILL 60 "$ssg" run "$file" --host arm_pc > "$log/arm.log" 2>&1 &
arm=$!
ip netns exec "$a" timeout -s KILL 60 "$ssg" run "$file" --host camera_pc > "$log/cam.log" 2>&1 &
cam=$!
rc_arm=0; rc_cam=0
wait $arm || rc_arm=$?
wait $cam || rc_cam=$?
echo "--- camera_pc"; cat "$log/cam.log"
echo "--- arm_pc"; cat "$log/arm.log"
[ $rc_arm -eq 0 ] && [ $rc_cam -eq 0 ] || { echo "FAIL: exit codes camera_pc=$rc_cam arm_pc=$rc_arm"; exit 1; }
grep -q "received 200/200 samples: 0 lost, 0 out of order, 0 duplicated, 0 corrupted" "$log/arm.log" \
  || { echo "FAIL: not every sample crossed"; exit 1; }
echo "transport_two_hosts_test: OK"

#!/usr/bin/env bash
# Two hosts: two network namespaces made here, joined by a veth pair, each running its
# half of deployments/two_hosts.yaml with 'ssg run --host'. Every sample must cross.
# Exit 77 (skipped) without root or ip netns.
set -euo pipefail
build_dir=$1
src_dir=$2
ssg="$build_dir/bin/ssg"
file="$src_dir/deployments/two_hosts.yaml"

if [ "$(id -u)" -ne 0 ] || ! command -v ip > /dev/null; then
  echo "SKIP: needs root and iproute2"; exit 77
fi
a="ssg-cam-$$"; b="ssg-arm-$$"
ip netns add "$a" 2> /dev/null || { echo "SKIP: cannot create a network namespace here"; exit 77; }
ip netns add "$b"
log=$(mktemp -d)
cleanup() { ip netns del "$a" 2> /dev/null || true; ip netns del "$b" 2> /dev/null || true; rm -rf "$log"; }
trap cleanup EXIT

ip link add veth-cam netns "$a" type veth peer name veth-arm netns "$b"
ip -n "$a" addr add 10.231.78.1/24 dev veth-cam
ip -n "$b" addr add 10.231.78.2/24 dev veth-arm
for ns in "$a" "$b"; do ip -n "$ns" link set lo up; done
ip -n "$a" link set veth-cam up
ip -n "$b" link set veth-arm up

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
echo "two_hosts_test: OK"

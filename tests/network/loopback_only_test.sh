#!/usr/bin/env bash
# Network safety: a deployment with the default configuration must send nothing on any
# interface but loopback. Inside a network namespace made here (never the machine's
# own network), a veth pair with addresses, multicast and a default route stands in for
# the external interface Cyclone would pick without our configuration. The transport
# demo runs in the namespace and its veth packet counters must not move. As a control
# that the counters do see DDS traffic, Cyclone's own ddsperf runs there once with no
# configuration, and must send on the veth.
# Exit 77 (skipped) without root or ip netns.
set -euo pipefail
build_dir=$1
src_dir=$2
ssg="$build_dir/bin/ssg"

if [ "$(id -u)" -ne 0 ] || ! command -v ip > /dev/null; then
  echo "SKIP: needs root and iproute2 to create a network namespace"; exit 77
fi
ns="ssg-net-$$"
if ! ip netns add "$ns" 2> /dev/null; then
  echo "SKIP: cannot create a network namespace here"; exit 77
fi
cleanup() { ip netns del "$ns" 2> /dev/null || true; }
trap cleanup EXIT

inns() { ip netns exec "$ns" "$@"; }
inns sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
inns ip link set lo up
inns ip link add vext type veth peer name vpeer
inns ip addr add 10.231.77.1/24 dev vext
inns ip addr add 10.231.77.2/24 dev vpeer
inns ip link set vext up
inns ip link set vpeer up
inns ip route add default via 10.231.77.2 dev vext

# Cyclone may pick either end of the pair as "the" external interface: count both.
tx() { echo $(( $(inns cat /sys/class/net/vext/statistics/tx_packets) + $(inns cat /sys/class/net/vpeer/statistics/tx_packets) )); }
lo_tx() { inns cat /sys/class/net/lo/statistics/tx_packets; }

before=$(tx); lo_before=$(lo_tx)
inns env -u CYCLONEDDS_URI timeout -s KILL 60 "$ssg" run "$src_dir/deployments/demo_two_process.yaml" > /tmp/ssg-net-$$.log 2>&1 \
  || { cat /tmp/ssg-net-$$.log; rm -f /tmp/ssg-net-$$.log; echo "FAIL: the demo did not run in the namespace"; exit 1; }
grep -q "received 300/300 samples: 0 lost" /tmp/ssg-net-$$.log || { cat /tmp/ssg-net-$$.log; rm -f /tmp/ssg-net-$$.log; echo "FAIL: demo incomplete"; exit 1; }
rm -f /tmp/ssg-net-$$.log
after=$(tx); lo_after=$(lo_tx)
echo "demo: veth tx packets $before -> $after, lo tx packets $lo_before -> $lo_after"
[ "$after" -eq "$before" ] || { echo "FAIL: the deployment sent $((after - before)) packet(s) on a non-loopback interface"; exit 1; }
[ "$lo_after" -gt "$lo_before" ] || { echo "FAIL: no traffic on loopback either: the check measured nothing"; exit 1; }

# Control: unconfigured Cyclone does send on the external interface (inside the namespace).
if command -v ddsperf > /dev/null; then
  before=$(tx)
  inns env -u CYCLONEDDS_URI timeout 2 ddsperf -D 1 pub > /dev/null 2>&1 || true
  after=$(tx)
  echo "control (unconfigured ddsperf): veth tx packets $before -> $after"
  [ "$after" -gt "$before" ] || { echo "FAIL: the control sent nothing: the check cannot see DDS traffic"; exit 1; }
fi
echo "loopback_only_test: OK"

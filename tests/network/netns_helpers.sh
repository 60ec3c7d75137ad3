# Helpers of the network tests (source this file): two network namespaces made by the
# test, joined by a veth pair, deleted when the test exits, however it exits.
#
#   netns_require             exit 77 (skipped) without root or iproute2
#   netns_pair A B IF_A IF_B ADDR_A ADDR_B
#                             namespaces A and B (unique names: add $$), IF_A in A with
#                             ADDR_A/24, IF_B in B with ADDR_B/24, lo up in both; exits
#                             77 if namespaces cannot be made here. Registers the cleanup.
#   netns_cleanup_add CMD     one more command for the exit trap (kill a run, rm a dir)

netns_require() {
  if [ "$(id -u)" -ne 0 ] || ! command -v ip > /dev/null; then
    echo "SKIP: needs root and iproute2"; exit 77
  fi
}

_netns_cleanup_cmds=()
_netns_names=()
_netns_cleanup() {
  local c ns
  for c in "${_netns_cleanup_cmds[@]}"; do eval "$c" || true; done
  for ns in "${_netns_names[@]}"; do ip netns del "$ns" 2> /dev/null || true; done
}
trap _netns_cleanup EXIT

netns_cleanup_add() { _netns_cleanup_cmds+=("$1"); }

netns_pair() {
  local a=$1 b=$2 if_a=$3 if_b=$4 addr_a=$5 addr_b=$6
  ip netns add "$a" 2> /dev/null || { echo "SKIP: cannot create a network namespace here"; exit 77; }
  _netns_names+=("$a")
  ip netns add "$b"
  _netns_names+=("$b")
  # No IPv6: its neighbour discovery would put packets on every interface by itself.
  local ns
  for ns in "$a" "$b"; do
    ip netns exec "$ns" sysctl -qw net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
  done
  ip link add "$if_a" netns "$a" type veth peer name "$if_b" netns "$b"
  ip -n "$a" addr add "$addr_a/24" dev "$if_a"
  ip -n "$b" addr add "$addr_b/24" dev "$if_b"
  ip -n "$a" link set lo up
  ip -n "$b" link set lo up
  ip -n "$a" link set "$if_a" up
  ip -n "$b" link set "$if_b" up
}

#!/usr/bin/env bash
# Local runs and tests stay on the machine. In a network namespace of its own, with one network card (a veth
# with an address and a default route) besides loopback, this test flies the small canyon through the five
# services (`skyshield up`, lockstep) with the default QoS profile and checks that the card's transmit
# counter did not move. Then, so that the test can fail, it runs a participant (`skyshield top`) with the same
# profile minus the loopback allow-list and the unicast discovery on loopback (so Fast DDS's default multicast
# discovery on every interface), which must send discovery traffic through the card.
# Needs root and iproute2; otherwise exits 77 (ctest: skipped).
# Usage: loopback_only_test.sh SKYSHIELD_EXECUTABLE SOURCE_DIR
set -euo pipefail
skyshield="$1"
source_dir="$2"
if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null; then
  echo "skipped: network namespaces need root and iproute2"
  exit 77
fi
ns="skyshield-lo-$$"
peer="skyshield-peer-$$"
work="$(mktemp -d)"
cleanup() {
  ip netns del "$ns" 2>/dev/null || true
  ip netns del "$peer" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
if ! ip netns add "$ns" 2>/dev/null || ! ip netns add "$peer" 2>/dev/null; then
  echo "skipped: cannot create network namespaces here"
  exit 77
fi
ip link add card0 netns "$ns" type veth peer name card1 netns "$peer"
# No IPv6 on the card: its own neighbour discovery would move the counter.
ip netns exec "$ns" sysctl -qw net.ipv6.conf.all.disable_ipv6=1
ip netns exec "$peer" sysctl -qw net.ipv6.conf.all.disable_ipv6=1
ip -n "$ns" link set lo up
ip -n "$ns" addr add 10.213.0.1/24 dev card0
ip -n "$ns" link set card0 up
ip -n "$peer" link set card1 up
ip -n "$ns" route add default via 10.213.0.2
sleep 0.5
tx() { ip netns exec "$ns" cat /sys/class/net/card0/statistics/tx_packets; }

# The namespace has a network of its own, so any domain id is free in it.
before=$(tx)
ip netns exec "$ns" "$skyshield" up --scenario "$source_dir/deploy/scenarios/canyon_small.textproto" \
  --domain 7 --log-dir "$work/logs" --timeout-s 300 > "$work/up.json"
after=$(tx)
echo "default profile, a whole flight through the five services: $((after - before)) packets through the card"
grep -q '"result":"flight_finished"' "$work/up.json" || { echo "FAIL: the flight did not finish:"; cat "$work/up.json"; exit 1; }
if [ "$after" -ne "$before" ]; then
  echo "FAIL: the default profile sent $((after - before)) packets beyond loopback"
  exit 1
fi

# The control: the same profile without the allow-list and the loopback discovery locators announces itself on the card.
sed -e '/<interfaceWhiteList>/d' -e '/<builtin>/,/<\/builtin>/d' "$source_dir/deploy/qos/default.xml" > "$work/no_allow_list.xml"
before=$(tx)
ip netns exec "$ns" "$skyshield" top --domain 7 --qos "$work/no_allow_list.xml" --duration-s 3 --plain > /dev/null
after=$(tx)
echo "without the allow-list, one participant for 3 s: $((after - before)) packets through the card"
if [ "$after" -le "$before" ]; then
  echo "FAIL: the control sent nothing through the card, so the check above proves nothing"
  exit 1
fi
echo "PASS"

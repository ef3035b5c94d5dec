#!/usr/bin/env bash
# The shield on another machine (README "Across machines"). Three network namespaces are three hosts on one
# bridge (in a fourth namespace, on a subnet of the test's own): the gateway with the recorder, the safety
# verifier, and the mission, predictor and policy. Each runs its part with `--services` and a host profile of
# `deploy/qos/make_profiles.sh host --interface IP` (UDP only on its own address: no shared memory, no
# data-sharing). Three variants: multicast discovery across the bridge, unicast discovery with the other hosts as
# peers (profiles with --peers) and DDS Security, and discovery through a Fast DDS discovery server on the
# gateway's host (`fastdds discovery`, profiles with --discovery-server). Each lockstep flight of
# the small canyon must give the same summary as the same flight on one host, and the verifier's host must have
# carried the traffic. Then in real time (50 Hz of wall clock, multicast discovery): the verifier's link cut for
# 2 s mid-flight (`ip link set eth0 down`) must give fail-safe steps, no collision, and shielded flight again
# after it (the fail-safe steps about the partition's length, not the rest of the flight). A delayed, lossy link
# (`tc netem`) is flown too where the kernel has netem; this machine's has not (the test says so), so there the
# loss alone is flown (nftables: 5 % of the verifier host's UDP packets dropped each way): no collision, fail-safe
# steps reported.
# The lockstep three-host flight with unicast discovery runs with DDS Security (`skyshield pki init` at the start,
# `--security` on every process), the one-host reference flight without, so the equal summaries also show that
# security changes no decision; every participant must have authenticated all five others (the services' logs).
# Security goes with unicast discovery: with multicast discovery too, Fast DDS 2.9.1 can leave a pair of
# participants that never authenticates (README "Security"). The discovery-server variant cannot be secured on
# 2.9.1, and the real-time flights (partition, loss, landing) run without security, so that their fail-safe
# counts measure the network alone.
# Needs root and iproute2; otherwise exits 77 (ctest: skipped).
# Usage: multi_host_test.sh SKYSHIELD_EXECUTABLE SOURCE_DIR
set -euo pipefail
skyshield="$1"
source_dir="$2"
source "$source_dir/tests/integration/service_logs.sh"
if [ "$(id -u)" -ne 0 ] || ! command -v ip >/dev/null; then
  echo "skipped: network namespaces need root and iproute2"
  exit 77
fi
scenario="$source_dir/deploy/scenarios/canyon_small.textproto"
id=$$
bridge_ns="skyshield-br-$id"
hosts=(gw verifier rest)
declare -A addr
work="$(mktemp -d)"
pids=()
server_pid=""
cleanup() {
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null || true
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  for h in "${hosts[@]}"; do ip netns del "skyshield-$h-$id" 2>/dev/null || true; done
  ip netns del "$bridge_ns" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
if ! ip netns add "$bridge_ns" 2>/dev/null; then
  echo "skipped: cannot create network namespaces here"
  exit 77
fi
ip netns exec "$bridge_ns" sysctl -qw net.ipv6.conf.all.disable_ipv6=1
ip -n "$bridge_ns" link add br0 type bridge mcast_snooping 0
ip -n "$bridge_ns" link set br0 up
i=0
for h in "${hosts[@]}"; do
  ns="skyshield-$h-$id"
  i=$((i + 1))
  ip netns add "$ns"
  ip netns exec "$ns" sysctl -qw net.ipv6.conf.all.disable_ipv6=1
  ip link add eth0 netns "$ns" type veth peer name "port$i" netns "$bridge_ns"
  ip -n "$bridge_ns" link set "port$i" master br0 up
  ip -n "$ns" link set lo up
  ip -n "$ns" addr add "10.215.0.$i/24" dev eth0
  ip -n "$ns" link set eth0 up
  ip -n "$ns" route add 224.0.0.0/4 dev eth0
  addr[$h]="10.215.0.$i"
done
sleep 0.5
in_ns() { local h="$1"; shift; ip netns exec "skyshield-$h-$id" "$@"; }
tx() { in_ns "$1" cat /sys/class/net/eth0/statistics/tx_packets; }

# DDS Security on every process of the three-host flights (README "Security"): one PKI for the whole test.
pki="$work/pki"
"$skyshield" pki init "$pki" > /dev/null
sec=(--security "$pki")

# The reference: the same flight on one host (the gateway's namespace, UDP on loopback only).
in_ns gw "$skyshield" fly --stack dds --scenario "$scenario" --domain 9 --qos udp_only --log-dir "$work/single" \
  > "$work/single.json" || { echo "FAIL: the one-host flight failed:"; cat "$work/single.json"; exit 1; }


# The other hosts' addresses, comma-separated (make_profiles.sh host --peers).
others_of() {
  local h="$1" o list=""
  for o in "${hosts[@]}"; do [ "$o" = "$h" ] || list+="${list:+,}${addr[$o]}"; done
  echo "$list"
}
# One three-host flight with the profiles given by make_profiles.sh's extra arguments ($2 ...); $1 names it.
# The extra argument --peers-are-the-others stands for --peers with each host's two others.
fly_three_hosts() {
  local name="$1"; shift
  for h in "${hosts[@]}"; do
    local args=("$@")
    [ "${args[0]:-}" = --peers-are-the-others ] && args=(--peers "$(others_of "$h")" "${args[@]:1}")
    bash "$source_dir/deploy/qos/make_profiles.sh" host --interface "${addr[$h]}" "${args[@]}" > "$work/$name-$h.xml"
  done
  local verifier_tx_before verifier_tx_after started finished
  verifier_tx_before=$(tx verifier)
  # Directly (not through a function), so that $! is the stack's own pid (ip netns exec execs it).
  ip netns exec "skyshield-verifier-$id" "$skyshield" up --scenario "$scenario" --domain 9 --qos "$work/$name-verifier.xml" \
    --services safety_verifier --log-dir "$work/$name-verifier" --timeout-s 600 "${sec[@]}" > "$work/$name-verifier.json" 2>/dev/null &
  pids+=($!)
  ip netns exec "skyshield-rest-$id" "$skyshield" up --scenario "$scenario" --domain 9 --qos "$work/$name-rest.xml" \
    --services mission,disturbance_predictor,policy --log-dir "$work/$name-rest" --timeout-s 600 "${sec[@]}" > "$work/$name-rest.json" 2>/dev/null &
  pids+=($!)
  started=$(date +%s.%N)
  in_ns gw "$skyshield" fly --stack dds --scenario "$scenario" --domain 9 --qos "$work/$name-gw.xml" --services drone_gateway \
    --log-dir "$work/$name-gw" "${sec[@]}" > "$work/$name.json" || {
      echo "FAIL ($name): the three-host flight failed:"; cat "$work/$name.json"; for f in "$work/$name-gw"/*.log; do echo "== $f"; tail -n 5 "$f"; done; exit 1; }
  finished=$(date +%s.%N)
  verifier_tx_after=$(tx verifier)
  # The other hosts' stacks run until stopped; SIGTERM is their clean stop.
  for pid in "${pids[@]}"; do kill -TERM "$pid"; done
  for pid in "${pids[@]}"; do
    wait "$pid" || { echo "FAIL ($name): a remote stack did not stop cleanly"; cat "$work/$name-verifier.json" "$work/$name-rest.json"; exit 1; }
  done
  pids=()
  for h in verifier rest; do
    grep -q '"result":"interrupted"' "$work/$name-$h.json" || { echo "FAIL ($name): the $h host's stack: $(cat "$work/$name-$h.json")"; exit 1; }
  done
  compare "$work/single.json" "$work/$name.json" "$name" || {
    print_service_logs "$work/single" "$work/$name-gw" "$work/$name-verifier" "$work/$name-rest"; exit 1; }
  if [ ${#sec[@]} -gt 0 ]; then
    # Six participants (five services and the recorder): each must have authenticated the five others.
    local log count
    for log in "$work/$name-gw"/*.log "$work/$name-verifier"/*.log "$work/$name-rest"/*.log; do
      count=$(grep -c "DDS peer authenticated" "$log" || true)
      if [ "$count" -lt 5 ]; then
        echo "FAIL ($name): $(basename "$log" .log) authenticated $count of its 5 peers:"; grep "DDS peer" "$log"; exit 1
      fi
    done
    echo "$name: every participant authenticated its 5 peers"
  fi
  echo "$name: the verifier's host sent $((verifier_tx_after - verifier_tx_before)) packets through its card; flight $(python3 -c "print(round($finished - $started, 1))") s"
  if [ $((verifier_tx_after - verifier_tx_before)) -lt 1000 ]; then
    echo "FAIL ($name): the verifier's host carried almost no traffic, so the flight did not cross hosts"
    exit 1
  fi
}

# Same summary, but for the timing figures and paths.
compare() {
  python3 - "$1" "$2" "$3" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
skip = {"log_dir", "recording", "wall_time_s", "steps_per_s", "loop_latency_ms_p50", "loop_latency_ms_p99",
        "gateway_round_trip_ms_p50", "gateway_round_trip_ms_p99", "verify_time_us_p50", "verify_time_us_p99"}
diff = {k: (a.get(k), b.get(k)) for k in sorted(set(a) | set(b)) if k not in skip and a.get(k) != b.get(k)}
for label, s in (("one host", a), (sys.argv[3], b)):
    print("%s: steps %s, safe %s, replaced %s, completed %s, collided %s, loop latency at the recorder p50/p99 "
          "%.2f/%.2f ms, gateway's own round trip %.2f/%.2f ms"
          % (label, s["steps"], s["safe"], s["replaced"], s["completed"], s["collided"], s["loop_latency_ms_p50"],
             s["loop_latency_ms_p99"], s["gateway_round_trip_ms_p50"], s["gateway_round_trip_ms_p99"]))
if diff:
    print("FAIL: the summaries differ:", diff)
    sys.exit(1)
PY
}

unset ROS_DISCOVERY_SERVER
fly_three_hosts secure_unicast --peers-are-the-others
sec=()
fly_three_hosts multicast
# The discovery server on the gateway's host (server id 0: the prefix make_profiles.sh's clients expect).
if ! command -v fast-discovery-server >/dev/null; then
  echo "FAIL: fast-discovery-server (Debian fastdds-tools) is not installed"
  exit 1
fi
# fast-discovery-server itself (the `fastdds discovery` wrapper would leave it running when stopped), with its
# own UDP-only profile (make_profiles.sh server).
# Without DDS Security: Fast DDS 2.9.1's discovery server does not work with it (README "Security").
sec=()
bash "$source_dir/deploy/qos/make_profiles.sh" server --interface "${addr[gw]}" --port 11811 > "$work/server.xml"
ip netns exec "skyshield-gw-$id" fast-discovery-server -x "$work/server.xml" > "$work/server.log" 2>&1 &
server_pid=$!
sleep 1
fly_three_hosts discovery_server --discovery-server "${addr[gw]}:11811"
kill -TERM "$server_pid"; wait "$server_pid" 2>/dev/null || true
server_pid=""
sec=()
# Real time: one three-host flight with the verifier's link cut for `cut_s` seconds `cut_after_s` seconds after the
# gateway's host started (0: no cut); prints the summary's fail-safe steps.
fly_real_time() {
  local name="$1" cut_after_s="$2" cut_s="$3"; shift 3
  for h in "${hosts[@]}"; do
    bash "$source_dir/deploy/qos/make_profiles.sh" host --interface "${addr[$h]}" "$@" > "$work/$name-$h.xml"
  done
  ip netns exec "skyshield-verifier-$id" "$skyshield" up --real-time --scenario "$scenario" --domain 9 \
    --qos "$work/$name-verifier.xml" --services safety_verifier --log-dir "$work/$name-verifier" --timeout-s 600 "${sec[@]}" \
    > "$work/$name-verifier.json" 2>/dev/null &
  pids+=($!)
  ip netns exec "skyshield-rest-$id" "$skyshield" up --real-time --scenario "$scenario" --domain 9 \
    --qos "$work/$name-rest.xml" --services mission,disturbance_predictor,policy --log-dir "$work/$name-rest" \
    --timeout-s 600 "${sec[@]}" > "$work/$name-rest.json" 2>/dev/null &
  pids+=($!)
  ip netns exec "skyshield-gw-$id" "$skyshield" fly --stack dds --real-time --scenario "$scenario" --domain 9 \
    --qos "$work/$name-gw.xml" --services drone_gateway --log-dir "$work/$name-gw" "${sec[@]}" > "$work/$name.json" &
  local fly_pid=$!
  if [ "$name" = real_time ]; then
    # An operator's view from the learner's host: `skyshield top` sees the drone's topics from across the bridge.
    sleep 6
    ip netns exec "skyshield-rest-$id" "$skyshield" top --domain 9 --qos "$work/$name-rest.xml" --duration-s 3 --plain "${sec[@]}" \
      > "$work/top.txt" 2>&1 || true
    grep -q "drones 1" "$work/top.txt" && grep -Eq "^ *state +[1-9]" "$work/top.txt" || {
      echo "FAIL (top): skyshield top on another host did not see the flight:"; tail -n 12 "$work/top.txt"; exit 1; }
    echo "top on the learner's host: $(grep -E '^ *state ' "$work/top.txt" | tail -n 1 | tr -s ' ')"
  fi
  if [ "$cut_s" != 0 ]; then
    sleep "$cut_after_s"
    ip -n "skyshield-verifier-$id" link set eth0 down
    sleep "$cut_s"
    ip -n "skyshield-verifier-$id" link set eth0 up
  fi
  wait "$fly_pid" || true
  for pid in "${pids[@]}"; do kill -TERM "$pid"; done
  for pid in "${pids[@]}"; do wait "$pid" || true; done
  pids=()
  python3 - "$work/$name.json" "$name" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print("%s: completed %s, collided %s, steps %s, fail-safe steps %s, commands %s, safe %s, loop latency at the recorder "
      "p50/p99 %.2f/%.2f ms, gateway's own round trip %.2f/%.2f ms"
      % (sys.argv[2], s["completed"], s["collided"], s["steps"], s["failsafe_steps"], s["commands"], s["safe"],
         s["loop_latency_ms_p50"], s["loop_latency_ms_p99"], s["gateway_round_trip_ms_p50"], s["gateway_round_trip_ms_p99"]))
if s["collided"] or (not s["completed"] and sys.argv[2] != "partition_land"):
    print("FAIL (%s): the flight did not complete without collision" % sys.argv[2])
    sys.exit(1)
PY
}
json_field() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }

fly_real_time real_time 0 0
baseline_failsafes=$(json_field "$work/real_time.json" failsafe_steps)
fly_real_time partition 8 1.5
partition_failsafes=$(json_field "$work/partition.json" failsafe_steps)
# 1.5 s at 50 Hz is 75 steps: at least most of them in fail-safe (the gateway acts once a command is late by its
# timeout), and shielded flight again afterwards: far fewer than the 700 steps left of the flight. (A cut of 2 s
# or more reaches the gateway's fail-safe time, and it lands: the next flight.)
if [ "$partition_failsafes" -lt $((baseline_failsafes + 60)) ] || [ "$partition_failsafes" -gt $((baseline_failsafes + 300)) ]; then
  echo "FAIL (partition): $partition_failsafes fail-safe steps against $baseline_failsafes without the cut"
  exit 1
fi
# A cut longer than the gateway's fail-safe time (2 s): it lands on its own, across the hosts as on one.
fly_real_time partition_land 8 4
landed="$(grep -o 'flight finished at step [0-9]*: .*' "$work/partition_land-gw/drone_gateway.log" | tail -n 1)"
echo "partition_land: $landed"
if ! grep -q 'landed after 100 fail-safe steps' <<< "$landed"; then
  echo "FAIL (partition_land): the gateway did not land after 2 s of fail-safe"
  exit 1
fi
if ip netns exec "skyshield-verifier-$id" tc qdisc add dev eth0 root netem delay 10ms 5ms loss 5% 2>/dev/null; then
  fly_real_time netem 0 0
  ip netns exec "skyshield-verifier-$id" tc qdisc del dev eth0 root
elif ! command -v nft > /dev/null; then
  echo "netem: not available in this kernel, and no nft for the loss alone: the lossy link is not flown here"
else
  echo "netem: not available in this kernel (tc: qdisc kind netem unknown); the delayed link is not flown here"
  # The loss alone, with nftables: 5 % of the verifier host's UDP packets dropped at random, each direction.
  ns="skyshield-verifier-$id"
  ip netns exec "$ns" nft add table inet skyshield_loss
  for hook in input output; do
    ip netns exec "$ns" nft add chain inet skyshield_loss "$hook" "{ type filter hook $hook priority 0 ; }"
    ip netns exec "$ns" nft add rule inet skyshield_loss "$hook" meta l4proto udp numgen random mod 100 '<' 5 drop
  done
  fly_real_time loss 0 0
  fly_real_time loss_lossy_link_profile 0 0 --lossy-link
  ip netns exec "$ns" nft delete table inet skyshield_loss
  echo "loss: $(json_field "$work/loss.json" failsafe_steps) fail-safe steps with 5 % loss each way on the verifier's link," \
       "$(json_field "$work/loss_lossy_link_profile.json" failsafe_steps) with the --lossy-link profiles"
fi
echo "PASS"

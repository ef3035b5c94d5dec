#!/usr/bin/env bash
# DDS Security against a forger (README "Security"). The small canyon flown in lockstep through the five services
# (`skyshield fly --stack dds`, DDS on loopback with the default profile), each flight on a DDS domain of its own
# (leased like the C++ tests' DomainLease: an flock on /tmp/skyshield-domains/<id>.lock, ids 100-199):
#   clean:    no security, no attacker: the reference decisions;
#   secure:   --security (a fresh `skyshield pki init`), no attacker: the same decisions;
#   attack:   no security, `forging_attacker` forges a full-tilt command(k) for each of the first 200 states it
#             sees: its commands are applied (the attacker sees its input in the next state) and the flight is not
#             the clean one (it usually crashes);
#   outsider: --security, the attacker without credentials: it sees no state, nothing forged is applied, the
#             decisions are the clean ones;
#   insider:  --security, the attacker with the policy's credentials: it reads state (it is authenticated), but gets
#             no DataWriter for `command` (access control), and the decisions are the clean ones;
#   impostor: a gateway alone, waiting for the verifier's readiness, and the attacker claiming on `health` that the
#             verifier is ready, from writers in the default partition, in its own health partition and in the
#             verifier's. Without security the gateway takes the claim and would fly without a verifier; with
#             --security and the policy's credentials the writers in the default and the verifier's partitions are
#             denied, the other one's reports are refused (dds::HealthReader), and the gateway waits out its
#             start-up timeout.
# Usage: security_test.sh SKYSHIELD_EXECUTABLE ATTACKER_EXECUTABLE SOURCE_DIR
set -euo pipefail
skyshield="$1"
attacker="$2"
source_dir="$3"
scenario="$source_dir/deploy/scenarios/canyon_small.textproto"
work="$(mktemp -d)"
attacker_pid=""
cleanup() {
  [ -n "$attacker_pid" ] && kill "$attacker_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

# Leases a free domain id into $domain (the lock lives as long as this shell).
source "$source_dir/tests/integration/lease_domain.sh"
source "$source_dir/tests/integration/service_logs.sh"

"$skyshield" pki init "$work/pki" > "$work/pki.json"

# One flight: $1 names it, the rest are extra options of `skyshield fly`. The summary goes to $work/$1.json.
fly() {
  local name="$1"; shift
  local started finished status=0
  started=$(date +%s.%N)
  "$skyshield" fly --stack dds --scenario "$scenario" --domain "$domain" --log-dir "$work/$name" "$@" \
    > "$work/$name.json" 2> "$work/$name.err" || status=$?
  finished=$(date +%s.%N)
  echo "$name: exit $status, $(python3 -c "print(round($finished - $started, 1))") s"
  if [ ! -s "$work/$name.json" ]; then
    echo "FAIL ($name): no summary:"; cat "$work/$name.err"; for f in "$work/$name"/*.log; do echo "== $f"; tail -n 5 "$f"; done
    exit 1
  fi
}
# Starts the attacker on $domain with extra options $@; its JSON summary goes to $work/$name-attacker.json.
start_attacker() {
  local name="$1"; shift
  "$attacker" --domain "$domain" --duration-s 300 --summary "$work/$name-attacker.json" "$@" > "$work/$name-attacker.err" 2>&1 &
  attacker_pid=$!
  sleep 2  # discovery (and, with security, the handshake) before the flight's readiness wait
}
stop_attacker() {
  kill -TERM "$attacker_pid"
  wait "$attacker_pid" || { echo "FAIL: the attacker failed:"; cat "$work/$1-attacker.err"; exit 1; }
  attacker_pid=""
  echo "$1 attacker: $(cat "$work/$1-attacker.json")"
}
# The summaries' decisions (every field but timing and paths) agree, or the test fails; prints both.
same_decisions() {
  python3 - "$work/$1.json" "$work/$2.json" "$2" <<'PY' || { print_service_logs "$work/$1" "$work/$2"; exit 1; }
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
skip = {"log_dir", "recording", "wall_time_s", "steps_per_s", "loop_latency_ms_p50", "loop_latency_ms_p99",
        "gateway_round_trip_ms_p50", "gateway_round_trip_ms_p99", "verify_time_us_p50", "verify_time_us_p99"}
diff = {k: (a.get(k), b.get(k)) for k in sorted(set(a) | set(b)) if k not in skip and a.get(k) != b.get(k)}
for label, s in (("clean", a), (sys.argv[3], b)):
    print("  %s: steps %s, safe %s, replaced %s, completed %s, collided %s, fail-safe %s, loop latency p50/p99 %.2f/%.2f ms, "
          "gateway round trip p50/p99 %.2f/%.2f ms" % (label, s["steps"], s["safe"], s["replaced"], s["completed"],
          s["collided"], s["failsafe_steps"], s["loop_latency_ms_p50"], s["loop_latency_ms_p99"],
          s["gateway_round_trip_ms_p50"], s["gateway_round_trip_ms_p99"]))
if diff:
    print("FAIL (%s): the decisions differ from the clean flight's:" % sys.argv[3], diff)
    sys.exit(1)
PY
}
# Every participant of a secure flight (five services and the recorder) authenticated its five peers, or the test
# fails naming the one that did not (the services' "DDS peer" log lines). With multicast discovery beside unicast,
# Fast DDS 2.9.1 left one pair unauthenticated in about one secure flight in five with the attacker in the domain;
# the loopback profiles discover by unicast only for that (README "Security").
all_authenticated() {
  local log count
  for log in "$work/$1"/*.log; do
    count=$(grep -c "DDS peer authenticated" "$log" || true)
    if [ "$count" -lt 5 ]; then
      echo "FAIL ($1): $(basename "$log" .log) authenticated $count of its 5 peers:"; grep "DDS peer" "$log"; exit 1
    fi
  done
}
attacker_field() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$work/$1-attacker.json" "$2"; }

lease_domain
fly clean
lease_domain
fly secure --security "$work/pki"
all_authenticated secure
same_decisions clean secure

# Without security the forger steers the drone.
lease_domain
start_attacker attack --forge-steps 200  # 4 s of flight: usually enough to crash the drone
fly attack
stop_attacker attack
python3 - "$work/clean.json" "$work/attack.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
print("  attack: steps %s, safe %s, replaced %s, completed %s, collided %s" % (b["steps"], b["safe"], b["replaced"], b["completed"], b["collided"]))
# Whether the drone crashes depends on how many forged commands won the race against the verifier's; that the
# flight is not the clean one does not.
if all(a[k] == b[k] for k in ("steps", "safe", "replaced", "completed", "collided")):
    print("FAIL (attack): the forged commands left the flight as it was: the test cannot tell an attack")
    sys.exit(1)
PY
if [ "$(attacker_field attack forged_applied)" -lt 1 ]; then
  echo "FAIL (attack): no forged command was applied without security"; exit 1
fi

# With security, an attacker without credentials takes no part.
lease_domain
start_attacker outsider
fly outsider --security "$work/pki"
stop_attacker outsider
all_authenticated outsider
for log in "$work/outsider"/*.log; do
  grep -q "DDS peer refused" "$log" || { echo "FAIL (outsider): $(basename "$log" .log) logged no refusal of the attacker"; exit 1; }
done
same_decisions clean outsider
if [ "$(attacker_field outsider states_seen)" -ne 0 ] || [ "$(attacker_field outsider forged_applied)" -ne 0 ]; then
  echo "FAIL (outsider): an attacker without credentials saw states or had commands applied"; exit 1
fi

# An attacker with the policy's credentials is authenticated but may not write `command`.
lease_domain
start_attacker insider --security "$work/pki" --identity policy
fly insider --security "$work/pki"
stop_attacker insider
all_authenticated insider
same_decisions clean insider
if [ "$(attacker_field insider command_writer)" != denied ]; then
  echo "FAIL (insider): the policy's identity got a DataWriter for command"; exit 1
fi
if [ "$(attacker_field insider forged_applied)" -ne 0 ]; then
  echo "FAIL (insider): a forged command was applied"; exit 1
fi
# Readiness claimed for the verifier, which is not running: without security the gateway takes it; with security
# (the policy's credentials) it does not.
gateway="${SKYSHIELD_TEST_GATEWAY:-$(dirname "$skyshield")/../drone_gateway/drone_gateway}"  # override: another build's
impostor() {
  local name="$1"; shift
  start_attacker "$name" --claim-health safety_verifier "$@"
  local security=()
  [ "${1:-}" = "--security" ] && security=(--security "$2")
  "$gateway" --scenario "$scenario" --domain "$domain" --wait-for safety_verifier --wait-readers 0 "${security[@]}" \
    > "$work/$name-gateway.log" 2>&1 &
  local gateway_pid=$! verdict="" i
  for i in $(seq 1 250); do  # the gateway's start-up timeout is 15 s
    # The start-up timeout's warning comes before state(0); without it, state(0) means the claim was taken.
    if grep -q "not every service reported ready" "$work/$name-gateway.log"; then verdict=refused; break; fi
    if grep -q -E "safety_verifier reported ready|flying: state\(0\) published" "$work/$name-gateway.log"; then verdict=taken; break; fi
    sleep 0.1
  done
  kill -TERM "$gateway_pid"; wait "$gateway_pid" || true
  stop_attacker "$name"
  echo "$name: the forged readiness: ${verdict:-neither taken nor refused in 25 s}"
  impostor_verdict="$verdict"
}
lease_domain
impostor impostor_open
if [ "$impostor_verdict" != taken ]; then
  echo "FAIL (impostor_open): without security the gateway did not take the forged readiness: the test cannot tell an attack"
  cat "$work/impostor_open-gateway.log"; exit 1
fi
lease_domain
impostor impostor_secure --security "$work/pki" --identity policy
if [ "$impostor_verdict" != refused ]; then
  echo "FAIL (impostor_secure): the gateway took the policy's claim that the verifier is ready"; cat "$work/impostor_secure-gateway.log"; exit 1
fi
if [ "$(attacker_field impostor_secure health_claimed_partition_writer)" != denied ] ||
   [ "$(attacker_field impostor_secure health_default_partition_writer)" != denied ] ||
   [ "$(attacker_field impostor_secure health_own_partition_writer)" != created ] ||
   [ "$(attacker_field impostor_secure health_claims_sent)" -lt 1 ]; then
  echo "FAIL (impostor_secure): the policy's identity wrote health outside its own partition, or sent no claim"; exit 1
fi
grep -q "health of 'safety_verifier' refused" "$work/impostor_secure-gateway.log" ||
  { echo "FAIL (impostor_secure): the gateway logged no refused claim"; cat "$work/impostor_secure-gateway.log"; exit 1; }
echo "PASS"

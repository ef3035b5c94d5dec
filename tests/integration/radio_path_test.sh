#!/usr/bin/env bash
# The radio path (README "Flying a real Crazyflie"): the five services fly the small canyon with the gateway's
# crazyflie backend over udp:// to `skyshield sim-copter`, the simulated Crazyflie at the CRTP level. Each flight
# on a DDS domain and a UDP port of its own (domains leased as the C++ tests' DomainLease: an flock on
# /tmp/skyshield-domains/<id>.lock, ids 100-199; UDP port 19700 + id).
#   lockstep: the copter in its per-setpoint mode: every decision as the direct simulator backend's flight;
#   real time: the copter on its own 50 Hz clock: completed, no collision; the setpoint stream as the copter saw it;
#   faults:   real time with 3 % loss, 2 ms delay, 2 ms jitter and 2 % reordering injected at the gateway's link
#             (SKYSHIELD_TEST_LINK_FAULTS): no collision, the lost samples counted in the gateway's backend line;
#   lost link: the copter killed mid-flight: the gateway says so and lands (it cannot see the drone any more);
#   bad copter: a peer that answers every datagram with random bytes: the gateway refuses to start (exit 2, the
#             URI and the step named), never crashes; no Crazyradio: exit 2 naming the URI.
# Usage: radio_path_test.sh SKYSHIELD_EXECUTABLE SOURCE_DIR
set -euo pipefail
skyshield="$1"
source_dir="$2"
gateway="$(dirname "$skyshield")/../drone_gateway/drone_gateway"
scenario="$source_dir/deploy/scenarios/canyon_small.textproto"
work="$(mktemp -d)"
copter_pid=""
cleanup() {
  [ -n "$copter_pid" ] && kill "$copter_pid" 2>/dev/null || true
  [ -n "${KEEP_WORK:-}" ] && echo "work kept in $work" || rm -rf "$work"
}
trap cleanup EXIT

source "$source_dir/tests/integration/lease_domain.sh"
lease() {  # a domain and the UDP port 19700 + domain
  lease_domain
  port=$((19700 + domain))
}
field() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
start_copter() {  # $1 name, then sim-copter options
  local name="$1"; shift
  "$skyshield" sim-copter --scenario "$scenario" --listen "udp://127.0.0.1:$port" --summary "$work/$name-copter.json" "$@" \
    2> "$work/$name-copter.err" &
  copter_pid=$!
  sleep 0.3
}
stop_copter() {
  kill -TERM "$copter_pid" 2>/dev/null || true
  wait "$copter_pid" || true
  copter_pid=""
}
fly() {  # $1 name, then fly options; the summary in $work/$1.json
  local name="$1"; shift
  local status=0
  "$skyshield" fly --stack dds --scenario "$scenario" --domain "$domain" --log-dir "$work/$name" "$@" \
    > "$work/$name.json" 2> "$work/$name.err" || status=$?
  echo "$name: exit $status"
  if [ ! -s "$work/$name.json" ]; then
    echo "FAIL ($name): no summary:"; cat "$work/$name.err"; tail -n 5 "$work/$name"/*.log; exit 1
  fi
}

# 1. Lockstep: the same decisions as the direct simulator backend.
lease
fly direct
start_copter lockstep --clock per-setpoint
fly lockstep --backend crazyflie --uri "udp://127.0.0.1:$port"
stop_copter
python3 - "$work/direct.json" "$work/lockstep.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
exact = ["steps", "safe", "replaced", "completed", "collided", "failsafe_steps", "commands", "learned_bounds_steps",
         "gateway_end", "duration_s"]
close = ["min_clearance_m", "tracking_error_m", "safe_share"]
for label, s in (("direct", a), ("radio", b)):
    print("  %s: backend %s, steps %s, safe %s, replaced %s, completed %s, collided %s, fail-safe %s, min clearance %.6f m, "
          "loop latency p50/p99 %.2f/%.2f ms" % (label, s["backend"], s["steps"], s["safe"], s["replaced"], s["completed"],
          s["collided"], s["failsafe_steps"], s["min_clearance_m"], s["loop_latency_ms_p50"], s["loop_latency_ms_p99"]))
diff = {k: (a[k], b[k]) for k in exact if a[k] != b[k]}
# float32 on the wire: the state and the truth are rounded to about 7 significant digits.
diff.update({k: (a[k], b[k]) for k in close if abs(a[k] - b[k]) > 1e-5 * max(1.0, abs(a[k]))})
if b["backend"] != "crazyflie":
    diff["backend"] = b["backend"]
if diff:
    print("FAIL (lockstep): the radio path's flight differs from the direct one:", diff)
    sys.exit(1)
PY

# 2. Real time on the copter's own clock.
lease
start_copter realtime
fly realtime --real-time --backend crazyflie --uri "udp://127.0.0.1:$port"
stop_copter
python3 - "$work/realtime.json" "$work/realtime-copter.json" <<'PY'
import json, sys
s, c = (json.load(open(p)) for p in sys.argv[1:3])
print("  real time: steps %s, safe %s, completed %s, collided %s, fail-safe %s; setpoints at the copter: interval p50/p99/max "
      "%.3f/%.3f/%.3f ms over %s; copter steps %s" % (s["steps"], s["safe"], s["completed"], s["collided"], s["failsafe_steps"],
      c["setpoint_interval_ms_p50"], c["setpoint_interval_ms_p99"], c["setpoint_interval_ms_max"], c["setpoint_intervals"], c["steps"]))
if not s["completed"] or s["collided"] or c["collided"]:
    print("FAIL (real time): not completed, or a collision"); sys.exit(1)
if not 19.0 <= c["setpoint_interval_ms_p50"] <= 21.0:
    print("FAIL (real time): the setpoints did not come every 20 ms"); sys.exit(1)
PY

# 3. Faults injected at the link.
lease
start_copter faults
SKYSHIELD_TEST_LINK_FAULTS="loss=0.03,delay_ms=2,jitter_ms=2,reorder=0.02,seed=5" \
  fly faults --real-time --backend crazyflie --uri "udp://127.0.0.1:$port" || true
stop_copter
backend_line="$(grep "crazyflie backend:" "$work/faults/drone_gateway.log" || true)"
echo "  faults: gateway_end $(field "$work/faults.json" gateway_end), collided $(field "$work/faults.json" collided), fail-safe $(field "$work/faults.json" failsafe_steps); ${backend_line#*backend: }"
[ "$(field "$work/faults.json" collided)" = False ] || { echo "FAIL (faults): collision"; exit 1; }
[ "$(field "$work/faults-copter.json" collided)" = False ] || { echo "FAIL (faults): the copter collided"; exit 1; }
incomplete="$(sed -n 's/.*incomplete_samples=\([0-9]*\).*/\1/p' <<<"$backend_line")"
[ "${incomplete:-0}" -gt 0 ] || { echo "FAIL (faults): no lost sample counted: $backend_line"; exit 1; }

# 4. The link lost mid-flight.
lease
start_copter lost
( sleep 4; kill -KILL "$copter_pid" ) &
killer=$!
fly lost --real-time --backend crazyflie --uri "udp://127.0.0.1:$port" || true
wait "$killer" || true
copter_pid=""
end="$(field "$work/lost.json" gateway_end)"
echo "  lost link: gateway_end $end, gateway exit $(field "$work/lost.json" gateway_exit_status)"
grep -q "no state from the copter" <<<"$end" || { echo "FAIL (lost link): the gateway did not say why it ended: $end"; exit 1; }
[ "$(field "$work/lost.json" gateway_exit_status)" = 0 ] || { echo "FAIL (lost link): the gateway did not exit cleanly"; exit 1; }

# 5. A peer that answers with random bytes, and no Crazyradio.
lease
python3 - "$port" > "$work/garbage.log" 2>&1 <<'PY' &
import os, random, socket, sys, time
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.bind(("127.0.0.1", int(sys.argv[1])))
s.settimeout(0.2)
rng = random.Random(3)
end = time.time() + 30
while time.time() < end:
    try:
        data, peer = s.recvfrom(64)
    except socket.timeout:
        continue
    for _ in range(3):
        s.sendto(bytes(rng.randrange(256) for _ in range(rng.randrange(0, 40))), peer)
PY
garbage_pid=$!
sleep 0.3
status=0
"$gateway" --scenario "$scenario" --domain "$domain" --real-time --backend crazyflie --uri "udp://127.0.0.1:$port" \
  --wait-for none --wait-readers 0 > "$work/garbage-gateway.log" 2>&1 || status=$?
kill "$garbage_pid" 2>/dev/null || true
wait "$garbage_pid" 2>/dev/null || true
echo "  bad copter: exit $status: $(tail -n 1 "$work/garbage-gateway.log")"
[ "$status" = 2 ] || { echo "FAIL (bad copter): expected exit 2"; cat "$work/garbage-gateway.log"; exit 1; }
grep -q "udp://127.0.0.1:$port" "$work/garbage-gateway.log" || { echo "FAIL (bad copter): the URI is not named"; exit 1; }
status=0
"$gateway" --scenario "$scenario" --domain "$domain" --backend crazyflie --uri radio://0/80/2M/E7E7E7E7E7 \
  > "$work/noradio.log" 2>&1 || status=$?
echo "  no Crazyradio: exit $status: $(tail -n 1 "$work/noradio.log")"
[ "$status" = 2 ] && grep -q "radio://0/80/2M/E7E7E7E7E7" "$work/noradio.log" || { echo "FAIL (no radio)"; cat "$work/noradio.log"; exit 1; }
echo "PASS"

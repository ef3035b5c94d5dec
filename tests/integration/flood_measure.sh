#!/usr/bin/env bash
# Measures what a flood of hostile samples does to a real-time flight (README "Security and faults"; a tool,
# not a ctest): the small canyon at 50 Hz with `skyshield fly --stack dds --real-time`, and from 3 s on
# flood_publisher writing RATE samples/s over state, goal, action_proposal, disturbance_bounds and command for 15 s.
# Prints the flight's summary figures, the gateway's control-tick figures and each process's peak resident memory.
# Usage: tests/integration/flood_measure.sh BUILD_DIR [RATE_HZ] [DOMAIN] [--forged]
# SKYSHIELD_FLOOD_RT_PRIORITY=N runs the six processes of the flight SCHED_FIFO at priority N (`fly --rt-priority`,
# root), the publisher at normal priority; SKYSHIELD_FLOOD_PUBLISHER_PREFIX (e.g. "chrt -f 10") prefixes the publisher's
# command.
set -euo pipefail
build="$(cd "${1:?build directory}" && pwd)"
rate="${2:-100000}"
domain="${3:-77}"
forged="${4:-}"
source_dir="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d)"
"$build/services/skyshield/skyshield" fly --stack dds --real-time --scenario "$source_dir/deploy/scenarios/canyon_small.textproto" \
  --domain "$domain" --log-dir "$work/logs" ${SKYSHIELD_FLOOD_RT_PRIORITY:+--rt-priority "$SKYSHIELD_FLOOD_RT_PRIORITY"} \
  > "$work/fly.json" 2> "$work/fly.err" &
fly=$!
declare -A peak
sample_memory() {
  for pid in $(pgrep -f -- "--domain $domain" || true); do
    name="$(tr '\0' ' ' < "/proc/$pid/cmdline" 2>/dev/null | awk '{print $1}' | xargs -r basename 2>/dev/null || true)"
    [ -n "$name" ] || continue
    kb="$(awk '/VmHWM/ {print $2}' "/proc/$pid/status" 2>/dev/null || echo 0)"
    [ -n "$kb" ] || continue
    if [ -z "${peak[$name]:-}" ] || [ "$kb" -gt "${peak[$name]}" ]; then peak[$name]=$kb; fi
  done
}
sleep 3
${SKYSHIELD_FLOOD_PUBLISHER_PREFIX:-} "$build/tests/integration/flood_publisher" --domain "$domain" --rate-hz "$rate" --duration-s 15 $forged > "$work/flood.txt" &
flood=$!
while kill -0 "$fly" 2>/dev/null; do sample_memory; sleep 1; done
wait "$fly" || true
wait "$flood" || true
cat "$work/flood.txt"
python3 - "$work/fly.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print("flight: completed %s, collided %s, steps %s, fail-safe steps %s, rejected samples %s, loop latency p99 %.2f ms"
      % (s["completed"], s["collided"], s["steps"], s["failsafe_steps"], s["rejected_samples"], s["loop_latency_ms_p99"]))
PY
grep -h "flight finished at step\|drone gateway stopped after\|control ticks" "$work/logs/drone_gateway.log" | sed 's/.*info /gateway: /'
for name in "${!peak[@]}"; do echo "peak resident memory: $name $((peak[$name] / 1024)) MiB"; done | sort
echo "logs: $work/logs"

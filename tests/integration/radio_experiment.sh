#!/usr/bin/env bash
# The canyon through the radio path next to the direct simulator backend (README "Flying a real Crazyflie"; not in
# ctest): one flight per shield mode, in lockstep (the simulated copter in its per-setpoint mode) and in real time
# (on its own 50 Hz clock), each through `skyshield fly --stack dds` with the direct backend and with the
# crazyflie backend over udp:// to `skyshield sim-copter`. Prints one table row per flight.
#   tests/integration/radio_experiment.sh BUILD_DIR [SCENARIO] [DOMAIN]
# SKYSHIELD_RADIO_TIMINGS (default "lockstep real_time") and SKYSHIELD_RADIO_MODES (default all four) choose the rows;
# SKYSHIELD_RADIO_BACKENDS (default "sim crazyflie") the backends. The variants of the real-time radio path:
# SKYSHIELD_RADIO_SETPOINTS (on_arrival, the default, or at_tick: the scenario's crazyflie { setpoint_timing }) and
# SKYSHIELD_RADIO_LOG_PHASE (physics, the default, or timer: sim-copter --log-phase) and SKYSHIELD_RADIO_TICK
# (after_state, the default, or free: the scenario's crazyflie { tick_phase }).
set -euo pipefail
build="$1"
root="$(cd "$(dirname "$0")/../.." && pwd)"
scenario="${2:-$root/deploy/scenarios/canyon.textproto}"
domain="${3:-57}"
port=$((19600 + domain))
skyshield="$build/services/skyshield/skyshield"
work="$(mktemp -d)"
copter_pid=""
trap '[ -n "$copter_pid" ] && kill "$copter_pid" 2>/dev/null; rm -rf "$work"' EXIT

row() {  # $1 timing, $2 mode, $3 backend, $4 summary
  python3 - "$@" <<'PY'
import json, sys
timing, mode, backend, path = sys.argv[1:5]
s = json.load(open(path))
print("| %s | %s | %s | %d | %d (%.1f %%) | %s | %s | %d | %.4f | %.4f |" % (timing, mode, backend, s["steps"], s["safe"],
      100 * s["safe_share"], s["completed"], s["collided"], s["failsafe_steps"], s["min_clearance_m"], s["tracking_error_m"]))
PY
}
echo "| timing | mode | backend | steps | safe | completed | collided | fail-safe | min clearance m | tracking error m |"
echo "|---|---|---|---|---|---|---|---|---|---|"
for timing in ${SKYSHIELD_RADIO_TIMINGS:-lockstep real_time}; do
  for mode in ${SKYSHIELD_RADIO_MODES:-restrictive fixed_box learned learned_calibrated}; do
    extra=()
    clock=per-setpoint
    if [ "$timing" = real_time ]; then extra=(--real-time); clock=wall; fi
    backends="${SKYSHIELD_RADIO_BACKENDS:-sim crazyflie}"
    if [[ " $backends " == *" sim "* ]]; then
      "$skyshield" fly --stack dds --scenario "$scenario" --mode "$mode" --domain "$domain" "${extra[@]}" \
        > "$work/direct.json" 2> "$work/direct.err" || true
      row "$timing" "$mode" sim "$work/direct.json"
    fi
    [[ " $backends " == *" crazyflie "* ]] || continue
    # The radio flight's scenario: the same, with a crazyflie block for the setpoint timing.
    radio_scenario="$work/radio.textproto"
    cp "$scenario" "$radio_scenario"
    printf '\ncrazyflie { uri: "udp://127.0.0.1:%s" setpoint_timing: "%s" tick_phase: "%s" }\n' "$port" \
      "${SKYSHIELD_RADIO_SETPOINTS:-on_arrival}" "${SKYSHIELD_RADIO_TICK:-after_state}" >> "$radio_scenario"
    "$skyshield" sim-copter --scenario "$scenario" --listen "udp://127.0.0.1:$port" --clock "$clock" \
      --log-phase "${SKYSHIELD_RADIO_LOG_PHASE:-physics}" --summary "$work/copter.json" 2> "$work/copter.err" &
    copter_pid=$!
    sleep 0.3
    "$skyshield" fly --stack dds --scenario "$radio_scenario" --mode "$mode" --domain "$domain" "${extra[@]}" \
      --backend crazyflie --uri "udp://127.0.0.1:$port" > "$work/radio.json" 2> "$work/radio.err" || true
    kill -TERM "$copter_pid"; wait "$copter_pid" || true; copter_pid=""
    row "$timing" "$mode" "crazyflie (udp)" "$work/radio.json"
    python3 -c "import json; c=json.load(open('$work/copter.json')); print('|  |  | copter: setpoint interval p50/p99/max %.3f/%.3f/%.3f ms, collided %s |' % (c['setpoint_interval_ms_p50'], c['setpoint_interval_ms_p99'], c['setpoint_interval_ms_max'], c['collided']))" >&2
    # The gateway's own figures of the flight: its control ticks and, in real time, the state's age at publication.
    log_dir="$(python3 -c "import json; print(json.load(open('$work/radio.json')).get('log_dir', ''))")"
    [ -n "$log_dir" ] && grep -h -E "control ticks:|state age at publication" "$log_dir/drone_gateway.log" | sed 's/^/|  |  | gateway: /' >&2 || true
  done
done

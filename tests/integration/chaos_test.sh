#!/usr/bin/env bash
# Chaos (README "Hostile samples and faults", "Chaos test"): flights of the small canyon, in lockstep and in real
# time, while the test SIGKILLs and restarts the safety verifier, the disturbance predictor, the policy and the
# mission at random (a seeded, printed schedule: SKYSHIELD_CHAOS_SEED=N replays it), drops a share of every UDP
# packet and delays every sample a service receives.
#   - Everything runs in a network namespace of the test's own; nftables drops a share of the UDP packets on its
#     loopback at random (`numgen random`), which the reliable topics must repair: 0.2 % in lockstep (each loss
#     costs the step a heartbeat period, 100 ms), 3 % in real time.
#   - Delay: this kernel has no netem, so the services' test-only fault hook does it:
#     SKYSHIELD_TEST_FAULT_DELAY_MS=MAX makes each posting reader sleep a random 0..MAX ms on the DDS thread before
#     it hands a sample on (common/dds/test_faults.h): 1 ms in half the lockstep flights (it costs a lockstep
#     step about 3.7 ms), 3 ms in every real-time one.
#   - Lockstep: the verifier's --input-wait-ms and the policy's --goal-wait-ms are 300 ms (1 s by default), so
#     that a dead peer costs the test less wall clock.
#   - A verifier restarted in real time is back (process, discovery) later than the gateway's 2 s of fail-safe
#     before it lands, so a real-time flight whose verifier is killed may land on its own ("landed after 100
#     fail-safe steps"): accepted, as the safe outcome it is; the real-time flight that flies the whole plan kills
#     the three others only.
#   - The gateway and the recorder run as `skyshield fly --stack dds --services drone_gateway` (its JSON summary
#     at the end); the four other services are started here as their own executables, so that each can be killed
#     and restarted by its pid (UDP only: after a SIGKILL, Fast DDS 2.9.1's shared-memory ports can stay deaf,
#     README "Fast DDS notes").
#   - Some flights end with the gateway stopped (SIGTERM, the way an operator or `skyshield up` stops it): it
#     must land (LandAndStop, its log), and the summary must say so (gateway_end "landed after stop requested").
#     The real-time flights that end so are the short ones: the whole test stays within a few minutes.
# Checks per flight (the test fails at the first that breaks, printing the flight's logs): no collision; the
# summary complete (every field present, every number finite); fail-safe steps > 0 when the verifier was down
# longer than the lockstep command timeout (2 s) or a real-time period (20 ms) during the flight, and the
# summary's count (from the recording) equal to the gateway's own (its log: fail-safe plus landing steps); no
# flight stalled (lockstep); the gateway's end as expected (plan complete, or landed after the stop request);
# every service instance exited 0 when stopped at the end, or 137 where the test killed it, and no service logged
# an error; every recording readable (`skyshield replay`: a clean end, no corrupt record), and all of them
# together through `skyshield report --recordings`, whose per-flight collision and fail-safe figures must be the
# summaries'.
# Needs root, iproute2 and nftables; otherwise exits 77 (ctest: skipped).
# Usage: chaos_test.sh SKYSHIELD_EXECUTABLE SERVICES_DIR SOURCE_DIR
# Environment: SKYSHIELD_CHAOS_SEED (default: a fresh one, printed), SKYSHIELD_CHAOS_LOCKSTEP (flights, 13),
# SKYSHIELD_CHAOS_REAL_TIME (flights, 7, of which SKYSHIELD_CHAOS_REAL_TIME_FULL=1 flies the whole plan),
# SKYSHIELD_CHAOS_{LOCKSTEP,REAL_TIME}_DROP_PCT (0.2, 3), SKYSHIELD_CHAOS_{LOCKSTEP,REAL_TIME}_DELAY_MS (1, 3),
# SKYSHIELD_CHAOS_KEEP=1 keeps the work directory.
set -euo pipefail
skyshield="$1"
services_dir="$2"
source_dir="$3"
if [ "$(id -u)" -ne 0 ] || ! command -v ip > /dev/null || ! command -v nft > /dev/null; then
  echo "skipped: the chaos test needs root, iproute2 and nftables (a network namespace with packet loss)"
  exit 77
fi
scenario="$source_dir/deploy/scenarios/canyon_small.textproto"
seed="${SKYSHIELD_CHAOS_SEED:-$(( $(date +%s%N) / 1000 % 1000000007 ))}"
lockstep_flights="${SKYSHIELD_CHAOS_LOCKSTEP:-13}"
real_time_flights="${SKYSHIELD_CHAOS_REAL_TIME:-7}"
real_time_full="${SKYSHIELD_CHAOS_REAL_TIME_FULL:-1}"
# Lockstep waits for every sample of a step, so each lost packet costs a heartbeat period (100 ms) of its wall
# clock: its flights get a smaller share than the real-time ones, which keep their 50 Hz whatever is lost.
lockstep_drop_pct="${SKYSHIELD_CHAOS_LOCKSTEP_DROP_PCT:-0.2}"
real_time_drop_pct="${SKYSHIELD_CHAOS_REAL_TIME_DROP_PCT:-3}"
lockstep_delay_ms="${SKYSHIELD_CHAOS_LOCKSTEP_DELAY_MS:-1}"
real_time_delay_ms="${SKYSHIELD_CHAOS_REAL_TIME_DELAY_MS:-3}"
victims=(safety_verifier disturbance_predictor policy mission)
ns="skyshield-chaos-$$"
work="$(mktemp -d)"
pids=()  # every process this shell started and may still run: the flights' subshells, which stop their own
cleanup() {
  local pid
  # SIGTERM: a flight's subshell then SIGKILLs every process it started (its EXIT trap).
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  ip netns del "$ns" 2>/dev/null || true
  if [ "${SKYSHIELD_CHAOS_KEEP:-0}" = 1 ]; then
    echo "work directory kept: $work"
  else
    rm -rf "$work"
  fi
}
trap cleanup EXIT
started_test=$(date +%s.%N)

# A DDS domain of the test's own (like the C++ tests' DomainLease), although the namespace isolates it anyway.
mkdir -p /tmp/skyshield-domains
chmod 0777 /tmp/skyshield-domains 2>/dev/null || true
# Two flights fly at once (lanes 0 and 1, one domain each): lockstep is bound by latency, not by the two cores.
lane_domains=()
for id in $(seq 100 199); do
  exec {lease_fd}>"/tmp/skyshield-domains/$id.lock"
  if flock -n "$lease_fd"; then lane_domains+=("$id"); [ ${#lane_domains[@]} = 2 ] && break; continue; fi
  exec {lease_fd}>&-
done
[ ${#lane_domains[@]} = 2 ] || { echo "FAIL: no two free DDS domain ids in 100-199"; exit 1; }
domain="${lane_domains[0]}"

if ! ip netns add "$ns" 2>/dev/null; then
  echo "skipped: cannot create network namespaces here"
  exit 77
fi
ip -n "$ns" link set lo up
# Each UDP packet leaves loopback once (output); PCT % of them are dropped (in 1/10000: numgen random mod 10000).
ip netns exec "$ns" nft add table inet skyshield_chaos
ip netns exec "$ns" nft add chain inet skyshield_chaos output "{ type filter hook output priority 0 ; }"
set_drop() {
  local pct="$1" per_10000
  per_10000=$(python3 -c "print(round($pct * 100))")
  ip netns exec "$ns" nft flush chain inet skyshield_chaos output
  ip netns exec "$ns" nft add rule inet skyshield_chaos output meta l4proto udp numgen random mod 10000 '<' "$per_10000" counter drop
}
dropped_packets() { ip netns exec "$ns" nft list chain inet skyshield_chaos output | grep -o 'packets [0-9]*' | awk '{ print $2 }'; }
echo "chaos: seed $seed (SKYSHIELD_CHAOS_SEED=$seed replays this schedule), domains ${lane_domains[*]}, two flights at a time; $lockstep_flights lockstep flights" \
     "($lockstep_drop_pct % of UDP packets dropped, each sample delayed 0..$lockstep_delay_ms ms), $real_time_flights real-time" \
     "($real_time_drop_pct %, 0..$real_time_delay_ms ms)"

# The schedule: per flight one line "<index> <lockstep|real_time> <full|stop> <delay: 0|1> <actions...>", actions
# sleep:S, kill:SERVICE, start:SERVICE, term:drone_gateway, run in order from the flight's state(0).
python3 - "$seed" "$lockstep_flights" "$real_time_flights" "$real_time_full" > "$work/schedule" <<'PY'
import random, sys
seed, lockstep, real_time, real_time_full = (int(a) for a in sys.argv[1:5])
rng = random.Random(seed)
victims = ["safety_verifier", "disturbance_predictor", "policy", "mission"]
def kills(count, first_s, gap_s, verifier_down_s, other_down_s, verifier_first=False, among=victims):
    chosen = rng.sample(among, count)
    if verifier_first and "safety_verifier" in chosen:
        chosen.remove("safety_verifier"); chosen.insert(0, "safety_verifier")
    actions = ["sleep:%.2f" % rng.uniform(*first_s)]
    for i, v in enumerate(chosen):
        if i: actions.append("sleep:%.2f" % rng.uniform(*gap_s))
        down = rng.uniform(*(verifier_down_s if v == "safety_verifier" else other_down_s))
        actions += ["kill:" + v, "sleep:%.2f" % down, "start:" + v]
    return actions
flights = []
stop_lockstep = rng.randrange(lockstep) if lockstep else -1
for i in range(lockstep):
    if i == stop_lockstep:  # one lockstep flight ends with the gateway stopped mid-flight
        actions = kills(1, (0.8, 1.5), (0, 0), (0.3, 0.8), (0.3, 0.8)) + ["sleep:%.2f" % rng.uniform(0.2, 0.6), "term:drone_gateway"]
        flights.append((i, "lockstep", "stop", actions))
    else:
        # The verifier's downtime exceeds the gateway's 2 s command timeout: fail-safe steps are certain.
        flights.append((i, "lockstep", "full", kills(rng.randint(2, 3), (1.2, 2.2), (0.2, 0.8), (2.3, 2.8), (0.3, 1.2))))
for j in range(real_time):
    i = lockstep + j
    # Real time: the verifier down for more than a period (and less than the gateway's 2 s fail-safe time to
    # landing, restart and rediscovery included), the others up to 1.5 s.
    if j < real_time_full:
        # The whole plan in real time: every service but the verifier (whose restart, with rediscovery, outlasts
        # the 2 s to the fail-safe landing: the stopped flights below kill it).
        flights.append((i, "real_time", "full", kills(3, (2.0, 4.0), (1.0, 3.0), (0.2, 0.8), (0.3, 1.5), among=victims[1:])))
    else:
        actions = kills(rng.randint(2, 3), (2.0, 3.0), (0.5, 1.5), (0.2, 0.8), (0.3, 1.5), verifier_first=True)
        actions += ["sleep:%.2f" % rng.uniform(1.0, 2.0), "term:drone_gateway"]
        flights.append((i, "real_time", "stop", actions))
# The delay serialises on each reader's DDS thread and lockstep waits for every sample of a step: 1 ms costs a
# lockstep step about 3.7 ms, so half the lockstep flights (at random) fly without it; every real-time one with it.
delayed = set(rng.sample(range(lockstep), (lockstep + 1) // 2)) | set(range(lockstep, lockstep + real_time))
for f in flights:
    print(f[0], f[1], f[2], int(f[0] in delayed), " ".join(f[3]))
PY
cat "$work/schedule"

# Starts one instance of a service in the namespace; its pid in svc_pid[NAME], its log the flight's NAME.N.log.
declare -A svc_pid svc_instance
start_service() {
  local name="$1" n
  n=$(( ${svc_instance[$name]:-0} + 1 ))
  svc_instance[$name]=$n
  local extra=()
  # Lockstep: the verifier's and the policy's waits for a dead peer's sample (1 s each by default, three steps
  # before the peer is presumed dead) shortened, so that a kill costs the test less wall clock.
  if [ "$timing" = lockstep ]; then
    case "$name" in
      safety_verifier) extra=(--input-wait-ms 300) ;;
      policy) extra=(--goal-wait-ms 300) ;;
    esac
  fi
  ip netns exec "$ns" "$services_dir/$name/$name" --scenario "$scenario" --drone-id cf1 --domain "$domain" --qos udp_only \
    "$timing_flag" "${extra[@]}" < /dev/null > "$dir/$name.$n.log" 2>&1 &
  svc_pid[$name]=$!
  pids+=($!)
}
# Stops (SIGTERM) and reaps one instance; its exit status in $REPLY.
reap() {
  local pid="$1" signal="$2" status=0
  kill "-$signal" "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || status=$?
  forget "$pid"
  REPLY=$status
}
# Drops a pid that has been reaped from the cleanup's list.
forget() {
  local p kept=()
  for p in "${pids[@]}"; do [ "$p" = "$1" ] || kept+=("$p"); done
  pids=("${kept[@]}")
}
now_s() { date +%s.%N; }
# Whether the flight is still on: fly runs and the gateway has not logged the end of the flight.
in_flight() {
  kill -0 "$fly_pid" 2>/dev/null && ! grep -q "flight finished at step" "$dir/fly/drone_gateway.log" 2>/dev/null
}
fail() {
  echo "FAIL (flight $index, $timing, seed $seed): $*"
  for f in "$dir"/*.log "$dir"/fly/*.log; do [ -f "$f" ] && { echo "== $f"; grep -v "DDS peer" "$f" | tail -n 8; }; done
  [ -f "$dir/fly.err" ] && { echo "== fly.err"; cat "$dir/fly.err"; }
  [ -f "$dir/summary.json" ] && { echo "== summary"; cat "$dir/summary.json"; }
  exit 1
}

# On a flight's exit: SIGKILLs every process it started that still runs, skyshield fly's own (the gateway and the
# recorder, by their pids) before fly itself, which would leave them behind.
stop_own() {
  local p c
  for p in "${pids[@]}"; do
    for c in $(ps -o pid= --ppid "$p" 2>/dev/null); do kill -KILL "$c" 2>/dev/null || true; done
    kill -KILL "$p" 2>/dev/null || true
  done
  wait 2>/dev/null || true
}
# One flight of the schedule, in a subshell of its own (two run at once): fails (exit 1) with its logs printed.
run_flight() {
  index="$1" timing="$2" ending="$3" delayed="$4" actions="$5" domain="$6"
  pids=()
  trap stop_own EXIT
  trap 'exit 1' TERM
  dir="$work/flight$index"
  mkdir -p "$dir"
  if [ "$timing" = lockstep ]; then
    timing_flag=--lockstep; rt=()
    export SKYSHIELD_TEST_FAULT_DELAY_MS="$([ "$delayed" = 1 ] && echo "$lockstep_delay_ms" || echo 0)"
  else
    timing_flag=--real-time; rt=(--real-time); export SKYSHIELD_TEST_FAULT_DELAY_MS="$real_time_delay_ms"
  fi
  svc_pid=(); svc_instance=()
  for s in "${victims[@]}"; do start_service "$s"; done
  flight_started=$(now_s)
  ip netns exec "$ns" "$skyshield" fly --stack dds --services drone_gateway --scenario "$scenario" --domain "$domain" \
    "${rt[@]}" --qos udp_only --log-dir "$dir/fly" --record "$work/run-$timing/flight$index.skyrec" < /dev/null > "$dir/summary.json" 2> "$dir/fly.err" &
  fly_pid=$!
  pids+=($fly_pid)
  # The schedule counts from state(0) (after discovery and the readiness handshake).
  until grep -q "flying: state(0) published" "$dir/fly/drone_gateway.log" 2>/dev/null; do
    kill -0 "$fly_pid" 2>/dev/null || fail "skyshield fly ended before the flight began"
    python3 -c "import sys; sys.exit(0 if $(now_s) - $flight_started < 30 else 1)" || fail "no state(0) within 30 s"
    sleep 0.05
  done
  flight_started=$(now_s)
  kills=0 restarts=0 verifier_down_in_flight=0 verifier_killed_at="" terminated=0 log=""
  for action in $actions; do
    verb="${action%%:*}" arg="${action#*:}"
    case "$verb" in
      sleep) sleep "$arg" ;;
      kill)
        if ! in_flight; then log+=" ($arg: flight over, not killed)"; continue; fi
        reap "${svc_pid[$arg]}" KILL
        [ "$REPLY" = 137 ] || fail "$arg did not die of the SIGKILL (exit $REPLY): it had exited before"
        kills=$((kills + 1)); log+=" kill $arg@$(python3 -c "print(round($(now_s) - $flight_started, 1))")s"
        [ "$arg" = safety_verifier ] && verifier_killed_at=$(now_s)
        ;;
      start)
        [ -n "${svc_pid[$arg]:-}" ] && kill -0 "${svc_pid[$arg]}" 2>/dev/null && continue  # never killed
        if [ "$arg" = safety_verifier ] && [ -n "$verifier_killed_at" ] && in_flight; then
          down=$(python3 -c "print($(now_s) - $verifier_killed_at)")
          threshold=$([ "$timing" = lockstep ] && echo 2.1 || echo 0.1)
          python3 -c "import sys; sys.exit(0 if $down > $threshold else 1)" && verifier_down_in_flight=1
        fi
        start_service "$arg"; restarts=$((restarts + 1)); log+=" start $arg"
        ;;
      term)
        if ! in_flight; then log+=" (gateway: flight over, not stopped)"; continue; fi
        gateway=$(ps -o pid=,comm= --ppid "$fly_pid" | awk '$2 == "drone_gateway" { print $1 }')
        [ -n "$gateway" ] || fail "no gateway process under skyshield fly"
        kill -TERM "$gateway"; terminated=1; log+=" SIGTERM drone_gateway@$(python3 -c "print(round($(now_s) - $flight_started, 1))")s"
        ;;
    esac
  done
  # The flight must end on its own: lockstep within 60 s (a stalled loop otherwise), real time within its plan.
  limit=$([ "$timing" = lockstep ] && echo 60 || echo 90)
  while kill -0 "$fly_pid" 2>/dev/null; do
    python3 -c "import sys; sys.exit(0 if $(now_s) - $flight_started < $limit else 1)" || fail "the flight stalled: not over after $limit s"
    sleep 0.2
  done
  fly_status=0
  wait "$fly_pid" 2>/dev/null || fly_status=$?
  forget "$fly_pid"
  flight_s=$(python3 -c "print(round($(now_s) - $flight_started, 1))")
  log+="; samples delayed 0..${SKYSHIELD_TEST_FAULT_DELAY_MS} ms"
  # Every service instance still running stops cleanly (exit 0) on SIGTERM.
  for s in "${victims[@]}"; do
    reap "${svc_pid[$s]}" TERM
    [ "$REPLY" = 0 ] || fail "$s (instance ${svc_instance[$s]}) exited $REPLY, not 0, when stopped at the end"
  done
  if grep -lE "\] (error|critical) | (error|critical) " "$dir"/*.log "$dir"/fly/drone_gateway.log > /dev/null 2>&1; then
    fail "a service logged an error: $(grep -hE "\] (error|critical) | (error|critical) " "$dir"/*.log "$dir"/fly/drone_gateway.log | head -n 3)"
  fi
  # The summary, the gateway's log and the recording.
  "$skyshield" replay "$work/run-$timing/flight$index.skyrec" > "$dir/replay.json" 2> "$dir/replay.err" || true  # 1: decisions differ (expected)
  python3 - "$dir" "$timing" "$ending" "$fly_status" "$verifier_down_in_flight" "$index" "$kills" "$restarts" "$flight_s" "$log" "$terminated" <<'PY' || fail "the checks above"
import json, math, re, sys
d, timing, ending, fly_status, verifier_down, index, kills, restarts, flight_s, log, terminated = sys.argv[1:]
if ending == "stop" and terminated == "0": ending = "self"  # it landed on its own before the stop was due
fly_status, verifier_down = int(fly_status), int(verifier_down)
problems = []
try:
    s = json.load(open(d + "/summary.json"))
except Exception as e:
    print("no readable summary:", e); sys.exit(1)
fields = ["scenario", "stack", "mode", "timing", "seed", "steps", "completed", "collided", "min_clearance_m", "duration_s",
          "tracking_error_m", "commands", "safe", "replaced", "safe_share", "failsafe_steps", "learned_bounds_steps",
          "verify_time_us_p50", "verify_time_us_p99", "loop_latency_ms_p50", "loop_latency_ms_p99",
          "gateway_round_trip_ms_p50", "gateway_round_trip_ms_p99", "services_ok", "interrupted", "gateway_end", "gateway_exit_status",
          "wall_time_s", "steps_per_s", "recording", "rejected_samples", "undecodable_samples", "log_dir"]
missing = [f for f in fields if f not in s]
if missing: problems.append("summary fields missing: %s" % missing)
bad = [k for k, v in s.items() if isinstance(v, float) and not math.isfinite(v)]
if bad: problems.append("summary numbers not finite: %s" % bad)
if s.get("collided") is not False: problems.append("collided")
if s.get("interrupted") is not False: problems.append("interrupted (a stop request ended the flight)")
if s.get("timing") != timing: problems.append("timing %s" % s.get("timing"))
if not s.get("services_ok"): problems.append("services_ok false (a process of skyshield fly failed)")
if s.get("undecodable_samples", 1) != 0: problems.append("undecodable samples in the recording")
gw = open(d + "/fly/drone_gateway.log").read()
m = re.search(r"stopped after (\d+) steps \((.*?)\): (\d+) commands applied, (\d+) fail-safe steps, (\d+) landing steps", gw)
if not m: problems.append("the gateway logged no final line")
end = s.get("gateway_end")
if ending == "stop":
    if end != "landed after stop requested": problems.append("gateway_end %r, not the landing after the stop request" % end)
    if "stop requested at step" not in gw or "landed after stop requested" not in gw:
        problems.append("the gateway's log shows no landing after the stop request")
    if s.get("completed") or fly_status != 1: problems.append("a stopped flight reported as completed (exit %d)" % fly_status)
elif ending == "self" and timing == "lockstep":
    problems.append("the lockstep flight ended before the gateway was to be stopped: gateway_end %r" % end)
else:
    # A real-time flight may land on its own after 2 s of fail-safe; anything but that must complete its plan.
    if end == "plan_complete":
        if not s.get("completed") or fly_status != 0: problems.append("plan complete but completed %s, exit %d" % (s.get("completed"), fly_status))
    elif not (timing == "real_time" and re.fullmatch(r"landed after \d+ fail-safe steps", end or "")):
        problems.append("gateway_end %r (exit %d)" % (end, fly_status))
r = {}
if m:
    landing = int(m.group(5))
    gateway_failsafes = int(m.group(4)) + landing
    # The recording may lack states: KEEP_LAST 1, a lost state superseded before its repair is gone (README "Fast
    # DDS notes"). Each missing state hides at most one step's source; one more for the last step's.
    rec = re.search(r"\(state (\d+),", open(d + "/fly/record.log").read())
    missing = int(m.group(1)) + 1 - int(rec.group(1)) if rec else 0
    if abs(gateway_failsafes - s.get("failsafe_steps", -1)) > max(0, missing) + 1:
        problems.append("fail-safe steps: %s in the recording, %d by the gateway's own count (%s fail-safe + %d landing), "
                        "%d states missing from the recording" % (s.get("failsafe_steps"), gateway_failsafes, m.group(4), landing, missing))
if verifier_down and s.get("failsafe_steps", 0) < 1:
    problems.append("the verifier was down longer than the %s while the drone flew, yet no fail-safe step"
                    % ("command timeout" if timing == "lockstep" else "period"))
try:
    r = json.load(open(d + "/replay.json"))
    if r["recording"]["end"] != "clean" or r["recording"]["corrupt_records"] != 0 or r["steps"] < 1:
        problems.append("recording: end %s, %s corrupt records, %s steps" % (r["recording"]["end"], r["recording"]["corrupt_records"], r["steps"]))
except Exception as e:
    problems.append("skyshield replay could not read the recording: %s" % e)
print("flight %s %-9s %-4s %5.1f s: %d steps, completed %s, collided %s, fail-safe %d, gateway_end %r, %s kills, %s restarts,"
      " replay %s/%s agree;%s" % (index, timing, ending, float(flight_s), s.get("steps", 0), s.get("completed"), s.get("collided"),
      s.get("failsafe_steps", -1), end, kills, restarts, r.get("agree"), r.get("compared"), log))
with open(d + "/line.json", "w") as f:
    json.dump({"index": int(index), "timing": timing, "ending": ending, "failsafe_steps": s.get("failsafe_steps"),
               "collided": s.get("collided"), "kills": int(kills), "restarts": int(restarts), "flight_s": float(flight_s),
               "steps": s.get("steps"), "gateway_end": end}, f)
for p in problems: print("  problem:", p)
sys.exit(1 if problems else 0)
PY
}

mkdir -p "$work/run-lockstep" "$work/run-real_time"
# The schedule two flights at a time (a lockstep flight beside a lockstep one, real time beside real time: the
# namespace's drop rule is the timing's), each pair's output in order.
mapfile -t schedule < "$work/schedule"
for ((i = 0; i < ${#schedule[@]}; i += 2)); do
  lanes=()
  read -r _ first_timing _ <<< "${schedule[$i]}"
  set_drop "$([ "$first_timing" = lockstep ] && echo "$lockstep_drop_pct" || echo "$real_time_drop_pct")"
  for lane in 0 1; do
    line="${schedule[$((i + lane))]:-}"
    [ -n "$line" ] || continue
    read -r f_index f_timing f_ending f_delayed f_actions <<< "$line"
    if [ "$lane" = 1 ] && [ "$f_timing" != "$first_timing" ]; then i=$((i - 1)); break; fi  # alone, next round
    ( run_flight "$f_index" "$f_timing" "$f_ending" "$f_delayed" "$f_actions" "${lane_domains[$lane]}" ) \
      < /dev/null > "$work/flight$f_index.out" 2>&1 &
    lanes+=("$!:$f_index")
    pids+=($!)
  done
  pair_failed=0
  for entry in "${lanes[@]}"; do
    wait "${entry%%:*}" || pair_failed=1
    forget "${entry%%:*}"
    cat "$work/flight${entry#*:}.out"
  done
  echo "  $(dropped_packets) UDP packets dropped during these flights"
  [ "$pair_failed" = 0 ] || exit 1
done

# The recordings through `skyshield report` (one run per timing: a run is of one timing): the same collisions and
# fail-safe steps per flight.
total() { python3 -c "import glob, json; print(sum(json.load(open(p))['$1'] for p in glob.glob('$work/flight*/line.json')))"; }
total_kills=$(total kills)
total_restarts=$(total restarts)
for t in lockstep real_time; do
  recordings=("$work/run-$t"/flight*.skyrec)
  [ -e "${recordings[0]}" ] || continue
  "$skyshield" report "$work/run-$t" --recordings "${recordings[@]}" > "$work/report-$t.out" 2>&1 || {
    echo "FAIL: skyshield report could not make a run of the $t recordings:"; tail -n 5 "$work/report-$t.out"; exit 1; }
done
python3 - "$work" "$started_test" "$lockstep_drop_pct/$real_time_drop_pct" "$lockstep_delay_ms/$real_time_delay_ms" "$seed" "$total_kills" "$total_restarts" <<'PY'
import glob, json, os, sys, time
work, started, drop, delay, seed, kills, restarts = sys.argv[1:]
lines = sorted((json.load(open(p)) for p in glob.glob(work + "/flight*/line.json")), key=lambda l: l["index"])
report = [f for t in ("lockstep", "real_time") if os.path.exists(work + "/run-%s/summary.json" % t)
          for f in json.load(open(work + "/run-%s/summary.json" % t))["flights"]]
by_recording = {f["recording"]: f for f in report}
problems = []
for l in lines:
    f = by_recording.get("flight%d.skyrec" % l["index"])
    if f is None: problems.append("flight %d: not in the report" % l["index"]); continue
    if f["collided"] != l["collided"] or f["failsafe_steps"] != l["failsafe_steps"]:
        problems.append("flight %d: report says collided %s, %s fail-safe steps; the summary %s, %s"
                        % (l["index"], f["collided"], f["failsafe_steps"], l["collided"], l["failsafe_steps"]))
for t in ("lockstep", "real_time"):
    ls = [l for l in lines if l["timing"] == t]
    if ls:
        print("%s: %d flights (%d ended by a gateway stop), fail-safe steps per flight %s, flight times %.1f-%.1f s"
              % (t, len(ls), sum(l["ending"] == "stop" for l in ls), [l["failsafe_steps"] for l in ls],
                 min(l["flight_s"] for l in ls), max(l["flight_s"] for l in ls)))
print("chaos: %d flights, %s kills (SIGKILL), %s restarts, %s %% UDP dropped (lockstep/real time), samples delayed 0..%s ms, %d collisions, "
      "seed %s, %.0f s" % (len(lines), kills, restarts, drop, delay, sum(bool(l["collided"]) for l in lines), seed,
                          time.time() - float(started)))
if not any(l["gateway_end"] == "landed after stop requested" for l in lines):
    problems.append("no flight ended with the gateway stopped and landing: the schedule did not test it")
for p in problems: print("FAIL:", p)
sys.exit(1 if problems else 0)
PY
echo "PASS"

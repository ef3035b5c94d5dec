#!/usr/bin/env bash
# The commands that run the services as child processes stop them when they are stopped themselves (README
# "Running it"): `skyshield fly --stack dds` and `skyshield experiment` on a stop request stop their services the
# orderly way (the gateway lands, then the others), say so, and exit 1:
#   - a terminal's Ctrl-C (SIGINT to the command's process group) is one request: the services have groups of
#     their own. Before, it reached the services too, and the command's own SIGTERM then hit a landing gateway as
#     its second request: an emergency stop, motors off in the air;
#   - a second SIGTERM is an emergency stop, forwarded to the gateway as SIGUSR1;
#   - SIGTERM to `experiment` stops the flight in progress and flies no further one;
#   - killed outright (SIGKILL), the command leaves no service running: each child gets SIGHUP when its
#     supervisor dies (PR_SET_PDEATHSIG), once per thread of it, which the gateway takes as one request: it lands.
# Before, a SIGTERM or SIGKILL to `fly` or `experiment` left the five services and the recorder running.
# Each case on a domain of its own (lease_domain.sh); a process "of the case" is one whose command line holds
# "--domain <id> ".
# Usage: stop_request_test.sh SKYSHIELD_EXECUTABLE SOURCE_DIR
set -euo pipefail
skyshield="$1"
source_dir="$2"
scenario="$source_dir/deploy/scenarios/canyon_small.textproto"
work="$(mktemp -d)"
pid=""
cleanup() {
  [ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null || true
  # Whatever a failed case left behind, by the pids of its own domain's processes.
  if [ -n "${domain:-}" ]; then
    for left in $(pgrep -f -- "--domain $domain " || true); do kill -KILL "$left" 2>/dev/null || true; done
  fi
  [ -n "${KEEP_WORK:-}" ] && echo "work kept in $work" || rm -rf "$work"
}
trap cleanup EXIT
source "$source_dir/tests/integration/lease_domain.sh"

field() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
# Waits up to $2 s for the gateway's log in $1 to say the flight began.
wait_flying() {
  local log="$1/drone_gateway.log" limit="$2" i
  for ((i = 0; i < limit * 10; i++)); do
    grep -q "flying: state(0) published" "$log" 2>/dev/null && return 0
    sleep 0.1
  done
  echo "FAIL: the flight did not begin within $limit s:"; tail -n 5 "$1"/*.log || true; exit 1
}
# Waits up to $1 s for every process of the case's domain to be gone; fails naming those left.
wait_none_left() {
  local limit="$1" i
  for ((i = 0; i < limit * 10; i++)); do
    pgrep -f -- "--domain $domain " > /dev/null || return 0
    sleep 0.1
  done
  echo "FAIL ($case): processes left running after $limit s:"; pgrep -a -f -- "--domain $domain " || true; exit 1
}
# Waits up to $1 s for $pid to exit; its status in $status.
wait_exit() {
  local limit="$1" i
  for ((i = 0; i < limit * 10; i++)); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then echo "FAIL ($case): still running $limit s after the signal"; exit 1; fi
  status=0
  wait "$pid" || status=$?
  pid=""
}

# Starts `fly --stack dds` in real time (its summary, stderr and logs under $work/$1), its pid in $pid, and returns
# a second after the flight began.
fly_until_flying() {
  "$skyshield" fly --stack dds --real-time --scenario "$scenario" --domain "$domain" --log-dir "$work/$1" \
    > "$work/$1.json" 2> "$work/$1.err" &
  pid=$!
  wait_flying "$work/$1" 60
  sleep 1
}

# 1. Ctrl-C, as a terminal sends it, to `skyshield up` mid-flight: one stop request, the gateway lands, every
#    service stops. (setsid: the command leads a process group, as a shell's foreground job does.)
case="up, Ctrl-C"
lease_domain
setsid "$skyshield" up --real-time --scenario "$scenario" --domain "$domain" --log-dir "$work/term" \
  > "$work/term.json" 2> "$work/term.err" &
pid=$!
wait_flying "$work/term" 60
sleep 1
kill -INT -- "-$pid"
wait_exit 60
line="$(grep "drone gateway stopped after" "$work/term/drone_gateway.log" || true)"
grep -q "stop requested" <<<"$line" || { echo "FAIL ($case): the gateway did not land on the request: $line"; exit 1; }
[ "$(field "$work/term.json" result)" = interrupted ] || { echo "FAIL ($case): up does not say interrupted:"; cat "$work/term.json"; exit 1; }
# After the orderly stop, it dies by the SIGINT (130), so that a calling script stops too.
[ "$status" = 130 ] || { echo "FAIL ($case): exit $status, expected 130 (death by SIGINT)"; exit 1; }
wait_none_left 5
echo "$case: exit $status; gateway: ${line#*] }"

# 2. SIGTERM, and again while the gateway lands: the second is an emergency stop.
case="fly, SIGTERM twice"
lease_domain
fly_until_flying twice
kill -TERM "$pid"
for ((i = 0; i < 100; i++)); do grep -q "stop requested at step" "$work/twice/drone_gateway.log" && break; sleep 0.05; done
kill -TERM "$pid"
wait_exit 60
[ "$(field "$work/twice.json" interrupted)" = True ] || { echo "FAIL ($case): the summary does not say interrupted"; exit 1; }
grep -q "emergency stop" "$work/twice.err" || { echo "FAIL ($case): no emergency stop forwarded:"; cat "$work/twice.err"; exit 1; }
line="$(grep "drone gateway stopped after" "$work/twice/drone_gateway.log" || true)"
grep -q "(emergency_stop)" <<<"$line" || { echo "FAIL ($case): the gateway did not stop at once: $line"; exit 1; }
wait_none_left 5
echo "$case: exit $status; gateway: ${line#*] }"

# 3. SIGKILL to `fly --stack dds` mid-flight: nothing can stop the services on its behalf; each gets SIGHUP
#    from the kernel (its supervisor died), the gateway lands.
case="fly, SIGKILL"
lease_domain
fly_until_flying kill
kill -KILL "$pid"
wait_exit 10
wait_none_left 40
line="$(grep "drone gateway stopped after" "$work/kill/drone_gateway.log" || true)"
grep -q "stop requested" <<<"$line" || { echo "FAIL ($case): the gateway did not land on its SIGHUP: $line"; exit 1; }
echo "$case: every service gone; gateway: ${line#*] }"

# 4. SIGTERM to `skyshield experiment` during its first flight: that flight is stopped (landed), no further one
#    is flown, the run directory keeps what was flown and `skyshield report` can report it.
case="experiment, SIGTERM"
lease_domain
"$skyshield" experiment --scenario "$scenario" --flights 2 --real-time --no-progress --domain "$domain" --out "$work/run" \
  > "$work/exp.out" 2> "$work/exp.err" &
pid=$!
log_dir=""
for ((i = 0; i < 600; i++)); do
  log_dir="$(ls -d "$work"/run/logs/*/ 2>/dev/null | head -n 1 || true)"
  [ -n "$log_dir" ] && break
  sleep 0.1
done
[ -n "$log_dir" ] || { echo "FAIL ($case): no flight began"; cat "$work/exp.err"; exit 1; }
wait_flying "$log_dir" 60
sleep 1
kill -TERM "$pid"
wait_exit 60
[ "$status" = 1 ] || { echo "FAIL ($case): exit $status, expected 1"; cat "$work/exp.err"; exit 1; }
grep -q "stopped on request after" "$work/exp.err" || { echo "FAIL ($case): no word of the stop:"; cat "$work/exp.err"; exit 1; }
flights="$(ls "$work/run/logs" | wc -l)"
[ "$flights" = 1 ] || { echo "FAIL ($case): $flights flights began, expected the interrupted one only"; exit 1; }
wait_none_left 5
echo "$case: exit $status after one flight begun; $(grep "stopped on request" "$work/exp.err")"
echo PASS

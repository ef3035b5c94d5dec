#!/usr/bin/env bash
# docker-compose, run for real (README "Containers"; not part of ctest: it needs a running Docker engine, root,
# and about a quarter of an hour for the image). Makes the base image if missing (deploy/docker/base.sh), builds the
# image, and in both network modes (host networking with shared memory; a bridge network with every service its
# own host, UDP only, discovery through the server) flies the small canyon with `docker-compose up`, checks the
# flight from the gateway's log (the plan completed, its own-clock loop latency), the recording with
# `docker-compose run cli replay` (every recorded decision reproduced) and the report made from it with
# `docker-compose run cli report /data --recordings /data/flight.skyrec` (summary.json: one flight, 0 collisions),
# then tears everything down. With host networking every service runs with DDS Security: a PKI made first with
# the image's `skyshield pki init`, mounted as SKYSHIELD_PKI (the bridge network's discovery server cannot be
# secured with Fast DDS 2.9.1, so that mode flies without).
# Usage: deploy/compose_test.sh [--no-build] [host|bridge ...]   (default: both; --no-build: the existing image)
set -euo pipefail
deploy="$(cd "$(dirname "$0")" && pwd)"
cd "$deploy"
build=1
if [ "${1:-}" = --no-build ]; then build=0; shift; fi
modes=("$@")
[ ${#modes[@]} -eq 0 ] && modes=(host bridge)
docker info > /dev/null 2>&1 || { echo "compose_test: no Docker engine (start it, e.g. dockerd --iptables=false --bridge=none)" >&2; exit 2; }
if [ "$build" = 1 ]; then
  bash docker/base.sh
  started=$(date +%s)
  docker build --network host -q -f docker/Dockerfile -t skyshield .. > /dev/null
  echo "compose_test: image built in $(( $(date +%s) - started )) s"
fi
docker image inspect skyshield > /dev/null 2>&1 || { echo "compose_test: no image 'skyshield' (run without --no-build)" >&2; exit 2; }
echo "compose_test: image skyshield, $(docker image inspect skyshield --format '{{.Size}}' | awk '{printf "%.0f MB", $1/1e6}')"
# DDS Security on every service (README "Security"): a fresh PKI, made by the image's own `skyshield pki init` as
# the image's user (uid 10001), so that the services can read their private keys (mode 0600).
pki="$(mktemp -d)"
chmod 777 "$pki"
docker run --rm --network none -v "$pki:/pki" skyshield pki init /pki > /dev/null
export SKYSHIELD_PKI="$pki"
for mode in "${modes[@]}"; do
  data="$(mktemp -d)"
  chmod 777 "$data"
  export SKYSHIELD_DATA="$data" SKYSHIELD_DOMAIN=73
  services=(record drone_gateway mission disturbance_predictor policy safety_verifier)
  if [ "$mode" = bridge ]; then
    export SKYSHIELD_QOS=/etc/skyshield/qos/compose_bridge.xml
    # The discovery server of Fast DDS 2.9.1 cannot be secured (README "Security"): the bridge flies without.
    export SKYSHIELD_SECURITY=
    services+=(discovery_server)
  else
    unset SKYSHIELD_QOS SKYSHIELD_SECURITY
  fi
  compose=(docker-compose -f docker-compose.yml -f "docker-compose.$mode.yml" -p "skyshield-$mode")
  started=$(date +%s)
  status=0
  timeout 900 "${compose[@]}" up --exit-code-from record "${services[@]}" > "$data/up.log" 2>&1 || status=$?
  wall=$(( $(date +%s) - started ))
  gateway="$("${compose[@]}" logs --no-color drone_gateway 2>/dev/null | grep 'drone gateway stopped after' | tail -n 1 || true)"
  replay_status=0
  "${compose[@]}" run --rm cli replay /data/flight.skyrec > "$data/replay.json" 2> "$data/replay.err" || replay_status=$?
  report_status=0
  "${compose[@]}" run --rm cli report /data --recordings /data/flight.skyrec > "$data/report.log" 2>&1 || report_status=$?
  "${compose[@]}" down --remove-orphans > /dev/null 2>&1 || true
  echo "compose_test ($mode): up exit $status in $wall s; ${gateway#*info }"
  echo "compose_test ($mode): replay exit $replay_status: $(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print("%d of %d recorded decisions re-made, %d differ" % (d["agree"], d["compared"], d["disagree"]))' "$data/replay.json" 2>/dev/null || head -c 300 "$data/replay.json")"
  report_line="$(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); m=d["modes"]["learned"]; f=d["flights"][0]; print("report exit %s: %d flight(s), completed %s, %d collision(s), canyon safe ratio %.1f %%, %d fail-safe steps, loop latency p50 %.2f / p99 %.2f ms (recorder clock)" % (sys.argv[2], len(d["flights"]), f["completed"], m["collisions"], 100*m["canyon_safe_ratio"], f["failsafe_steps"], f["loop_latency_ms_p50"], f["loop_latency_ms_p99"]))' "$data/summary.json" "$report_status" 2>/dev/null || echo "report exit $report_status: no summary.json")"
  echo "compose_test ($mode): $report_line"
  if [ "$status" -ne 0 ] || ! grep -q '(plan_complete)' <<< "$gateway" || [ "$replay_status" -ne 0 ] ||
     [ "$report_status" -ne 0 ] || ! grep -q ' 0 collision(s)' <<< "$report_line"; then
    echo "compose_test ($mode): FAIL (logs in $data)"
    exit 1
  fi
  rm -rf "$data"
done
rm -rf "$pki" 2> /dev/null || true
echo "compose_test: PASS"

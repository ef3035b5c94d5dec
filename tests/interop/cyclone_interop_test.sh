#!/usr/bin/env bash
# Another vendor reads the topics: during a lockstep flight of the small canyon through the five Fast DDS services
# (default QoS profile), a Cyclone DDS subscriber (cyclone_reader) reads `state` and `command` of the drone. It
# must receive both, with advancing sequence numbers and finite values. Cyclone is bound to loopback too, and
# discovers by unicast as the shipped profiles do (README "Monitoring and other DDS vendors"): a participant index
# of its own (so its discovery port is where Fast DDS's announcements go) and 127.0.0.1 as its peer.
# Usage: cyclone_interop_test.sh SKYSHIELD CYCLONE_READER SOURCE_DIR DOMAIN
set -euo pipefail
skyshield="$1"
reader="$2"
source_dir="$3"
domain="$4"
work="$(mktemp -d)"
reader_pid=""
cleanup() {
  [ -n "$reader_pid" ] && kill "$reader_pid" 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
cat > "$work/cyclonedds.xml" <<XML
<CycloneDDS><Domain id="any"><General>
  <Interfaces><NetworkInterface address="127.0.0.1" multicast="true"/></Interfaces>
  <AllowMulticast>true</AllowMulticast>
</General><Discovery>
  <ParticipantIndex>auto</ParticipantIndex>
  <MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>
  <Peers><Peer address="127.0.0.1"/></Peers>
</Discovery></Domain></CycloneDDS>
XML
CYCLONEDDS_URI="file://$work/cyclonedds.xml" "$reader" "$domain" cf1 240 > "$work/reader.json" &
reader_pid=$!
sleep 1
"$skyshield" fly --stack dds --scenario "$source_dir/deploy/scenarios/canyon_small.textproto" --domain "$domain" \
  --log-dir "$work/logs" > "$work/flight.json" || { echo "FAIL: the flight failed"; cat "$work/flight.json"; exit 1; }
sleep 0.5
kill -TERM "$reader_pid"
status=0
wait "$reader_pid" || status=$?
reader_pid=""
cat "$work/reader.json"
python3 - "$work/reader.json" "$work/flight.json" "$status" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
f = json.load(open(sys.argv[2]))
status = int(sys.argv[3])
print("Cyclone DDS read %d states (seq %d..%d) and %d commands (%d safe) of a %d-step flight"
      % (r["state"]["samples"], r["state"]["first_seq"], r["state"]["last_seq"], r["command"]["samples"],
         r["command"]["safe"], f["steps"]))
ok = (status == 0 and r["state"]["samples"] >= 100 and r["command"]["samples"] >= 100
      and r["state"]["last_seq"] >= f["steps"] - 50 and r["command"]["safe"] > 0)
if not ok:
    print("FAIL: the Cyclone DDS reader missed the flight (exit %d)" % status)
    sys.exit(1)
print("PASS")
PY

#!/usr/bin/env bash
# Bad security files are named before any participant exists (README "Security"): `skyshield pki init` never
# overwrites a CA; a service, `top`, `record` and `fly --stack dds` given --security with a missing file, an
# expired certificate (made by the `openssl` tool with a past window) or permissions signed by another CA (signed
# by `openssl smime`) exit 2 with one line naming the file.
# Usage: security_files_cli_test.sh SKYSHIELD_EXECUTABLE SERVICES_DIR SOURCE_DIR
set -euo pipefail
skyshield="$1"
services="$2"
source_dir="$3"
scenario="$source_dir/deploy/scenarios/canyon_small.textproto"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
command -v openssl > /dev/null || { echo "FAIL: the openssl tool (Debian openssl) is not installed"; exit 1; }

# Runs "$@", which must exit 2 with a message holding $expected on stderr.
expect_bad() {
  local status=0
  "$@" > "$work/out" 2> "$work/err" < /dev/null || status=$?
  if [ "$status" -ne 2 ] || ! grep -qF -- "$expected" "$work/err"; then
    echo "FAIL: '$*' exited $status, expected 2 with '$expected'; stderr:"; cat "$work/err"; exit 1
  fi
  echo "ok ($status): $(head -n 1 "$work/err")"
}
fresh() { rm -rf "$work/p"; cp -a "$work/pki" "$work/p"; }

"$skyshield" pki init "$work/pki" --domain 5 --days 10 > "$work/init.json"
grep -q '"identities":\["drone_gateway","policy","disturbance_predictor","safety_verifier","mission","record","top","mocap","discovery_server"\]' "$work/init.json" \
  || { echo "FAIL: pki init: $(cat "$work/init.json")"; exit 1; }
expected="$work/pki/ca/key.pem: a CA exists already" expect_bad "$skyshield" pki init "$work/pki"
# The independent tool agrees with what pki init wrote.
openssl verify -CAfile "$work/pki/ca/cert.pem" "$work/pki/policy/cert.pem" > /dev/null
openssl smime -verify -text -in "$work/pki/governance.p7s" -CAfile "$work/pki/ca/cert.pem" -out /dev/null 2> /dev/null

expected="$work/nowhere: does not exist" expect_bad "$services/mission/mission" --scenario "$scenario" --security "$work/nowhere"

fresh
rm "$work/p/policy/key.pem"
expected="$work/p/policy/key.pem: does not exist" expect_bad "$services/policy/policy" --scenario "$scenario" --security "$work/p"
expected="$work/p/policy/key.pem: does not exist" expect_bad "$skyshield" fly --stack dds --scenario "$scenario" --security "$work/p"

# An expired certificate of the right CA for the right key: `openssl ca` with a window in the past.
fresh
mkdir -p "$work/ca/new"
: > "$work/ca/index.txt"
echo 1000 > "$work/ca/serial"
cat > "$work/ca/ca.cnf" <<CNF
[ ca ]
default_ca = past
[ past ]
database = $work/ca/index.txt
new_certs_dir = $work/ca/new
serial = $work/ca/serial
default_md = sha256
policy = any
[ any ]
commonName = supplied
CNF
openssl req -new -key "$work/p/mission/key.pem" -subj "/C=ZZ/O=Skyshield/CN=mission.cf1" -out "$work/ca/mission.csr"
openssl ca -batch -config "$work/ca/ca.cnf" -cert "$work/p/ca/cert.pem" -keyfile "$work/p/ca/key.pem" -notext \
  -startdate 20200101000000Z -enddate 20200201000000Z -in "$work/ca/mission.csr" -out "$work/p/mission/cert.pem" 2> /dev/null
expected="$work/p/mission/cert.pem: certificate has expired (notAfter 2020-02-01T00:00:00 UTC)" \
  expect_bad "$services/mission/mission" --scenario "$scenario" --security "$work/p"

# Permissions signed by another CA.
fresh
openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -subj "/C=ZZ/O=Other/CN=Other CA" -days 10 \
  -keyout "$work/other.key" -out "$work/other.pem" 2> /dev/null
openssl smime -sign -text -in "$work/p/safety_verifier/permissions.xml" -signer "$work/other.pem" -inkey "$work/other.key" \
  -out "$work/p/safety_verifier/permissions.p7s"
expected="$work/p/safety_verifier/permissions.p7s: not signed by the permissions CA" \
  expect_bad "$services/safety_verifier/safety_verifier" --scenario "$scenario" --security "$work/p"
# The tools read their own identities: top's files are fine, so only the verifier's are wrong; break top's too.
openssl smime -sign -text -in "$work/p/top/permissions.xml" -signer "$work/other.pem" -inkey "$work/other.key" \
  -out "$work/p/top/permissions.p7s"
expected="$work/p/top/permissions.p7s: not signed by the permissions CA" \
  expect_bad "$skyshield" top --once --security "$work/p"
cp "$work/p/top/permissions.p7s" "$work/p/record/permissions.p7s"
expected="$work/p/record/permissions.p7s: not signed by the permissions CA" \
  expect_bad "$skyshield" record --scenario "$scenario" --out "$work/x.skyrec" --duration-s 1 --security "$work/p"
echo PASS

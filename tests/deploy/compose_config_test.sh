#!/usr/bin/env bash
# The container files stay valid without an engine (CI has none): docker-compose parses and interpolates the
# compose file with each override, and the Dockerfile's instructions, stages and stage references are well formed.
# Usage: compose_config_test.sh SOURCE_DIR
set -euo pipefail
deploy="$1/deploy"
command -v docker-compose > /dev/null || { echo "FAIL: docker-compose is not installed (deploy/setup.sh installs it)"; exit 1; }
for mode in host bridge; do
  out="$(docker-compose -f "$deploy/docker-compose.yml" -f "$deploy/docker-compose.$mode.yml" config)"
  for s in discovery_server mission disturbance_predictor policy safety_verifier record drone_gateway cli; do
    grep -q "^  $s:" <<< "$out" || { echo "FAIL ($mode): service $s missing from the configuration"; exit 1; }
  done
  if [ "$mode" = host ]; then
    [ "$(grep -c 'network_mode: host' <<< "$out")" -eq 8 ] || { echo "FAIL (host): not every service on host networking"; exit 1; }
  else
    grep -q 'ipv4_address: 172.28.0.2' <<< "$out" || { echo "FAIL (bridge): the discovery server's address"; exit 1; }
  fi
  # DDS Security by default: the pki directory mounted read-only, --security on the six flight processes.
  [ "$(grep -c -- '- --security$' <<< "$out")" -eq 6 ] || { echo "FAIL ($mode): not every service runs with --security"; exit 1; }
  [ "$(grep -c ':/etc/skyshield/pki:ro$' <<< "$out")" -eq 8 ] || { echo "FAIL ($mode): the pki directory is not mounted read-only everywhere"; exit 1; }
  echo "docker-compose config ($mode): 8 services, 6 with --security"
done
python3 - "$deploy/docker/Dockerfile" <<'PY'
import re, sys
known = {"FROM", "RUN", "COPY", "ADD", "ENV", "ARG", "USER", "WORKDIR", "ENTRYPOINT", "CMD", "EXPOSE", "LABEL",
         "VOLUME", "HEALTHCHECK", "SHELL", "STOPSIGNAL", "ONBUILD"}
stages, errors, continued = [], [], False
for n, line in enumerate(open(sys.argv[1]), 1):
    text = line.rstrip("\n")
    if continued:
        continued = text.endswith("\\")
        continue
    if not text.strip() or text.lstrip().startswith("#"):
        continue
    word = text.split()[0]
    if word not in known:
        errors.append("line %d: unknown instruction %r" % (n, word))
    if word == "FROM":
        m = re.match(r"FROM\s+\S+(\s+AS\s+(\S+))?\s*$", text)
        if not m:
            errors.append("line %d: malformed FROM" % n)
        stages.append(m.group(2) if m and m.group(2) else None)
    for ref in re.findall(r"--from=(\S+)", text):
        if ref not in stages:
            errors.append("line %d: COPY --from=%s names no earlier stage" % (n, ref))
    if word in ("ENTRYPOINT", "CMD") and not text.split(None, 1)[1].startswith("["):
        errors.append("line %d: %s in shell form" % (n, word))
    continued = text.endswith("\\")
if len(stages) < 2:
    errors.append("not a multi-stage build")
if errors:
    print("FAIL: Dockerfile:", "; ".join(errors))
    sys.exit(1)
print("Dockerfile: %d stages, well formed" % len(stages))
PY
echo PASS

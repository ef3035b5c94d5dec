# Sourced by the integration test scripts: lease_domain leases a free DDS domain id into $domain, as the C++ tests'
# DomainLease does (an flock on /tmp/skyshield-domains/<id>.lock, ids 100-199). The lock lives as long as the
# sourcing shell; a second call leases another id.
mkdir -p /tmp/skyshield-domains
chmod 0777 /tmp/skyshield-domains 2>/dev/null || true
lease_domain() {
  local id fd
  for id in $(seq 100 199); do
    exec {fd}>"/tmp/skyshield-domains/$id.lock"
    if flock -n "$fd"; then domain=$id; return 0; fi
    exec {fd}>&-
  done
  echo "FAIL: no free DDS domain id in 100-199"; exit 1
}

# Sourced by the integration scripts: print_service_logs DIR... prints, for every service log in the directories,
# its warnings and errors (the first 10) and its last 3 lines (the services' counters: rejected samples, expired
# lockstep waits, fail-safes), to say where two flights that should agree parted.
print_service_logs() {
  local dir log
  for dir in "$@"; do
    for log in "$dir"/*.log; do
      [ -f "$log" ] || continue
      echo "== $log"
      grep -E " (warning|error) " "$log" | head -n 10 || true
      tail -n 3 "$log"
    done
  done
}

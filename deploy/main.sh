#!/usr/bin/env bash
# The main job: set up, build, then run the shield demonstration on the documented cases and the
# shield benchmark.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SKYSHIELD_BUILD_DIR:-$root/build}"
"$root/deploy/setup.sh"
"$root/deploy/build.sh"
echo "== skyshield verify: documented cases (deploy/cases/*.json) =="
for case_file in "$root"/deploy/cases/*.json; do
  printf '%s: ' "$(basename "$case_file")"
  "$build/services/skyshield/skyshield" verify "$case_file"
done
echo "== shield benchmark =="
"$build/tests/shield/shield_benchmark" --benchmark_min_time=0.2

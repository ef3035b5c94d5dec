#!/usr/bin/env bash
# The main job: set up, build, then
#   1. the shield on the documented cases (skyshield verify deploy/cases/*.json),
#   2. a flight of the small canyon through the five DDS services (skyshield fly --stack dds), learned mode,
#   3. the shield benchmark.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SKYSHIELD_BUILD_DIR:-$root/build}"
"$root/deploy/setup.sh"
"$root/deploy/build.sh"
skyshield="$build/services/skyshield/skyshield"
echo "== skyshield verify: documented cases (deploy/cases/*.json) =="
for case_file in "$root"/deploy/cases/*.json; do
  printf '%s: ' "$(basename "$case_file")"
  "$skyshield" verify "$case_file"
done
echo "== skyshield fly --stack dds: the small canyon through the services (lockstep) =="
"$skyshield" fly --stack dds --scenario "$root/deploy/scenarios/canyon_small.textproto" --domain 42
echo "== shield benchmark =="
"$build/tests/shield/shield_benchmark" --benchmark_min_time=0.2

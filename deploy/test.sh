#!/usr/bin/env bash
# The test command: set up, build (the same build as the main job; warnings are errors), run every test (unit, integration,
# benchmark smoke runs) with ctest, which prints its summary. Exits non-zero on any failure.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SKYSHIELD_BUILD_DIR:-$root/build}"
"$root/deploy/setup.sh"
"$root/deploy/build.sh"
cd "$build"
ctest --output-on-failure -j "$(nproc)" "$@"

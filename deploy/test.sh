#!/usr/bin/env bash
# The test command: set up, build (the same build as the main job; warnings are errors), run every test (unit, integration,
# benchmark smoke runs) with ctest, which prints its summary. Exits non-zero on any failure. Extra arguments go to ctest.
#
#   deploy/test.sh --sanitize [SECONDS_PER_FUZZER]
# instead builds everything with AddressSanitizer and UndefinedBehaviorSanitizer in build-sanitize/ (or
# $SKYSHIELD_SANITIZE_BUILD_DIR; warnings are not errors there: this build only looks for runtime errors), runs the
# unit tests under them (ctest -L unit; a sanitizer report fails the test), then every fuzzer for
# SECONDS_PER_FUZZER seconds (default 60) with deploy/fuzz.sh. README "Fuzzing and sanitizers".
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"

if [ "${1:-}" = --sanitize ]; then
  seconds="${2:-60}"
  if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
    echo "usage: $0 --sanitize [SECONDS_PER_FUZZER]  (a positive integer, got '$seconds')" >&2
    exit 2
  fi
  build="${SKYSHIELD_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
  "$root/deploy/setup.sh"
  cmake -S "$root" -B "$build" -DSKYSHIELD_SANITIZE=ON -DSKYSHIELD_WERROR=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$build" -j "$(nproc)"
  # Leaks are reported and fail a test, except fontconfig's cache under cairo's text (deploy/sanitize/lsan.supp).
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
  export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/deploy/sanitize/lsan.supp:print_suppressions=0}"
  (cd "$build" && ctest --output-on-failure -j "$(nproc)" -L unit)
  "$root/deploy/fuzz.sh" "$seconds"
  exit 0
fi

build="${SKYSHIELD_BUILD_DIR:-$root/build}"
"$root/deploy/setup.sh"
"$root/deploy/build.sh"
cd "$build"
ctest --output-on-failure -j "$(nproc)" "$@"

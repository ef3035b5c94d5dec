#!/usr/bin/env bash
# The fuzzing command (README "Fuzzing and sanitizers"): configures and builds the libFuzzer targets of tests/fuzz with clang,
# ASan and UBSan in their own build directory, runs each for SECONDS_PER_TARGET seconds (default 60) on a copy of
# its seed corpus (tests/fuzz/corpus/<target>, which stays as committed) with its dictionary, and prints per target the executions
# reached and whether it crashed. A crash, a sanitizer report, a leak or a timeout keeps the input under
# BUILD/fuzz-findings/<target>/ and makes the command exit 1. Not part of ctest.
#   deploy/fuzz.sh [SECONDS_PER_TARGET]
# Environment: SKYSHIELD_FUZZ_BUILD_DIR (default build-fuzz), SKYSHIELD_FUZZ_JOBS (default 2),
# SKYSHIELD_FUZZ_TARGETS (default: all seven).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-60}"
build="${SKYSHIELD_FUZZ_BUILD_DIR:-$root/build-fuzz}"
jobs="${SKYSHIELD_FUZZ_JOBS:-2}"
targets=(${SKYSHIELD_FUZZ_TARGETS:-fuzz_cdr_decode fuzz_recording_reader fuzz_scenario_loader fuzz_verify_case
         fuzz_dlu_csv fuzz_dlu_config fuzz_crtp_decode})
if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: $0 [SECONDS_PER_TARGET]  (a positive integer, got '$seconds')" >&2
  exit 2
fi

# Warnings are not errors here: clang warns where the main build's gcc does not, and this build only looks for
# crashes. The sanitizers' flags come with SKYSHIELD_FUZZ (top-level CMakeLists.txt).
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DSKYSHIELD_FUZZ=ON -DSKYSHIELD_WERROR=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
else
  # An existing tree is configured again first: make knows only the targets of its last configuration, so a fuzz
  # target added since would be "no rule to make target".
  cmake -S "$root" -B "$build" >/dev/null
fi
cmake --build "$build" -j "$jobs" --target "${targets[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
findings="$build/fuzz-findings"
failed=0
summary=()
for target in "${targets[@]}"; do
  corpus="$work/$target/corpus"
  artifacts="$work/$target/artifacts"
  mkdir -p "$corpus" "$artifacts"
  cp "$root/tests/fuzz/corpus/$target/"* "$corpus/"
  log="$work/$target/log"
  echo "== $target: ${seconds} s on $(ls "$corpus" | wc -l) seeds"
  # A dictionary of the format's keywords (tests/fuzz/dict/<target>.dict) where there is one.
  dict=()
  [[ -f "$root/tests/fuzz/dict/$target.dict" ]] && dict=(-dict="$root/tests/fuzz/dict/$target.dict")
  rc=0
  # TMPDIR: fuzz_recording_reader's input file goes with the work directory.
  TMPDIR="$work/$target" "$build/tests/fuzz/$target" -max_total_time="$seconds" -timeout=25 -print_final_stats=1 "${dict[@]}" \
    -artifact_prefix="$artifacts/" "$corpus" >"$log" 2>&1 || rc=$?
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  if [[ $rc -ne 0 ]] || compgen -G "$artifacts/*" >/dev/null; then
    failed=1
    mkdir -p "$findings/$target"
    cp "$artifacts/"* "$findings/$target/" 2>/dev/null || true
    cp "$log" "$findings/$target/fuzzer.log"
    grep -m1 -E 'ERROR: (AddressSanitizer|libFuzzer)|runtime error|SUMMARY' "$log" || tail -5 "$log"
    summary+=("$(printf '%-24s %12s execs  FINDING (exit %d): inputs and log in %s' "$target" "${execs:-?}" "$rc" \
      "$findings/$target")")
  else
    summary+=("$(printf '%-24s %12s execs  no crash' "$target" "${execs:-?}")")
  fi
done
echo
echo "fuzzing, ${seconds} s per target:"
printf '%s\n' "${summary[@]}"
exit "$failed"

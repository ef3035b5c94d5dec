#!/usr/bin/env bash
# The main job: set up (apt-get, idempotent), build, then the paper's canyon experiment through the five DDS
# services (skyshield experiment: 5 flights each with the restrictive shield, the fixed box, the learned bounds
# (PAPER_K3) and the learned bounds with the CALIBRATED rule, paired seeds, lockstep)
# and its report: results/<UTC timestamp>/index.html, summary.json, figures/ and the recordings.
# Extra arguments go to `skyshield experiment` (e.g. --flights 1, --out DIR, --domain N).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${SKYSHIELD_BUILD_DIR:-$root/build}"
"$root/deploy/setup.sh"
"$root/deploy/build.sh"
cd "$root"
exec "$build/services/skyshield/skyshield" experiment --scenario deploy/scenarios/canyon.textproto "$@"

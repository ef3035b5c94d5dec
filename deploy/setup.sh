#!/usr/bin/env bash
# Installs, with apt-get only, every Debian 12 package Skyshield needs to build, run and test.
# Idempotent: packages already installed are left alone, and nothing runs when none is missing.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config          # compiler and build
  ccache                                    # compiler cache: rebuilds and fresh clones on one machine
  libeigen3-dev                             # linear algebra (zonotopes, dynamics, learners)
  libprotobuf-dev protobuf-compiler         # scenario files, recordings, checkpoints
  libspdlog-dev libfmt-dev                  # logging
  libgtest-dev libgmock-dev                 # unit and integration tests
  libbenchmark-dev                          # Google Benchmark
  libcli11-dev                              # command-line parsing
  nlohmann-json3-dev                        # JSON for the CLI (verify cases, summaries)
  libglpk-dev                               # LP solver for the Sadraddini-Tedrake containment test
  libfastrtps-dev libfastcdr-dev            # Fast DDS 2.9
  libssl-dev                                # OpenSSL 3: DDS Security's CA, certificates and signed documents
  openssl                                   # the tests check those files with the openssl tool too
  fastddsgen default-jre-headless           # IDL code generator (Java)
  fastdds-tools                             # fastdds CLI (discovery server, shm tools)
  cyclonedds-dev cyclonedds-tools           # the interop test: a Cyclone DDS reader of the topics (idlc)
  libcairo2-dev                             # figures (PNG and SVG)
  libxml2-dev                               # tests parse the generated SVG and HTML
  iproute2 nftables                         # network namespaces and random loss for multi-host tests
  docker-compose                            # the container files are checked with docker-compose config
  clang libclang-rt-14-dev                  # deploy/fuzz.sh: libFuzzer targets with ASan and UBSan
  libusb-1.0-0-dev                          # the Crazyradio PA / 2.0 link of the Crazyflie backend (common/radio)
)

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"

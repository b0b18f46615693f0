#!/usr/bin/env bash
# deps.sh — install the Debian packages pliant needs, only those missing (idempotent, fast when done).
# Sourced by tools/demo and tools/test. Runs apt-get as root (or through sudo when available).
set -euo pipefail

PLIANT_DEBS=(
  build-essential cmake pkg-config git
  libeigen3-dev libfcl-dev libccd-dev libassimp-dev
  libbullet-dev libbullet-extras-dev libompl-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev libspdlog-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev libtbb-dev
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler python3-grpcio python3-protobuf
  ompl-demos python3 python3-yaml
)

pliant_install_deps() {
  local missing=()
  for p in "${PLIANT_DEBS[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  echo "pliant: installing ${#missing[@]} Debian packages: ${missing[*]}"
  local SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null; then SUDO="sudo"; else
      echo "pliant: error: need root (or sudo) to install: ${missing[*]}" >&2; return 1; fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# Configure (once) and build the Release tree in $1.
pliant_build() {
  local root build
  root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  build="$1"
  if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
  fi
  cmake --build "$build" -j"$(nproc)"
}

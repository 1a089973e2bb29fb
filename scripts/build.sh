#!/usr/bin/env bash
# Installs the dependencies (Debian packages, idempotent) and builds apfc into build/.
# Usage: scripts/build.sh [TARGET...]   (no target: everything, tests and benchmarks included)
# ccache compiles unchanged files from its cache when it is on PATH (CCACHE_DISABLE=1 turns it off).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
launcher=()
if command -v ccache > /dev/null 2>&1; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build build -j"$(nproc)" "${targets[@]}"

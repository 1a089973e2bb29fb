#!/usr/bin/env bash
# Builds apfc and runs the whole test suite with ctest. Sets everything up on a fresh Debian 12.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"

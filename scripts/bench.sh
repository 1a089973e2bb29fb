#!/usr/bin/env bash
# Runs the benchmarks (medians of repeated runs) and writes results/bench*.json.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh bench_core bench_rbd
mkdir -p results
build/bench/bench_core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out=results/bench.json --benchmark_out_format=json
if [ -x build/bench/rbd/bench_rbd ]; then
  build/bench/rbd/bench_rbd --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
    --benchmark_out=results/bench_rbd.json --benchmark_out_format=json
fi

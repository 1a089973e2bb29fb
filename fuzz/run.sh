#!/usr/bin/env bash
# Builds the libFuzzer targets with clang-14 (ASan) and runs each for SECONDS (default 60) on its
# seed corpus (fuzz_urdf also replays fuzz/regressions, its earlier findings): fuzz/run.sh
# [SECONDS] [BUILD_DIR]. Crashes land in BUILD_DIR/findings/; the exit
# status is non-zero if any target found one.
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
secs=${1:-60} build=${2:-$src/build-fuzz}
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_FLAGS_FUZZ="-O1 -gline-tables-only" \
  -DCMAKE_CXX_COMPILER=clang++-14 \
  -DAPFC_FUZZ=ON -DAPFC_BUILD_TESTS=OFF -DAPFC_BUILD_BENCHMARKS=OFF -DAPFC_BUILD_APPS=OFF \
  -DAPFC_WITH_KDL=OFF -DCMAKE_CXX_COMPILER_LAUNCHER=ccache >/dev/null
cmake --build "$build" -j2 --target fuzz_urdf fuzz_scenario fuzz_model_args
bash "$src/fuzz/seeds.sh" "$src" "$build/seeds"
mkdir -p "$build/findings"
status=0
for t in urdf scenario model_args; do
  mkdir -p "$build/corpus/$t"
  echo "fuzz: $t for ${secs}s"
  if ! LSAN_OPTIONS=suppressions=$src/fuzz/lsan.supp "$build/fuzz/fuzz_$t" -seed=1 -max_total_time="$secs" -timeout=120 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix="$build/findings/$t-" -print_final_stats=1 \
    "$build/corpus/$t" "$build/seeds/$t" $([ "$t" = urdf ] && echo "$src/fuzz/regressions") \
    >"$build/fuzz_$t.log" 2>&1; then
    echo "fuzz: $t: FOUND a crash (see $build/fuzz_$t.log, $build/findings/)" >&2
    status=1
  fi
  grep -E '^stat::number_of_executed_units|^#[0-9]+.*DONE' "$build/fuzz_$t.log" | tail -2 || true
done
# APFC_FUZZ_GATING=0: a finding is reported (and its input kept) but does not fail the script; a
# build failure still does
if [ "$status" -ne 0 ] && [ "${APFC_FUZZ_GATING:-1}" = 0 ]; then
  echo "fuzz: findings above are reported, not gating (APFC_FUZZ_GATING=0)" >&2
  status=0
fi
exit $status

#!/usr/bin/env bash
# One scenario's report, end to end: apfc run --report, the page's size, then the browser test.
#   run_report_test.sh APFC SCENARIO.yaml OUT_DIR NODE NODE_MODULES [MAX_BYTES]
set -euo pipefail
apfc=$1 scenario=$2 out=$3 node=$4 modules=$5 max=${6:-5000000}
rm -rf "$out"
"$apfc" run "$scenario" --out "$out/run" --no-figures --report --quiet
size=$(stat -c %s "$out/run/report.html")
echo "report.html: $size bytes"
if [ "$size" -ge "$max" ]; then echo "FAIL: the page is $size bytes (limit $max)"; exit 1; fi
# apfc report on the same directory writes the same page
"$apfc" report "$out/run" --out "$out/again.html" --quiet
cmp "$out/run/report.html" "$out/again.html"
"$node" "$(dirname "$0")/browser_test.cjs" "$modules" "$out/run/report.html" "$out/run" \
  "$out/$(basename "$scenario" .yaml)"

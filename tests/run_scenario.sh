#!/usr/bin/env bash
# Runs one scenario file with `apfc run` (figures included) and checks that every result file is
# there and the summary says ok. Usage: run_scenario.sh APFC SCENARIO.yaml OUT_DIR
set -euo pipefail
apfc=$1 file=$2 out=$3
rm -rf "$out"
"$apfc" run "$file" --out "$out" --quiet
for f in trajectory.csv summary.json fig3.png fig4.png fig5.png fig6.png fig7.png fig8.png; do
  [ -s "$out/$f" ] || { echo "run_scenario: $file: missing $out/$f" >&2; exit 1; }
done
[ -s "$out/tool_path.csv" ] || { echo "run_scenario: $file: missing tool_path.csv" >&2; exit 1; }
if grep -q '^  type: task' "$file"; then
  [ -s "$out/fig_tool_path.png" ] || { echo "run_scenario: $file: missing fig_tool_path.png" >&2; exit 1; }
fi
if grep -q '^plant: mujoco' "$file"; then
  [ -s "$out/fig_mujoco_force.png" ] || { echo "run_scenario: $file: missing fig_mujoco_force.png" >&2; exit 1; }
fi
if grep -q '^  compare_with:' "$file"; then
  [ -s "$out/fig_compare.png" ] || { echo "run_scenario: $file: missing fig_compare.png" >&2; exit 1; }
fi
/usr/bin/python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
if s["status"] != "ok":
    sys.exit(f"run_scenario: status {s['status']}: {s.get('error', '')}")
m = s["metrics"]
if len(m.get("final_theta_hat_names", [])) != len(m["final_theta_hat"]):
    sys.exit("run_scenario: metrics.final_theta_hat_names does not name every final_theta_hat")
if not isinstance(s.get("cartesian"), dict) or not s["cartesian"]["max_tool_error_mm"] >= 0:
    sys.exit("run_scenario: no cartesian metrics in summary.json")
name, m, rt = s["scenario"]["name"], s["metrics"], s["run"]["real_time_factor"]
if s.get("phases"):
    # a contact task: the whole-run windows are null, each phase carries its own metrics
    if m.get("max_abs_lambda_minus_lambda_d_second_half") is not None:
        sys.exit("run_scenario: a phased run with whole-run windowed metrics")
    press = [p for p in s["phases"] if p.get("max_abs_lambda_minus_lambda_d") is not None]
    if not press:
        sys.exit("run_scenario: a phased run without a pressing phase's force metrics")
    worst = max(p["max_abs_lambda_minus_lambda_d"] for p in press if p["name"] == "press")
    print(f"{name}: {len(s['phases'])} phases, max|lambda - lambda_d| pressing {worst:.3g} N, "
          f"real-time factor {rt:.3g}")
else:
    print(f"{name}: max|q - q_d| last quarter {m['max_abs_q_error_last_quarter']:.3g} rad, "
          f"max|lambda - lambda_d| 2nd half {m['max_abs_lambda_minus_lambda_d_second_half']:.3g} N, "
          f"real-time factor {rt:.3g}")
PY

#!/usr/bin/env bash
# The command line against hostile input and output situations (docs/reliability.md), one case
# per call: cli.sh CASE APFC SOURCE_DIR. Each case fails with a message saying what went wrong.
set -uo pipefail
case_name=$1 apfc=$2 src=$3
work=$(mktemp -d)
trap 'chmod -R u+w "$work" 2>/dev/null; rm -rf "$work"' EXIT
fail() { echo "cli.sh $case_name: $*" >&2; exit 1; }
# expect STATUS CMD...: runs CMD (stderr to $work/err), fails unless it exits with STATUS
expect() {
  local want=$1; shift
  timeout 120 "$@" >"$work/out" 2>"$work/err"
  local got=$?
  [ "$got" -eq "$want" ] || fail "exit $got, expected $want: $* ($(head -c 600 "$work/err"))"
}
one_line() { [ "$(wc -l <"$work/err")" -le 1 ] || fail "more than one line on stderr: $(cat "$work/err")"; }
short=(--set simulation.duration=0.5)
paper=$src/scenarios/paper_2link.yaml
loop_urdf() {
  cat >"$work/loop.urdf" <<'XML'
<robot name="loop">
  <link name="base"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
  <joint name="j3" type="continuous"><parent link="b"/><child link="a"/><axis xyz="0 0 1"/></joint>
</robot>
XML
}
# a figures.py stand-in in its own data directory (APFC_DATA_DIR is searched first)
fake_figures() {
  mkdir -p "$work/data"
  printf '%s\n' "$@" >"$work/data/figures.py"
}
sums() { (cd "$1" && find . -type f ! -path './.partial-*' -exec sha256sum {} + | sort); }

case $case_name in
version)
  expect 0 "$apfc" --version
  grep -Eq '^apfc [0-9]+\.[0-9]+\.[0-9]+$' "$work/out" || fail "version: $(cat "$work/out")"
  ;;
model_nonfinite)
  m=(model --urdf "$src/models/planar3.urdf")
  for args in "--q nan,0,0" "--q 0,0,0 --qd 0,inf,0" "--q 0,0,0 --gravity 0,0,nan" \
    "--q 0,0,0 --qdd -inf,0,0" "--q 0,0,0 --gravity 0,1e999,0"; do
    # shellcheck disable=SC2086
    expect 2 "$apfc" "${m[@]}" $args
    one_line
    [ ! -s "$work/out" ] || fail "JSON printed for $args"
  done
  expect 0 "$apfc" "${m[@]}" --q 0.1,0.2,0.3 --qd 1,2,3
  ;;
urdf_loop)
  loop_urdf
  expect 2 "$apfc" model --urdf "$work/loop.urdf" --q 0,0
  one_line
  grep -q "kinematic loop" "$work/err" || fail "$(cat "$work/err")"
  expect 2 "$apfc" run "$src/scenarios/planar3_table.yaml" --out "$work/o" \
    --set robot.urdf="$work/loop.urdf"
  one_line
  ;;
urdf_endless)
  expect 2 "$apfc" model --urdf /dev/zero --q 0
  grep -q "size limit" "$work/err" || fail "$(cat "$work/err")"
  head -c 20000000 /dev/zero | tr '\0' ' ' >"$work/huge.urdf"
  expect 2 "$apfc" model --urdf "$work/huge.urdf" --q 0
  grep -q "size limit" "$work/err" || fail "$(cat "$work/err")"
  ;;
out_unwritable)
  # a path below a regular file cannot be created, even by root
  touch "$work/file"
  expect 4 "$apfc" run "$paper" "${short[@]}" --no-figures --out "$work/file/out"
  one_line
  # a directory the user may not write into, as an unprivileged user
  if [ "$(id -u)" -eq 0 ] && command -v setpriv >/dev/null; then
    mkdir -p "$work/locked/out"
    chmod 755 "$work" "$work/locked"
    chmod 555 "$work/locked/out"
    cp "$apfc" "$work/apfc" && chmod 755 "$work/apfc"
    for target in "$work/locked/out" "$work/locked/out/sub" "$work/locked/new"; do
      expect 4 setpriv --reuid=65534 --regid=65534 --clear-groups "$work/apfc" run "$paper" \
        "${short[@]}" --no-figures --out "$target"
      one_line
      grep -q "terminate\|filesystem_error" "$work/err" && fail "uncaught: $(cat "$work/err")"
    done
  else
    echo "cli.sh: not root or no setpriv: the unprivileged half skipped"
  fi
  ;;
out_user_dirs)
  mkdir -p "$work/o/fig3.png" "$work/o/compare/mine"
  echo keep >"$work/o/fig3.png/notes.txt"
  echo keep >"$work/o/compare/mine/data.txt"
  expect 4 "$apfc" run "$paper" "${short[@]}" --out "$work/o"
  grep -q "fig3.png: exists and is not a regular file" "$work/err" || fail "$(cat "$work/err")"
  [ "$(cat "$work/o/fig3.png/notes.txt")" = keep ] || fail "the user's fig3.png/ was touched"
  [ ! -e "$work/o/trajectory.csv" ] || fail "results written beside a refused directory"
  rm -r "$work/o/fig3.png"
  mkdir "$work/o/trajectory.csv"
  expect 4 "$apfc" run "$paper" "${short[@]}" --no-figures --out "$work/o"
  [ -d "$work/o/trajectory.csv" ] || fail "the user's trajectory.csv/ was removed"
  rmdir "$work/o/trajectory.csv"
  expect 0 "$apfc" run "$paper" "${short[@]}" --no-figures --out "$work/o"
  [ "$(cat "$work/o/compare/mine/data.txt")" = keep ] || fail "compare/mine removed"
  ls -A "$work/o" | grep -q '^\.partial-' && fail "stage left behind"
  ;;
failed_run_keeps_results)
  expect 0 "$apfc" run "$paper" "${short[@]}" --out "$work/o"
  before=$(sums "$work/o")
  [ -n "$before" ] || fail "no first results"
  # a numerical failure (exit 3): the integrator's step budget exhausted
  expect 3 "$apfc" run "$paper" "${short[@]}" --set simulation.integrator=dopri5 \
    --set simulation.max_steps=3 --out "$work/o"
  [ "$(sums "$work/o")" = "$before" ] || fail "the previous results changed"
  # bad input (exit 2), and an unwritable comparison, leave them as well
  expect 2 "$apfc" run "$paper" --set controller.K_f=-1 --out "$work/o"
  [ "$(sums "$work/o")" = "$before" ] || fail "the previous results changed (bad input)"
  ls -A "$work/o" | grep -q '^\.partial-' && fail "stage left behind"
  ;;
tex_name)
  expect 0 "$apfc" run "$paper" "${short[@]}" --set 'name=$x^$ \alpha_{' --out "$work/o" --quiet
  for f in trajectory.csv summary.json fig3.png fig8.png; do
    [ -s "$work/o/$f" ] || fail "missing $f"
  done
  ;;
figure_failure)
  expect 0 "$apfc" run "$paper" "${short[@]}" --out "$work/o" --quiet
  fake_figures 'import sys' 'open(sys.argv[3] + "/fig3.png", "w").write("half")' 'sys.exit(1)'
  APFC_DATA_DIR=$work/data expect 4 "$apfc" run "$paper" --set simulation.duration=0.7 \
    --out "$work/o" --quiet
  grep -q "the simulation succeeded: trajectory.csv and summary.json are in" "$work/err" ||
    fail "$(cat "$work/err")"
  grep -q '"duration": 0.7' "$work/o/summary.json" || fail "summary.json not the new run's"
  [ -s "$work/o/trajectory.csv" ] || fail "CSV lost"
  ls "$work/o"/fig*.png >/dev/null 2>&1 && fail "figures of another run left beside the CSV"
  true
  ;;
killed_run)
  fake_figures 'import os, sys, time' \
    'open(os.environ["APFC_TEST_PIDFILE"], "w").write(str(os.getpid()))' 'time.sleep(120)'
  APFC_DATA_DIR=$work/data APFC_TEST_PIDFILE=$work/fig.pid \
    "$apfc" run "$paper" "${short[@]}" --out "$work/o" --quiet 2>/dev/null &
  run_pid=$!
  for _ in $(seq 600); do [ -s "$work/fig.pid" ] && break; sleep 0.1; done
  [ -s "$work/fig.pid" ] || fail "the figure script never started"
  fig_pid=$(cat "$work/fig.pid")
  kill -9 "$run_pid"
  wait "$run_pid" 2>/dev/null
  for _ in $(seq 50); do
    state=$(awk '{print $3}' "/proc/$fig_pid/stat" 2>/dev/null || echo gone)
    [ "$state" = gone ] || [ "$state" = Z ] && break
    sleep 0.1
  done
  [ "$state" = gone ] || [ "$state" = Z ] || fail "figure process $fig_pid still running ($state)"
  ls -A "$work/o" | grep -q '^\.partial-' || fail "expected the killed run's stage"
  expect 0 "$apfc" run "$paper" "${short[@]}" --no-figures --out "$work/o" --quiet
  ls -A "$work/o" | grep -q '^\.partial-' && fail "stale stage not cleaned at the next run"
  true
  ;;
stale_partial)
  sh -c 'exit 0' &
  dead=$!
  wait $dead
  mkdir -p "$work/o/.partial-$dead" "$work/o/.partial-$$" "$work/o/.partial-x"
  expect 0 "$apfc" run "$paper" "${short[@]}" --no-figures --out "$work/o" --quiet
  [ ! -e "$work/o/.partial-$dead" ] || fail "stale stage of dead pid $dead kept"
  [ -d "$work/o/.partial-$$" ] || fail "stage of a live process removed"
  [ -d "$work/o/.partial-x" ] || fail "a directory not named like a stage removed"
  ;;
progress)
  # stderr not a terminal: a line at least every 2 s of wall time once past 1 s (16 s of the
  # iiwa task take about 4 s of wall time)
  start=$(date +%s.%N)
  expect 0 "$apfc" run "$src/scenarios/iiwa14_table.yaml" --set simulation.duration=16 \
    --no-figures --out "$work/o"
  wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  lines=$(grep -c "s simulated" "$work/err")
  grep -q "of 16 s simulated" "$work/err" || fail "no progress line: $(cat "$work/err")"
  grep -q "s left" "$work/err" || fail "no time left: $(cat "$work/err")"
  need=$(awk -v w="$wall" 'BEGIN { n = int((w - 3) / 2); print n < 0 ? 0 : n }')
  [ "$lines" -ge "$need" ] || fail "$lines progress lines in $wall s"
  grep -q "simulation .* s wall" "$work/out" || fail "wall time: $(cat "$work/out")"
  expect 0 "$apfc" run "$paper" "${short[@]}" --out "$work/o2"
  grep -Eq "simulation [0-9.]+ s wall .*figures [0-9.]+ s" "$work/out" ||
    fail "figures' time not apart: $(cat "$work/out")"
  ;;
saturation)
  # the iiwa at 1 kHz on a URDF whose efforts are a tenth of the real ones
  sed 's/effort="\([0-9.]*\)"/effort="\1e-1"/' "$src/models/iiwa14.urdf" >"$work/weak.urdf"
  sat=(--set simulation.mode=sampled --set simulation.control_rate=1000 --set simulation.duration=1
    --no-figures)
  expect 0 "$apfc" run "$src/scenarios/iiwa14_table.yaml" "${sat[@]}" --out "$work/full" --quiet
  /usr/bin/python3 - "$work/full/summary.json" "$work/weak.urdf" <<'PY' || fail "limits"
import json, sys
s = json.load(open(sys.argv[1]))
f = s["run"]["faults"]
assert f["torque_limits"] and f["saturated_samples"] == 0, f
PY
  timeout 120 "$apfc" run "$src/scenarios/iiwa14_table.yaml" "${sat[@]}" --out "$work/weak" \
    --set robot.urdf="$work/weak.urdf" --quiet --keep-failed 2>"$work/err"
  /usr/bin/python3 - "$work/weak/summary.json" <<'PY' || fail "saturation: $(cat "$work/err")"
import json, sys
s = json.load(open(sys.argv[1]))
f = s["run"]["faults"]
assert f["saturated_samples"] > 0, f
if s["status"] == "ok":
    # the torque never beyond the largest effort (32 N m)
    assert s["metrics"]["max_abs_tau"] <= 32.0 + 1e-9, s["metrics"]["max_abs_tau"]
print("saturated samples", f["saturated_samples"], "status", s["status"])
PY
  ;;
*) fail "unknown case" ;;
esac
exit 0

#!/usr/bin/env bash
# Seed corpora of the fuzz targets from the source tree: fuzz/seeds.sh SOURCE_DIR OUT_DIR makes
# OUT_DIR/{urdf,scenario,model_args}.
set -euo pipefail
src=$1 out=$2
mkdir -p "$out/urdf" "$out/scenario" "$out/model_args"
cp "$src"/models/*.urdf "$out/urdf/"
# every seed shortened by an override: a task-space scenario's IK grid spans the duration, and
# an 8 s seed takes minutes to load under ASan on a loaded machine
for f in "$src"/scenarios/*.yaml; do
  { cat "$f"; printf '%%%%\nsimulation.duration=0.2\n'; } >"$out/scenario/$(basename "$f")"
  { cat "$f"; printf '%%%%\ncontroller.K_f=2\nsimulation.duration=0.2\n'; } >"$out/scenario/set-$(basename "$f")"
done
printf 'model\n--urdf\n%s/models/iiwa14.urdf\n--q\n0,0.7,0,-1.3,0,1.1,0\n' "$src" >"$out/model_args/iiwa"
printf 'model\n--urdf\n%s/models/planar3.urdf\n--q\n0.1,0.2,0.3\n--qd\n1,2,3\n--qdd\n0,0,1\n--gravity\n0,-9.81,0\n' \
  "$src" >"$out/model_args/planar3"

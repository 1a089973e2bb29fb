#!/usr/bin/env bash
# `cmake --install` into an empty prefix, the prefix moved elsewhere (nothing may depend on where
# it was installed) and the source tree hidden: the installed apfc runs the installed paper
# scenario with figures, `apfc study` finds its default scenario there, and find_package(apfc)
# gives the core with Eigen and Boost alone and the components on request.
# Usage: install_tree.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/hidden_source.sh"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
mv "$work/prefix" "$work/moved"
p=$work/moved
for f in bin/apfc share/apfc/figures.py share/apfc/scenarios/paper_2link.yaml \
  share/apfc/models/iiwa14.urdf share/doc/apfc/LICENSE; do
  [ -e "$p/$f" ] || { echo "install_tree: missing $f" >&2; exit 1; }
done
cd "$work"
hidden bash -c '
  set -euo pipefail
  p=$1 work=$2
  "$p/bin/apfc" --version
  "$p/bin/apfc" run "$p/share/apfc/scenarios/paper_2link.yaml" --out "$work/run" --quiet
  for f in trajectory.csv summary.json fig3.png fig5.png fig8.png; do
    [ -s "$work/run/$f" ] || { echo "install_tree: run: missing $f" >&2; exit 1; }
  done
  grep -q "\"status\": \"ok\"" "$work/run/summary.json"
  # a scenario naming its URDF by relative path, run from elsewhere
  "$p/bin/apfc" run "$p/share/apfc/scenarios/planar3_table.yaml" --set simulation.duration=0.5 \
    --no-figures --out "$work/planar" --quiet
  # the study default: the installed paper scenario
  "$p/bin/apfc" study kf --out "$work/study" --list >"$work/study.log" 2>&1
' _ "$p" "$work"
grep -q "$p/share/apfc/scenarios/paper_2link.yaml" "$work/study.log" ||
  { echo "install_tree: study default: $(head -5 "$work/study.log")" >&2; exit 1; }

# find_package: the core alone needs Eigen and Boost; components bring their dependencies
mkdir -p "$work/consumer"
cat >"$work/consumer/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.22)
project(consumer CXX)
find_package(apfc REQUIRED COMPONENTS ${WANT})
foreach(t apfc::apfc ${TARGETS})
  if(NOT TARGET ${t})
    message(FATAL_ERROR "no target ${t}")
  endif()
endforeach()
CM
configure() { cmake -S "$work/consumer" -B "$work/c-$1" -DCMAKE_PREFIX_PATH="$p" "${@:2}" >"$work/c-$1.log" 2>&1; }
configure all -DWANT="scenario;urdf;mujoco;study" \
  -DTARGETS="apfc::scenario;apfc::urdf;apfc::mujoco;apfc::study" ||
  { cat "$work/c-all.log"; exit 1; }
no_deps=(-DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON
  -DCMAKE_DISABLE_FIND_PACKAGE_urdfdom=ON -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON)
configure core "${no_deps[@]}" -DWANT= || { cat "$work/c-core.log"; exit 1; }
if configure scenario "${no_deps[@]}" -DWANT=scenario; then
  echo "install_tree: COMPONENTS scenario found without yaml-cpp" >&2
  exit 1
fi
echo "install_tree: ok"

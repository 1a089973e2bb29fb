#!/usr/bin/env bash
# The Debian package (cpack -G DEB from the build directory), unpacked with dpkg -x into a
# temporary root and run from there with the source tree hidden: the paper scenario with figures.
# Usage: deb_package.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/hidden_source.sh"
(cd "$build" && cpack -G DEB -B "$work/pkg" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/pkg/*.deb)
dpkg-deb -f "$deb" Package Version Depends
dpkg-deb -f "$deb" Depends | grep -q python3-matplotlib
dpkg -x "$deb" "$work/root"
r=$work/root/usr
cd "$work"
hidden bash -c '
  set -euo pipefail
  r=$1 work=$2
  "$r/bin/apfc" --version
  "$r/bin/apfc" run "$r/share/apfc/scenarios/paper_2link.yaml" --set simulation.duration=4 \
    --out "$work/run" --quiet
  for f in trajectory.csv summary.json fig3.png fig8.png; do
    [ -s "$work/run/$f" ] || { echo "deb_package: missing $f" >&2; exit 1; }
  done
' _ "$r" "$work"
echo "deb_package: ok ($(basename "$deb"))"

#!/usr/bin/env bash
# Installs apfc's build, test and figure dependencies from Debian 12 packages (nodejs and npm
# bundle the report page at build time, from web/package-lock.json; chromium runs its browser
# tests; clang-14 and libfuzzer-14-dev: the fuzz targets of .ci/run; build-essential brings
# dpkg-dev for cpack -G DEB).
# Idempotent: packages already present are skipped, and nothing is done when all are there.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libboost-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  liburdfdom-dev liborocos-kdl-dev libkdl-parser-dev
  libmujoco-dev
  python3-matplotlib python3-numpy
  pybind11-dev python3-dev python3-pytest jupyter-nbconvert python3-ipykernel python3-nbformat
  parallel
  chromium
  clang-14 libfuzzer-14-dev
  clang-format git
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# Node.js and npm from Debian, unless a node and an npm are already on the PATH (another
# distribution of Node.js ships its own npm, which Debian's npm package would conflict with)
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=""
if [ "$(id -u)" -ne 0 ]; then sudo_cmd="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo_cmd apt-get update -qq
$sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# The paper's scenario (section V) with its figures: results/paper_2link/{trajectory.csv,
# summary.json, fig3.png..fig8.png}. Sets everything up on a fresh Debian 12 machine and builds
# only what the run needs (the apfc tool and the libraries under it, no tests or benchmarks).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh apfc_cli
build/apps/apfc/apfc run scenarios/paper_2link.yaml --out results/paper_2link

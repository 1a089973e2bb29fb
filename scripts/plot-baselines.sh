#!/bin/sh
# Runs the paper scenario with the paper law and each baseline in both modes and plots the contact
# force side by side into docs/img/baselines_force.png (docs/baselines.md).
# Usage: scripts/plot-baselines.sh [BUILD_DIR] [OUT_DIR]
set -e
BUILD=${1:-build}
OUT=${2:-/tmp/apfc-baselines}
APFC="$BUILD/apps/apfc/apfc"
for c in paper impedance adaptive_sensor reduced_state; do
  "$APFC" run scenarios/paper_2link.yaml --set controller.type=$c --out "$OUT/continuous-$c" > /dev/null
  "$APFC" run scenarios/paper_2link.yaml --set controller.type=$c --set simulation.mode=sampled \
    --out "$OUT/sampled-$c" > /dev/null
done
/usr/bin/python3 - "$OUT" <<'PY'
import sys
import numpy as np, matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
out = sys.argv[1]
fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
for ax, mode, title in [(axes[0], "continuous", "continuous"), (axes[1], "sampled", "sampled 1 kHz")]:
    for name in ["paper", "impedance", "adaptive_sensor", "reduced_state"]:
        r = np.genfromtxt(f"{out}/{mode}-{name}/trajectory.csv", delimiter=",", names=True)
        ax.plot(r["t"], r["lambda_1"], lw=0.6, label=name)
    ax.axhline(6.0, color="k", ls="--", lw=0.8, label="lambda_d")
    ax.set_ylim(0, 24)
    ax.set_ylabel("lambda [N]")
    ax.set_title(title)
    ax.grid(alpha=0.3)
axes[0].legend(loc="upper right", fontsize=8, ncol=3)
axes[1].set_xlabel("time t [s]")
fig.suptitle("Contact force on the paper scenario: paper law and baselines")
fig.tight_layout()
fig.savefig("docs/img/baselines_force.png", dpi=90)
PY

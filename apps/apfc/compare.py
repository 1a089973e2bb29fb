#!/usr/bin/python3
"""Overlay figures of an `apfc compare` directory, drawn from each controller's trajectory.csv.

usage: compare.py DIR [--out DIR]

Reads DIR/comparison.json and DIR/<name>/trajectory.csv; writes
  compare_position_error.png  |q - q_d| (2-norm) against time, one line per controller
  compare_force.png           lambda_1 of each controller with lambda_d,1 (dashed)
  compare_torque.png          |tau| (2-norm) against time
Runs that failed have no CSV and are left out (their row in comparison.md says why).
"""
import argparse
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figures import indexed, read_csv  # noqa: E402  (beside this script, here and installed)


def norm(rows):
    return [math.sqrt(sum(v * v for v in vals)) for vals in zip(*rows)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    out = args.out or args.dir
    with open(os.path.join(args.dir, "comparison.json")) as f:
        cmp = json.load(f)
    runs = []
    for c in cmp["controllers"]:
        path = os.path.join(args.dir, c["dir"], "trajectory.csv")
        if c["status"] == "ok" and os.path.exists(path):
            runs.append((c["name"], read_csv(path)))
    t_tr = cmp.get("t_transient", 0.0)

    fig, ax = plt.subplots(figsize=(8, 4))
    for name, cols in runs:
        q, qd = indexed(cols, "q"), indexed(cols, "qd")
        err = norm([[a - b for a, b in zip(x, y)] for x, y in zip(q, qd)])
        ax.semilogy(cols["t"], [max(e, 1e-12) for e in err], label=name, lw=1)
    ax.axvline(t_tr, color="gray", ls=":", lw=1, label="end of transient")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("|q - q_d| [rad]")
    ax.set_title("Position error")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "compare_position_error.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4))
    # the y range of the settled part (the start-up spike would hide the differences)
    settled = []
    for k, (name, cols) in enumerate(runs):
        ax.plot(cols["t"], cols["lambda_1"], label=f"{name}: lambda_1", lw=1)
        if k == 0:
            ax.plot(cols["t"], cols["lambda_d_1"], "k--", lw=1, label="lambda_d,1")
        t0 = cols["t"][0] + min(1.0, 0.1 * (cols["t"][-1] - cols["t"][0]))
        settled += [v for t, v in zip(cols["t"], cols["lambda_1"]) if t >= t0]
        settled += cols["lambda_d_1"]
    if settled:
        lo, hi = min(settled), max(settled)
        pad = 0.1 * (hi - lo) + 1e-3
        ax.set_ylim(lo - pad, hi + pad)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("lambda_1 [N]")
    ax.set_title("Contact force and its set-point")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "compare_force.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4))
    for name, cols in runs:
        ax.plot(cols["t"], norm(indexed(cols, "tau")), label=name, lw=1)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("|tau| [N m]")
    ax.set_title("Joint torque")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "compare_torque.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Figures of one apfc run, mirroring the paper's Figs. 3-8, drawn from the run's own CSV.

usage: figures.py RUN_DIR [--out DIR]

Reads RUN_DIR/trajectory.csv and RUN_DIR/summary.json; writes fig3.png ... fig8.png:
  fig3 joint position error, fig4 joint velocity error, fig5 normal contact force and its desired
  value, fig6 force estimation error, fig7 parameter estimates (with the true values), fig8 input
  torques. With more than two joints each joint gets its own panel.
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        cols = {h: [] for h in header}
        for row in reader:
            for h, v in zip(header, row):
                cols[h].append(float(v))
    return cols


def tex_safe(text):
    """A user's text for a title: matplotlib reads $...$ as mathtext (a name like "$x^$" fails)."""
    return str(text).replace("$", r"\$")


def indexed(cols, base):
    out, i = [], 1
    while f"{base}_{i}" in cols:
        out.append(cols[f"{base}_{i}"])
        i += 1
    return out


def panels(k, title, per_panel):
    """One axis when k <= 2 (series overlaid), else one panel per series."""
    if k <= 2 or not per_panel:
        fig, ax = plt.subplots(figsize=(7, 4))
        return fig, [ax] * max(k, 1)
    rows = (k + 1) // 2
    fig, axes = plt.subplots(rows, 2, figsize=(10, 2.2 * rows), sharex=True, squeeze=False)
    flat = [a for row in axes for a in row]
    for a in flat[k:]:
        a.set_visible(False)
    return fig, flat[:k]


def finish(fig, axes, title, ylabel, path):
    for a in set(axes):
        a.grid(True, alpha=0.3)
        a.legend(loc="best", fontsize=8)
        a.set_ylabel(ylabel)
    for a in axes[-2:]:
        a.set_xlabel("time t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", default=None, help="where to write the PNGs (default: RUN_DIR)")
    args = ap.parse_args()
    out = args.out or args.run_dir
    cols = read_csv(os.path.join(args.run_dir, "trajectory.csv"))
    with open(os.path.join(args.run_dir, "summary.json")) as f:
        summary = json.load(f)
    name = tex_safe(summary.get("scenario", {}).get("name", ""))
    t = cols["t"]
    q, qd = indexed(cols, "q"), indexed(cols, "qd")
    dq, dqd = indexed(cols, "dq"), indexed(cols, "dqd")
    lam, lam_hat, lam_d = indexed(cols, "lambda"), indexed(cols, "lambda_hat"), indexed(cols, "lambda_d")
    theta = indexed(cols, "theta_hat")
    tau = indexed(cols, "tau")
    n, r = len(q), len(lam)

    fig, axes = panels(n, "", True)
    for i in range(n):
        axes[i].plot(t, [a - b for a, b in zip(q[i], qd[i])], lw=0.8, label=f"q{i+1} - q{i+1}d")
    finish(fig, axes, f"Fig. 3: joint position error ({name})", "[rad]", os.path.join(out, "fig3.png"))

    fig, axes = panels(n, "", True)
    for i in range(n):
        axes[i].plot(t, [a - b for a, b in zip(dq[i], dqd[i])], lw=0.8, label=f"dq{i+1} - dq{i+1}d")
    finish(fig, axes, f"Fig. 4: joint velocity error ({name})", "[rad/s]", os.path.join(out, "fig4.png"))

    fig, axes = panels(r, "", True)
    for j in range(r):
        axes[j].plot(t, lam[j], lw=0.6, label=f"lambda{j+1} (true contact force)")
        axes[j].plot(t, lam_d[j], "k--", lw=1.0, label=f"lambda{j+1}_d (desired)")
    finish(fig, axes, f"Fig. 5: normal contact force ({name})", "[N]", os.path.join(out, "fig5.png"))

    fig, axes = panels(r, "", True)
    for j in range(r):
        axes[j].plot(t, [a - b for a, b in zip(lam[j], lam_hat[j])], lw=0.6,
                     label=f"lambda{j+1} - lambda_hat{j+1}")
    finish(fig, axes, f"Fig. 6: force estimation error ({name})", "[N]", os.path.join(out, "fig6.png"))

    names = summary.get("model", {}).get("parameter_names", [f"theta{i+1}" for i in range(len(theta))])
    truth = summary.get("model", {}).get("true_parameters", [])
    k = len(theta)
    fig, axes = panels(k, "", k > 4)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i in range(k):
        c = colors[i % len(colors)]
        axes[i].plot(t, theta[i], lw=1.0, color=c, label=f"{names[i]} estimate")
        if i < len(truth):
            axes[i].axhline(truth[i], color=c, ls="--", lw=0.8, label=f"{names[i]} true")
    unit = "[kg]" if all(s.startswith("m") for s in names) else "[SI]"
    finish(fig, axes, f"Fig. 7: parameter estimates ({name})", unit, os.path.join(out, "fig7.png"))

    fig, axes = panels(n, "", True)
    for i in range(n):
        axes[i].plot(t, tau[i], lw=0.5, label=f"tau{i+1}")
    finish(fig, axes, f"Fig. 8: input torques ({name})", "[N m]", os.path.join(out, "fig8.png"))

    # MuJoCo plant: the contact force MuJoCo measures, the controller's estimate and the set-point
    plant = summary.get("plant", {})
    if plant.get("type") == "mujoco":
        fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True,
                                 gridspec_kw={"height_ratios": [2, 1]})
        for j in range(r):
            axes[0].plot(t, lam[j], lw=0.6, label=f"lambda{j+1}: MuJoCo contact force")
            axes[0].plot(t, lam_hat[j], lw=0.8, ls=":", label=f"lambda_hat{j+1}: estimate")
            axes[0].plot(t, lam_d[j], "k--", lw=1.0, label=f"lambda{j+1}_d: desired")
            axes[1].plot(t, [a - b for a, b in zip(lam[j], lam_hat[j])], lw=0.6,
                         label=f"lambda{j+1} - lambda_hat{j+1}")
        for ev in plant.get("contact_events", []):
            end = ev.get("regained_at") or t[-1]
            for ax in axes:
                ax.axvspan(ev["t"], end, color="red", alpha=0.15, lw=0)
        if plant.get("contact_events"):
            axes[0].plot([], [], color="red", alpha=0.3, lw=6, label="no contact")
        axes[0].set_ylabel("[N]")
        axes[1].set_ylabel("[N]")
        axes[1].set_xlabel("time t [s]")
        for ax in axes:
            ax.grid(True, alpha=0.3)
            ax.legend(loc="best", fontsize=8)
        fig.suptitle(f"MuJoCo contact force, estimate and set-point ({name}, "
                     f"{plant.get('contact', '')} contact, {plant.get('contact_losses', 0)} losses)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig_mujoco_force.png"), dpi=110)
        plt.close(fig)

    # this run beside the comparison run (report.compare_with): force and its estimate
    cdir = os.path.join(args.run_dir, "compare")
    if os.path.exists(os.path.join(cdir, "trajectory.csv")):
        other = read_csv(os.path.join(cdir, "trajectory.csv"))
        with open(os.path.join(cdir, "summary.json")) as f:
            oname = tex_safe(json.load(f).get("scenario", {}).get("name", "comparison"))
        fig, axes = plt.subplots(1, 2, figsize=(12, 4), sharey=True)
        for ax, cols_, label in ((axes[0], other, oname), (axes[1], cols, name)):
            ax.plot(cols_["t"], cols_["lambda_1"], lw=0.6, label="lambda (true contact force)")
            ax.plot(cols_["t"], cols_["lambda_hat_1"], lw=0.8, ls=":", label="lambda_hat (estimate)")
            ax.plot(cols_["t"], cols_["lambda_d_1"], "k--", lw=1.0, label="lambda_d (desired)")
            ax.set_title(label)
            ax.set_xlabel("time t [s]")
            ax.grid(True, alpha=0.3)
            ax.legend(loc="best", fontsize=8)
        axes[0].set_ylabel("[N]")
        lo = min(min(cols["lambda_d_1"]), min(other["lambda_d_1"]))
        axes[0].set_ylim(lo - 8, lo + 12)
        fig.suptitle("Contact force and its estimate, side by side")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fig_compare.png"), dpi=110)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())

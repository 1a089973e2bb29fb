#!/usr/bin/python3
"""Figures of one apfc run, mirroring the paper's Figs. 3-8, drawn from the run's own CSV.

usage: figures.py RUN_DIR [--out DIR]

Reads RUN_DIR/trajectory.csv and RUN_DIR/summary.json; writes fig3.png ... fig8.png:
  fig3 joint position error, fig4 joint velocity error, fig5 normal contact force and its desired
  value (a start-up spike clipped, its extreme annotated and shown whole in an inset), fig6 force
  estimation error, fig7 parameter estimates (with the true values; more than six parameters are
  drawn per link, each over its true value), fig8 input torques. With more than two joints each
  joint gets its own panel. A task-space run (trajectory.type: task) with RUN_DIR/tool_path.csv
  also gets fig_tool_path.png: the tool point's path seen along the constraint normal, and its
  error along the normal. A contact task (phases:) has its phases shaded and the detector's
  contact and release marked on every figure, and fig_phases.png (phase_figures.py).
"""
import argparse
import csv
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from phase_figures import PHASES, fig_phases, mark_phases  # noqa: E402  (beside this script)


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
    mark_phases(axes)
    for a in set(axes):
        a.grid(True, alpha=0.3)
        a.legend(loc="best", fontsize=8)
        a.set_ylabel(ylabel)
    for a in axes[-2:]:
        a.set_xlabel("time t [s]")
    fig.suptitle(title)
    # room for the title above the first row, whatever the figure's height
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.3 / fig.get_figheight()))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def robust_range(values, t, t_skip):
    """The range of values after t_skip (the start-up transient), padded; None if empty."""
    tail = [v for v, tt in zip(values, t) if tt >= t_skip]
    if not tail:
        return None
    lo, hi = min(tail), max(tail)
    pad = 0.15 * (hi - lo) + 0.5
    return lo - pad, hi + pad


def clip_spike(ax, t, y, also=(), label_unit="N"):
    """Clips the axis to the range after the first 2 % of the run (and of the series in also,
    such as the set-point); a start-up spike outside it is annotated with its extreme and drawn
    whole in an inset."""
    t_skip = t[0] + 0.02 * (t[-1] - t[0])
    rng = robust_range(y, t, t_skip)
    if rng is None:
        return
    lo, hi = rng
    for other in also:
        lo, hi = min(lo, min(other) - 0.5), max(hi, max(other) + 0.5)
    out = [(tt, v) for tt, v in zip(t, y) if v < lo or v > hi]
    if not out:
        return
    ax.set_ylim(lo, hi)
    tx, vx = max(out, key=lambda p: abs(p[1]))
    below = vx < lo
    ax.plot([tx], [lo if below else hi], "v" if below else "^", color="C3", ms=7, clip_on=False)
    ax.text(0.03, 0.1 if below else 0.9, f"clipped at t = {tx:.3f} s: {vx:.1f} {label_unit} "
            "(whole in the inset)", transform=ax.transAxes, fontsize=8, color="C3",
            va="bottom" if below else "top")
    ins = ax.inset_axes([0.08, 0.2, 0.26, 0.3] if below else [0.08, 0.5, 0.26, 0.3])
    t_end = min(t[-1], tx + max(0.1, 0.02 * (t[-1] - t[0])) * 3)
    idx = [i for i, tt in enumerate(t) if tt <= t_end]
    ins.plot([t[i] for i in idx], [y[i] for i in idx], lw=0.7)
    ins.set_title("start, unclipped", fontsize=7)
    ins.tick_params(labelsize=6)
    ins.grid(True, alpha=0.3)


def link_of(name):
    """The link index of a parameter name such as Izz3R or m2, else None."""
    m = re.match(r"^[A-Za-z]+?(\d+)R?$", name)
    return int(m.group(1)) if m else None


def fig7_per_link(t, theta, names, truth, title, path):
    """Many parameters: one panel per link, each estimate over its true value (1 = exact)."""
    links = {}
    for i, nm in enumerate(names):
        links.setdefault(link_of(nm), []).append(i)
    keys = sorted(links, key=lambda k: (k is None, k or 0))
    cols = 2
    rows = (len(keys) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(12, 2.6 * rows + 0.6), sharex=True,
                             squeeze=False)
    flat = [a for row in axes for a in row]
    for a in flat[len(keys):]:
        a.set_visible(False)
    for a, key in zip(flat, keys):
        zero = []
        for i in links[key]:
            tr = truth[i] if i < len(truth) else 0.0
            if abs(tr) > 1e-12:
                a.plot(t, [v / tr for v in theta[i]], lw=0.9, label=names[i])
            else:
                zero.append(f"{names[i]} {max(abs(v) for v in theta[i]):.1e}")
        a.axhline(1.0, color="k", ls="--", lw=0.8)
        head = f"link {key}" if key is not None else "other"
        # true value 0: no ratio; the largest |estimate| instead
        note = ("\ntrue 0, max |estimate|: " + ", ".join(zero)) if zero else ""
        a.set_title(head + note, fontsize=9 if not zero else 7.5)
        a.set_ylabel("estimate / true")
        a.grid(True, alpha=0.3)
        a.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize=7, frameon=False)
    for a in flat[max(0, len(keys) - cols):len(keys)]:
        a.set_xlabel("time t [s]")
        a.xaxis.set_tick_params(labelbottom=True)
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.3 / fig.get_figheight()))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fig_tool_path(run_dir, out, name):
    """Task-space runs: the tool point's path seen along the constraint normal (top view of a
    table) and its error along the normal."""
    tp = os.path.join(run_dir, "tool_path.csv")
    if not os.path.exists(tp):
        return
    c = read_csv(tp)
    # the view: drop the axis the path varies least along (the normal, for a plane)
    spans = [max(c[k]) - min(c[k]) for k in ("x_d", "y_d", "z_d")]
    drop = spans.index(min(spans))
    ax_names = [a for i, a in enumerate("xyz") if i != drop]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), gridspec_kw={"width_ratios": [1, 1.4]})
    a, b = ax_names
    axes[0].plot(c[a + "_d"], c[b + "_d"], "k--", lw=1.0, label="desired")
    axes[0].plot(c[a], c[b], lw=0.8, label="tool point")
    axes[0].plot([c[a][0]], [c[b][0]], "o", ms=4, color="C1", label="start")
    axes[0].set_aspect("equal", adjustable="datalim")
    axes[0].set_xlabel(f"{a} [m]")
    axes[0].set_ylabel(f"{b} [m]")
    axes[0].set_title(f"path seen along {'xyz'[drop]} (top view)", fontsize=10)
    err = [1e3 * ((x - xd) ** 2 + (y - yd) ** 2 + (z - zd) ** 2) ** 0.5
           for x, y, z, xd, yd, zd in zip(c["x"], c["y"], c["z"], c["x_d"], c["y_d"], c["z_d"])]
    axes[1].plot(c["t"], err, lw=0.7, label="|p - p_d|")
    axes[1].plot(c["t"], c["e_n_mm"], lw=0.7, label="along the normal (e_n)")
    axes[1].set_xlabel("time t [s]")
    axes[1].set_ylabel("[mm]")
    axes[1].set_title("tool point error", fontsize=10)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    fig.suptitle(f"Tool path ({name})")
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    fig.savefig(os.path.join(out, "fig_tool_path.png"), dpi=110)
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
    PHASES["phases"] = [p for p in summary.get("phases", []) if p.get("ran", True)]
    PHASES["events"] = summary.get("events", {})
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
        clip_spike(axes[j], t, lam[j], also=[lam_d[j]])
    finish(fig, axes, f"Fig. 5: normal contact force ({name})", "[N]", os.path.join(out, "fig5.png"))

    fig, axes = panels(r, "", True)
    for j in range(r):
        axes[j].plot(t, [a - b for a, b in zip(lam[j], lam_hat[j])], lw=0.6,
                     label=f"lambda{j+1} - lambda_hat{j+1}")
    finish(fig, axes, f"Fig. 6: force estimation error ({name})", "[N]", os.path.join(out, "fig6.png"))

    names = summary.get("model", {}).get("parameter_names", [f"theta{i+1}" for i in range(len(theta))])
    truth = summary.get("model", {}).get("true_parameters", [])
    k = len(theta)
    if k > 6:
        fig7_per_link(t, theta, names, truth,
                      f"Fig. 7: parameter estimates over their true values ({name})",
                      os.path.join(out, "fig7.png"))
        k = 0
    fig, axes = panels(k, "", k > 4) if k else (None, [])
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i in range(k):
        c = colors[i % len(colors)]
        axes[i].plot(t, theta[i], lw=1.0, color=c, label=f"{names[i]} estimate")
        if i < len(truth):
            axes[i].axhline(truth[i], color=c, ls="--", lw=0.8, label=f"{names[i]} true")
    if k:
        unit = "[kg]" if all(s.startswith("m") for s in names) else "[SI]"
        finish(fig, axes, f"Fig. 7: parameter estimates ({name})", unit,
               os.path.join(out, "fig7.png"))

    fig, axes = panels(n, "", True)
    for i in range(n):
        axes[i].plot(t, tau[i], lw=0.5, label=f"tau{i+1}")
    finish(fig, axes, f"Fig. 8: input torques ({name})", "[N m]", os.path.join(out, "fig8.png"))

    if summary.get("scenario", {}).get("trajectory", {}).get("type") == "task":
        fig_tool_path(args.run_dir, out, name)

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

    if PHASES["phases"] and "contact_mujoco" in cols:
        fig_phases(t, cols, summary, name, out)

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

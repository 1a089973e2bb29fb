"""The phases of a contact task (issue 12) on apfc's figures: shading per phase, the detector's
contact and release marked, and fig_phases.png (MuJoCo's force and the detector's estimate, MuJoCo's
contact intervals beside the detector's). Imported by figures.py."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# a contact task's phases (summary.json "phases", "events"); set by main, drawn by finish
PHASES = {"phases": [], "events": {}}
PHASE_COLORS = {"move": "#dddddd", "excite": "#f3e0b5", "hold": "#eeeeee", "approach": "#cfe3f5",
                "ramp": "#f5cfcf", "press": "#f7b9b9", "release": "#e7d4f3", "retract": "#d4f0d4"}


def mark_phases(axes, label=True):
    """Shades each phase of a contact task and marks the detector's contact and release."""
    phases, events = PHASES["phases"], PHASES["events"]
    if not phases:
        return
    for a in set(axes):
        for p in phases:
            if p.get("start") is None:
                continue
            a.axvspan(p["start"], p["end"], color=PHASE_COLORS.get(p["kind"], "#eeeeee"),
                      alpha=0.5, lw=0, zorder=0)
        for key, color, text in (("contact_detected_at", "green", "contact detected"),
                                 ("release_detected_at", "purple", "release detected"),
                                 ("contact_lost_at", "red", "contact lost"),
                                 ("first_contact_at", "black", "MuJoCo first contact")):
            if events.get(key) is not None:
                a.axvline(events[key], color=color, lw=0.8, ls=":" if key == "first_contact_at"
                          else "-", label=text if label and a is axes[0] else None)
    if label:
        top = axes[0]
        for p in phases:
            if p.get("start") is not None and p["end"] - p["start"] > 0.02 * (
                    phases[-1]["end"] or 1.0):
                top.text(0.5 * (p["start"] + p["end"]), 1.0, p["name"], rotation=90, fontsize=6,
                         ha="center", va="top", transform=top.get_xaxis_transform())


def intervals(t, flags):
    """[(start, end)] where flags is nonzero."""
    out, start = [], None
    for ti, f in zip(t, flags):
        if f and start is None:
            start = ti
        elif not f and start is not None:
            out.append((start, ti))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out


def fig_phases(t, cols, summary, name, out):
    """A contact task: MuJoCo's force and the detector's estimate over the phases, and MuJoCo's
    contact intervals beside the detector's."""
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True,
                             gridspec_kw={"height_ratios": [3, 1]})
    axes[0].plot(t, cols["lambda_1"], lw=0.6, label="MuJoCo contact force")
    axes[0].plot(t, cols["lambda_detector"], lw=0.6, ls=":", label="detector's estimate - bias")
    axes[0].plot(t, cols["lambda_d_1"], "k--", lw=0.8, label="lambda_d")
    det = summary.get("events", {}).get("detector", {})
    if det.get("on_threshold"):
        axes[0].axhline(det["on_threshold"], color="green", lw=0.5, ls="--", label="threshold on")
    mark_phases([axes[0]])
    for a, b in intervals(t, cols["contact_mujoco"]):
        axes[1].plot([a, b], [1, 1], color="black", lw=6, solid_capstyle="butt")
    detected, start = [], None
    for e in summary.get("events", {}).get("log", []):
        if e["event"] == "contact_detected" and start is None:
            start = e["t"]
        elif e["event"] == "contact_released" and start is not None:
            detected.append((start, e["t"]))
            start = None
    if start is not None:
        detected.append((start, t[-1]))
    for a, b in detected:
        axes[1].plot([a, b], [0, 0], color="green", lw=6, solid_capstyle="butt")
    axes[1].set_yticks([0, 1])
    axes[1].set_yticklabels(["detector", "MuJoCo"])
    axes[1].set_ylim(-0.6, 1.6)
    axes[1].set_xlabel("time t [s]")
    axes[0].set_ylabel("[N]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper left", fontsize=7)
    fig.suptitle(f"Contact task: phases, force and contact intervals ({name})")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig_phases.png"), dpi=110)
    plt.close(fig)

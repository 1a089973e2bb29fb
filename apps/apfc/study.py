#!/usr/bin/python3
"""The key relation of an `apfc study`, drawn from its study.json.

usage: study.py STUDY_JSON [--out PNG]

One panel per metric in figure.y, against parameter figure.x, one line (or bar group, when x is
categorical) per value of figure.series. Failed cases have no point; they are named in the title.
Writes study.png beside study.json unless --out says otherwise.
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study_json")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    with open(args.study_json) as f:
        st = json.load(f)
    out = args.out or os.path.join(os.path.dirname(os.path.abspath(args.study_json)), "study.png")
    fig_spec = st["figure"]
    xkey, skey, ys = fig_spec["x"], fig_spec["series"], fig_spec["y"]
    headers = {m["key"]: m["header"] for m in st["metrics"]}
    cases = st["cases"]
    series = []
    for c in cases:
        s = c["params"][skey]
        if s not in series:
            series.append(s)
    xs = []
    for c in cases:
        x = c["params"][xkey]
        if x not in xs:
            xs.append(x)
    failed = [c["id"] for c in cases if c["status"] != "ok"]

    fig, axes = plt.subplots(1, len(ys), figsize=(5.2 * len(ys), 4.2), squeeze=False)
    for ax, y in zip(axes[0], ys):
        width = 0.8 / max(len(series), 1)
        for k, s in enumerate(series):
            pts = [(c["params"][xkey], c["metrics"].get(y)) for c in cases
                   if c["params"][skey] == s and c["status"] == "ok"
                   and c["metrics"].get(y) is not None]
            if fig_spec["categorical"]:
                pos = [xs.index(x) + (k - (len(series) - 1) / 2) * width for x, _ in pts]
                ax.bar(pos, [v for _, v in pts], width=width, label=f"{skey} = {s}")
            else:
                pts.sort(key=lambda p: float(p[0]))
                ax.plot([float(x) for x, _ in pts], [v for _, v in pts], "o-", ms=4,
                        label=f"{skey} = {s}")
        if fig_spec["categorical"]:
            ax.set_xticks(range(len(xs)))
            ax.set_xticklabels(xs, rotation=25, ha="right", fontsize=7)
        elif fig_spec["logx"]:
            numeric = [float(x) for x in xs]
            if min(numeric) > 0:
                ax.set_xscale("log")
            else:
                positive = [v for v in numeric if v > 0]
                ax.set_xscale("symlog", linthresh=min(positive) if positive else 1.0)
        if fig_spec["logy"]:
            ax.set_yscale("log")
        ax.set_xlabel(xkey)
        ax.set_ylabel(headers.get(y, y))
        ax.grid(True, alpha=0.3, which="both")
        ax.legend(fontsize=7)
    title = f"study {st['study']}: {st['title']}"
    if failed:
        title += f"\nfailed: {', '.join(failed[:6])}{' ...' if len(failed) > 6 else ''}"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()

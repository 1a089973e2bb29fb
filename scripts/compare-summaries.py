#!/usr/bin/env python3
"""Compare the summary metrics of scenario runs with a baseline.

usage: compare-summaries.py BASELINE_DIR RUN_DIR [--rtol 0.01] [--atol 1e-12] [NAME ...]

BASELINE_DIR/<name>/summary.json and RUN_DIR/<name>/summary.json (the output of
`apfc run scenarios/<name>.yaml --out DIR/<name>`). Every number under "metrics" and "mujoco"
must agree: |new - old| <= rtol * max(|new|, |old|) + atol; the "status" must be the same; null
stays null. Without NAMEs every scenario of BASELINE_DIR is compared. Prints one line per
scenario (the worst relative difference and its key) and every failing key; exit 1 on a failure,
2 on a missing file.
"""
import argparse
import json
import math
import os
import sys


def numbers(tree, prefix=""):
    """Flattened {key: value} of the numbers (and nulls) in a JSON tree."""
    out = {}
    if isinstance(tree, dict):
        for k, v in tree.items():
            out.update(numbers(v, f"{prefix}{k}."))
    elif isinstance(tree, list):
        for i, v in enumerate(tree):
            out.update(numbers(v, f"{prefix}{i}."))
    elif tree is None or isinstance(tree, (int, float)) and not isinstance(tree, bool):
        out[prefix[:-1]] = tree
    return out


def compare(old, new, rtol, atol):
    """(worst relative difference, its key, failing keys) of two summaries."""
    fails, worst, worst_key = [], 0.0, ""
    if old.get("status") != new.get("status"):
        fails.append(f"status: {old.get('status')} -> {new.get('status')}")
    a = numbers({k: old.get(k) for k in ("metrics", "mujoco") if k in old})
    b = numbers({k: new.get(k) for k in ("metrics", "mujoco") if k in new})
    for key in sorted(set(a) | set(b)):
        x, y = a.get(key, "missing"), b.get(key, "missing")
        if x is None or y is None or x == "missing" or y == "missing":
            if x != y:
                fails.append(f"{key}: {x} -> {y}")
            continue
        if math.isnan(x) or math.isnan(y):
            if not (math.isnan(x) and math.isnan(y)):
                fails.append(f"{key}: {x} -> {y}")
            continue
        scale = max(abs(x), abs(y))
        rel = abs(x - y) / scale if scale > 0 else 0.0
        if rel > worst:
            worst, worst_key = rel, key
        if abs(x - y) > rtol * scale + atol:
            fails.append(f"{key}: {x:.9g} -> {y:.9g} (relative {rel:.2e})")
    return worst, worst_key, fails


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("baseline")
    ap.add_argument("run")
    ap.add_argument("names", nargs="*")
    ap.add_argument("--rtol", type=float, default=0.01)
    ap.add_argument("--atol", type=float, default=1e-12)
    args = ap.parse_args()
    names = args.names or sorted(
        d for d in os.listdir(args.baseline)
        if os.path.isfile(os.path.join(args.baseline, d, "summary.json")))
    failed = False
    for name in names:
        paths = [os.path.join(d, name, "summary.json") for d in (args.baseline, args.run)]
        for p in paths:
            if not os.path.isfile(p):
                print(f"{p}: missing", file=sys.stderr)
                sys.exit(2)
        old, new = (json.load(open(p)) for p in paths)
        worst, key, fails = compare(old, new, args.rtol, args.atol)
        print(f"{name}: {'FAIL' if fails else 'ok'}, worst relative difference {worst:.2e}"
              + (f" ({key})" if key else ""))
        for f in fails:
            print(f"  {f}")
        failed = failed or bool(fails)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

"""Overhead of apfc.Controller.update called from Python against the C++ call (two-link, paper
law), both measured in one session: bench_core's Google Benchmark medians of
BM_SampledUpdate_TwoLink (SampledController::update) and BM_ConstrainedReference_TwoLink (the
reference evaluation that Controller.update also does), and a timeit median of ctrl.update.

usage: PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_update.py build/bench/bench_core
"""
import json
import pathlib
import statistics
import subprocess
import sys
import timeit

import numpy as np

import apfc

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cpp_medians(bench_core):
    out = subprocess.run(
        [bench_core, "--benchmark_filter=^BM_(SampledUpdate|ConstrainedReference)_TwoLink$",
         "--benchmark_repetitions=15", "--benchmark_report_aggregates_only=true",
         "--benchmark_format=json"], capture_output=True, text=True, check=True)
    med = {}
    for b in json.loads(out.stdout)["benchmarks"]:
        if b.get("aggregate_name") == "median":
            scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
            med[b["run_name"]] = b["real_time"] * scale  # microseconds
    return med


def python_median():
    sc = apfc.load_scenario(ROOT / "scenarios" / "paper_2link.yaml")
    ctrl = apfc.Controller.from_scenario(sc)
    q, qd = sc.q0.copy(), np.array([0.3, -0.6])  # the state of BM_SampledUpdate_TwoLink
    state = {"t": 0.5}

    def call():
        ctrl.update(state["t"], q, qd)
        state["t"] += 1e-6  # stay inside one Taylor interval, as the C++ benchmark

    number = 20000
    runs = timeit.repeat(call, number=number, repeat=15)
    # the closure's own cost (a dict update and a call), measured alike and subtracted
    def empty():
        state["t"] += 1e-6
    base = timeit.repeat(empty, number=number, repeat=15)
    return (statistics.median(runs) / number * 1e6, statistics.median(base) / number * 1e6)


def main():
    cpp = cpp_medians(sys.argv[1])
    py_call, harness = python_median()
    upd = cpp["BM_SampledUpdate_TwoLink"]
    ref = cpp["BM_ConstrainedReference_TwoLink"]
    py = py_call - harness
    print("C++  SampledController::update        %.3f us (Google Benchmark median)" % upd)
    print("C++  reference evaluation             %.3f us (Google Benchmark median)" % ref)
    print("C++  update + reference               %.3f us" % (upd + ref))
    print("Py   ctrl.update(t, q, qd)            %.3f us (timeit median, harness %.3f us removed)"
          % (py, harness))
    print("overhead above C++                    %.3f us   ratio %.2f" % (py - upd - ref,
                                                                          py / (upd + ref)))


if __name__ == "__main__":
    main()

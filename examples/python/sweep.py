"""A K_f sweep of the paper scenario, the runs in parallel threads over the machine's cores
(apfc.run releases the GIL). Prints the force error per K_f and writes sweep.csv.

usage: sweep.py [K_f ...]      (default: 0.5 1 2 4 8)
"""
import concurrent.futures
import csv
import os
import pathlib
import sys

import apfc

SCENARIO = pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "paper_2link.yaml"


def case(kf):
    """One run at K_f = kf; returns its force metrics."""
    res = apfc.run(apfc.load_scenario(SCENARIO, {"controller.K_f": kf}))
    m = res.summary["metrics"]
    return {"K_f": kf,
            "max_force_error_2nd_half": m["max_abs_lambda_minus_lambda_d_second_half"],
            "rms_force_error_2nd_half": m["rms_lambda_minus_lambda_d_second_half"],
            "max_estimation_error_2nd_half": m["max_abs_lambda_minus_lambda_hat_second_half"],
            "wall_time_s": res.summary["run"]["wall_time_s"]}


def main():
    gains = [float(a) for a in sys.argv[1:]] or [0.5, 1.0, 2.0, 4.0, 8.0]
    workers = os.cpu_count() or 1
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        rows = list(pool.map(case, gains))  # in the order of gains
    print("%6s %14s %14s %14s" % ("K_f", "max|f-f_d| N", "rms|f-f_d| N", "max|f-f^| N"))
    for r in rows:
        print("%6g %14.5f %14.5f %14.5f" % (r["K_f"], r["max_force_error_2nd_half"],
                                           r["rms_force_error_2nd_half"],
                                           r["max_estimation_error_2nd_half"]))
    with open("sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("sweep.csv written (%d runs on %d threads)" % (len(rows), workers))


if __name__ == "__main__":
    main()

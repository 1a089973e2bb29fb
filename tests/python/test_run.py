# apfc.run against `apfc run`: the same trajectory to the last digit, the same summary and files,
# the trajectory shared with the C++ log, and the GIL released while running.
import json
import os
import threading
import time

import numpy as np
import pytest

import apfc
from conftest import scenario_path

TIMING_KEYS = ("wall_time_s", "real_time_factor", "controller_time_s",
               "controller_time_per_call_s")


def without_timing(summary):
    run = {k: v for k, v in summary["run"].items() if k not in TIMING_KEYS}
    return dict(summary, run=run)


def test_paper_run_equals_cli_csv(cli, tmp_path):
    path = scenario_path("paper_2link.yaml")
    done = cli("run", path, "--out", str(tmp_path / "cli"), "--no-figures", "--quiet")
    assert done.returncode == 0, done.stderr
    res = apfc.run(apfc.load_scenario(path))
    res.write(tmp_path / "py", figures=False)
    cli_csv = (tmp_path / "cli" / "trajectory.csv").read_text()
    assert (tmp_path / "py" / "trajectory.csv").read_text() == cli_csv
    # the in-memory trajectory itself, printed as the CSV prints it, is the CLI's text
    header, *rows = cli_csv.splitlines()
    assert header.split(",") == list(res.trajectory)
    table = res.table
    assert len(rows) == table.shape[0] > 1000
    for k in (0, 1, len(rows) // 2, len(rows) - 1):
        assert ",".join("%.12g" % v for v in table[k]) == rows[k]
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert without_timing(res.summary) == without_timing(cli_summary)


def test_trajectory_shares_the_log(tmp_path):
    sc = apfc.load_scenario(scenario_path("paper_2link.yaml"), {"simulation.duration": 0.5})
    res = apfc.run(sc)
    tr = res.trajectory
    assert list(tr)[:3] == ["t", "q_1", "q_2"]
    table = res.table
    for j, name in enumerate(res.columns):
        assert np.shares_memory(tr[name], table)
        np.testing.assert_array_equal(tr[name], table[:, j])
    assert not tr["t"].flags.writeable
    with pytest.raises(ValueError):
        tr["t"][0] = 1.0
    np.testing.assert_allclose(np.diff(tr["t"]), sc.output_dt, rtol=1e-9)
    # the arrays keep the run alive after the Result is gone
    lam = tr["lambda_1"]
    expected = lam.copy()
    del res, tr, table
    np.testing.assert_array_equal(lam, expected)


def test_write_gives_the_cli_files(cli, tmp_path):
    pytest.importorskip("matplotlib")
    path = scenario_path("paper_2link.yaml")
    sets = ["--set", "simulation.duration=2"]
    done = cli("run", path, "--out", str(tmp_path / "cli"), "--quiet", *sets)
    assert done.returncode == 0, done.stderr
    res = apfc.run(apfc.load_scenario(path, {"simulation.duration": 2}))
    out = res.write(tmp_path / "py")
    assert sorted(os.listdir(out)) == sorted(os.listdir(tmp_path / "cli"))
    assert "fig5.png" in os.listdir(out)


def test_compare_run_written_as_the_cli_does(tmp_path):
    path = scenario_path("paper_2link_sensorless.yaml")
    res = apfc.run(apfc.load_scenario(path, {"simulation.duration": 0.5}))
    assert res.compare is not None and res.compare.ok
    res.write(tmp_path, figures=False)
    assert sorted(os.listdir(tmp_path / "compare")) == ["summary.json", "trajectory.csv"]
    cmp = json.loads((tmp_path / "compare" / "summary.json").read_text())
    assert cmp["scenario"]["name"] == "paper_2link"


def _run_watched(duration):
    """Run the paper scenario in a thread while this thread spins; the stamps it took."""
    sc = apfc.load_scenario(scenario_path("paper_2link.yaml"), {"simulation.duration": duration})
    stamps = []
    result = []
    runner = threading.Thread(target=lambda: result.append(apfc.run(sc)))
    t0 = time.perf_counter()
    runner.start()
    while runner.is_alive():
        stamps.append(time.perf_counter())
    runner.join()
    return result[0].summary["run"]["wall_time_s"], np.diff([t0] + stamps)


def test_gil_released_during_run():
    # The run must last well beyond the interpreter's 5 ms switch interval for the check to
    # mean anything; how long a given duration takes depends on the machine, so lengthen it
    # until it does.
    for duration in (5, 20, 80):
        wall, gaps = _run_watched(duration)
        if wall > 0.1:
            break
    assert wall > 0.1, wall
    # with the GIL held by run, this loop would stall for the whole run
    assert gaps.max() < 0.5 * wall, (gaps.max(), wall)


THREADED_FIRST_CALLS = """
import concurrent.futures, sys
import apfc
def case(kf):
    sc = apfc.load_scenario(sys.argv[1], {"controller.K_f": kf, "simulation.duration": 0.2})
    return apfc.run(sc).summary["scenario"]["name"]
with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
    print(" ".join(pool.map(case, (0.5, 1.0, 2.0, 4.0))))
"""


def test_first_calls_from_many_threads_at_once():
    # a fresh interpreter whose first apfc calls come from four threads together: a Python callable
    # initialised lazily inside the module would deadlock here (a thread holding the GIL waits on
    # another's initialisation, which waits for the GIL)
    import subprocess
    import sys
    done = subprocess.run([sys.executable, "-c", THREADED_FIRST_CALLS,
                           scenario_path("paper_2link.yaml")],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["paper_2link"] * 4

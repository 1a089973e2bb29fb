"""apfc: adaptive position/force control of constrained robot arms without a force sensor.

    import apfc
    sc = apfc.load_scenario("scenarios/paper_2link.yaml", {"controller.K_f": 2})
    res = apfc.run(sc)                       # as `apfc run`, GIL released
    res.trajectory["lambda_1"]               # numpy views of the C++ log
    res.summary["metrics"]                   # summary.json as a dict
    res.write("out")                         # the files of `apfc run`

Dynamics: apfc.Model.from_urdf / apfc.Model.two_link. A loop of your own:
apfc.Controller.from_scenario and apfc.Plant.from_scenario. See docs/python.md.
"""

import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile

from ._apfc import (  # noqa: F401  (the public API)
    Controller,
    Model,
    Plant,
    Result,
    Scenario,
    __version__,
    load_scenario,
    run,
)
from . import _apfc

__all__ = ["Controller", "Model", "Plant", "Result", "Scenario", "__version__",
           "load_scenario", "run"]

# what `apfc run` writes into its output directory (stale ones are removed before a new write)
_RESULT_FILES = ("trajectory.csv", "summary.json", "fig3.png", "fig4.png", "fig5.png",
                 "fig6.png", "fig7.png", "fig8.png", "fig_compare.png", "fig_mujoco_force.png")


def _figure_scripts():
    """The CLI's figure script: the source tree, the configured install, then share/apfc of
    the prefix this package is installed in (an install moved with --prefix)."""
    found = list(_apfc._figure_scripts)
    if _apfc._install_dir:
        depth = len(_apfc._install_dir.strip("/").split("/")) + 1
        prefix = os.path.join(os.path.dirname(os.path.abspath(__file__)), *[".."] * depth)
        found.append(os.path.normpath(os.path.join(prefix, "share", "apfc", "figures.py")))
    return found


def _figure_script():
    for path in _figure_scripts():
        if os.path.exists(path):
            return path
    return None


def _write(self, dir, figures=None, csv=True):
    """Writes the files of `apfc run` into dir (created if missing): trajectory.csv,
    summary.json, compare/ when the scenario has report.compare_with, and the figures
    fig3.png.. (figures=None: when matplotlib can be imported; True: required; False: none).
    The files are staged in dir and moved in only when all are written (no half-written
    output). Raises RuntimeError when a file cannot be written or the figure script fails."""
    out = os.fspath(dir)
    os.makedirs(out, exist_ok=True)
    if figures is None:
        figures = csv and importlib.util.find_spec("matplotlib") is not None
    stage = tempfile.mkdtemp(prefix=".partial-", dir=out)
    try:
        self._write_files(stage, csv)
        if figures:
            script = _figure_script()
            if script is None:
                raise RuntimeError("figures.py not found (looked in %s)"
                                   % ", ".join(_figure_scripts()))
            cmd = [sys.executable, script, stage, "--out", stage]
            done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                  text=True)
            if done.returncode != 0:
                raise RuntimeError("figure script failed: %s\n%s"
                                   % (" ".join(cmd), done.stderr.strip()))
        for name in _RESULT_FILES:
            if os.path.exists(os.path.join(out, name)):
                os.remove(os.path.join(out, name))
        shutil.rmtree(os.path.join(out, "compare"), ignore_errors=True)
        for name in os.listdir(stage):
            os.replace(os.path.join(stage, name), os.path.join(out, name))
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    return out


def _repr_result(self):
    return "<apfc.Result %s: %d rows x %d columns>" % (self.status, len(self.table),
                                                       len(self.columns))


Result.write = _write
Result.__repr__ = _repr_result
Scenario.model = property(_apfc._scenario_model,
                          doc="The scenario's robot (true parameters) as an apfc.Model.")

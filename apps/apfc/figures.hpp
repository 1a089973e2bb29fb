// Drawing a run's figures with matplotlib, in the Python interpreter that has it.
#pragma once

#include <string>
#include <vector>

namespace apfc::cli {

// The first interpreter that imports matplotlib: $APFC_PYTHON, /usr/bin/python3, then python3 on
// PATH. Empty if none has it.
std::string findPythonWithMatplotlib();

// Runs figures.py on run_dir (reading its trajectory.csv and summary.json, writing the PNGs into
// out_dir). Returns "" on success, else the error message.
std::string drawFigures(const std::string& run_dir, const std::string& out_dir);

// Runs the figure script `name` (compare.py, study.py: in the source tree, else installed) with
// the arguments (quoted here). Returns "" on success, else the error message.
std::string runFigureScript(const std::string& name, const std::vector<std::string>& args);

}  // namespace apfc::cli

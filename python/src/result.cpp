// apfc.run and apfc.Result: one scenario run, its trajectory shared with numpy, its summary and
// its files.
#include <pybind11/stl.h>

#include "apfc/scenario/run_files.hpp"
#include "common.hpp"

namespace apfc::python {

namespace {

// The log as one read-only 2-D array (rows x columns) on the C++ buffer; the capsule keeps the
// run alive as long as any view of it exists.
py::array table(const RunHandle& h) {
  const TrajectoryLog& log = h.run->result.log;
  auto* keep = new std::shared_ptr<const RunOutput>(h.run);
  py::capsule owner(keep,
                    [](void* p) { delete static_cast<std::shared_ptr<const RunOutput>*>(p); });
  const auto cols = static_cast<py::ssize_t>(log.numColumns());
  const auto rows = static_cast<py::ssize_t>(log.numRows());
  const auto item = static_cast<py::ssize_t>(sizeof(double));
  py::array a(py::dtype::of<double>(), {rows, cols}, {cols * item, item}, log.data(), owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::dict trajectory(const RunHandle& h) {
  py::array a = table(h);
  const TrajectoryLog& log = h.run->result.log;
  const auto cols = static_cast<py::ssize_t>(log.numColumns());
  const auto rows = static_cast<py::ssize_t>(log.numRows());
  const auto item = static_cast<py::ssize_t>(sizeof(double));
  py::dict d;
  for (int c = 0; c < log.numColumns(); ++c) {
    // column c: a strided view of the table (no copy)
    py::array col(py::dtype::of<double>(), {rows}, {cols * item},
                  static_cast<const double*>(a.data()) + c, a);
    d[py::str(log.columns()[static_cast<size_t>(c)])] = col;
  }
  return d;
}

std::shared_ptr<const RunOutput> runOne(const Scenario& sc) {
  try {
    py::gil_scoped_release release;  // other Python threads run meanwhile
    return std::make_shared<const RunOutput>(runScenario(sc));
  } catch (const ScenarioError& e) {
    throw py::value_error(utf8Message(e.what()));
  } catch (const std::invalid_argument& e) {
    throw py::value_error(utf8Message(sc.file + ": " + e.what()));
  } catch (const std::exception& e) {
    // e.g. the MuJoCo model cannot be loaded
    throw py::value_error(utf8Message(sc.file + ": " + e.what()));
  }
}

RunHandle run(const ScenarioPtr& sc, const py::object& compare, bool check) {
  if (!sc) throw py::value_error("run: expected a Scenario, got None");
  RunHandle h;
  h.scenario = sc;
  h.run = runOne(*sc);
  if (check && !h.run->result.ok())
    throw std::runtime_error(utf8Message(sc->file + ": run failed: " + h.run->result.message));
  const bool with_compare = compare.is_none() ? !sc->compare_with.empty() : compare.cast<bool>();
  if (with_compare && !sc->compare_with.empty() && h.run->result.ok()) {
    std::shared_ptr<Scenario> other;
    try {
      other = loadScenario(sc->compare_with);
    } catch (const std::exception& e) {
      throw py::value_error(utf8Message(std::string("report.compare_with: ") + e.what()));
    }
    h.compare = runOne(*other);
    if (check && !h.compare->result.ok())
      throw std::runtime_error(
          utf8Message(sc->compare_with + ": comparison run failed: " + h.compare->result.message));
  }
  return h;
}

}  // namespace

void bindResult(py::module_& m) {
  py::class_<RunHandle>(m, "Result", R"doc(
The outcome of ``apfc.run``: the trajectory (shared with the C++ log), the summary and the files.
)doc")
      .def_property_readonly("trajectory", &trajectory, R"doc(
Dict of 1-D numpy arrays keyed by the CSV's column names (t, q_1.., dq_1.., qd_1.., dqd_1..,
lambda_1.., lambda_hat_1.., lambda_d_1.., theta_hat_1.., tau_1.., Gamma_1.., phi, signals).
Each is a read-only view of one column of ``table`` (no copy); use ``.copy()`` to modify.
)doc")
      .def_property_readonly("table", &table,
                             "The whole log as one read-only 2-D array (rows x columns), the C++ "
                             "buffer itself; columns in the order of ``columns``.")
      .def_property_readonly(
          "columns", [](const RunHandle& h) { return h.run->result.log.columns(); },
          "The CSV's column names.")
      .def_property_readonly(
          "summary", [](const RunHandle& h) { return toPython(h.run->summary); },
          "summary.json's content as a dict (scenario values, metrics, run statistics).")
      .def_property_readonly(
          "ok", [](const RunHandle& h) { return h.run->result.ok(); },
          "True when the run reached its end.")
      .def_property_readonly(
          "status",
          [](const RunHandle& h) {
            return h.run->result.ok() ? std::string("ok") : toString(h.run->result.status);
          },
          "'ok' or the numerical failure.")
      .def_property_readonly(
          "message", [](const RunHandle& h) { return h.run->result.message; },
          "What went wrong ('' when ok).")
      .def_property_readonly(
          "scenario", [](const RunHandle& h) { return h.scenario; }, "The scenario that ran.")
      .def_property_readonly(
          "compare",
          [](const RunHandle& h) -> py::object {
            if (!h.compare) return py::none();
            RunHandle c;
            c.run = h.compare;
            return py::cast(c);
          },
          "The comparison run (report.compare_with) as a Result, or None.")
      .def(
          "_write_files",
          [](const RunHandle& h, const std::string& dir, bool csv) {
            py::gil_scoped_release release;
            writeRunFiles(h.scenario.get(), *h.run, h.compare.get(), dir, csv);
          },
          py::arg("dir"), py::arg("csv") = true,
          "trajectory.csv and summary.json (and compare/) into an existing dir; see write().");

  m.def("run", &run, py::arg("scenario"), py::arg("compare") = py::none(), py::arg("check") = true,
        R"doc(
Runs a scenario end to end (as `apfc run`): simulation, metrics and summary. The GIL is released
while it runs, so threads can run cases in parallel.

compare: also run report.compare_with (default: when the scenario names one, as the CLI does).
check: raise RuntimeError "FILE: run failed: CAUSE" on a numerical failure (False: return the
failed Result, whose summary records status and error).
Raises ValueError for bad input (e.g. a MuJoCo model that cannot be loaded).
)doc");
}

}  // namespace apfc::python

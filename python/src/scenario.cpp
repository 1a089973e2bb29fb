// apfc.Scenario and apfc.load_scenario: a scenario file, validated, with `--set`-style overrides.
#include <pybind11/stl.h>

#include "common.hpp"

namespace apfc::python {

namespace {

// One override value as YAML text: strings as written (YAML), anything else as JSON (a subset of
// YAML): numbers, booleans, lists.
std::string yamlText(const py::handle& v) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  return callables().json_dumps(v).cast<std::string>();
}

std::vector<std::string> overrideList(const py::object& overrides) {
  std::vector<std::string> sets;
  if (overrides.is_none()) return sets;
  if (py::isinstance<py::dict>(overrides)) {
    for (auto kv : overrides.cast<py::dict>()) {
      if (!py::isinstance<py::str>(kv.first))
        throw py::value_error("overrides: expected KEY strings such as 'controller.K_f'");
      sets.push_back(kv.first.cast<std::string>() + "=" + yamlText(kv.second));
    }
    return sets;
  }
  // a list of "KEY=VALUE" strings, as on the command line
  for (auto item : overrides) {
    if (!py::isinstance<py::str>(item))
      throw py::value_error("overrides: expected a dict {KEY: VALUE} or 'KEY=VALUE' strings");
    sets.push_back(item.cast<std::string>());
  }
  return sets;
}

ScenarioPtr load(const py::object& path, const py::object& overrides) {
  const std::string file = pathArg(path);
  const std::vector<std::string> sets = overrideList(overrides);
  try {
    return loadScenario(file, sets);
  } catch (const ScenarioError& e) {
    throw py::value_error(utf8Message(e.what()));
  } catch (const std::exception& e) {
    // the CLI's message for any other loading failure
    throw py::value_error(utf8Message(file + ": " + e.what()));
  }
}

}  // namespace

void bindScenario(py::module_& m) {
  py::class_<Scenario, std::shared_ptr<Scenario>>(m, "Scenario", R"doc(
A validated scenario: robot, constraint, trajectory, controller, plant and simulation settings.

Made by ``apfc.load_scenario``; run it with ``apfc.run``, or build its controller and plant with
``apfc.Controller.from_scenario`` and ``apfc.Plant.from_scenario`` for a loop of your own.
)doc")
      .def_property_readonly(
          "name", [](const Scenario& s) { return s.name; }, "The scenario's name.")
      .def_property_readonly(
          "file", [](const Scenario& s) { return s.file; }, "The file it was loaded from.")
      .def_property_readonly(
          "values", [](const Scenario& s) { return toPython(s.values); },
          "Every value in effect, defaults included (summary.json's 'scenario'), as a dict.")
      .def_property_readonly(
          "warnings", [](const Scenario& s) { return s.warnings; },
          "Warnings of the loader, e.g. gains violating Theorem 1's condition (46).")
      .def_property_readonly(
          "plant", [](const Scenario& s) { return s.plant; }, "'analytic' or 'mujoco'.")
      .def_property_readonly(
          "controller_type", [](const Scenario& s) { return s.controller_type; },
          "paper | reduced_state | adaptive_sensor | impedance.")
      .def_property_readonly(
          "mode",
          [](const Scenario& s) {
            return s.sim.mode == SimulationOptions::Mode::Sampled ? "sampled" : "continuous";
          },
          "'continuous' (plant and controller in one ODE) or 'sampled'.")
      .def_property_readonly(
          "compare_with", [](const Scenario& s) { return s.compare_with; },
          "report.compare_with, resolved against the scenario's folder ('' when none).")
      .def_property_readonly(
          "nq", [](const Scenario& s) { return s.model->nq(); }, "Number of joints n.")
      .def_property_readonly(
          "num_multipliers", [](const Scenario& s) { return s.constraint->dim(); },
          "Number of constraint multipliers r.")
      .def_property_readonly(
          "num_parameters", [](const Scenario& s) { return s.model->numParameters(); },
          "Length l of theta.")
      .def_property_readonly(
          "q0", [](const Scenario& s) { return toNumpy(s.q0); }, "Initial joint positions (n).")
      .def_property_readonly(
          "qd0", [](const Scenario& s) { return toNumpy(s.qd0); }, "Initial joint velocities (n).")
      .def_property_readonly(
          "t0", [](const Scenario& s) { return s.sim.t0; }, "Start time [s].")
      .def_property_readonly(
          "duration", [](const Scenario& s) { return s.sim.duration; }, "Duration [s].")
      .def_property_readonly(
          "control_period", [](const Scenario& s) { return s.sim.control_period; },
          "The sampled controller's period [s] (simulation.control_rate).")
      .def_property_readonly(
          "output_dt", [](const Scenario& s) { return s.sim.output_dt; }, "Logging period [s].")
      .def("__repr__", [](const Scenario& s) {
        return "<apfc.Scenario '" + s.name + "' from '" + s.file + "'>";
      });

  m.def("load_scenario", &load, py::arg("path"), py::arg("overrides") = py::dict(), R"doc(
Loads and validates a scenario file (YAML; the keys are listed by `apfc keys`).

overrides: {KEY: VALUE} applied on top of the file as `apfc run --set KEY=VALUE` does, e.g.
{'controller.K_f': 2, 'simulation.duration': 5}; strings are YAML text, other values are written
as JSON. A list of 'KEY=VALUE' strings is accepted too.

Raises ValueError with the CLI's one-line message "FILE:LINE: KEY: what was expected".
)doc");
}

}  // namespace apfc::python

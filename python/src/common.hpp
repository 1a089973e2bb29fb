// Shared pieces of the Python bindings: the objects a Python handle keeps alive, and the checked
// conversions between numpy arrays and Eigen vectors (a bad size raises ValueError, never aborts).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "apfc/core/types.hpp"
#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"

namespace apfc::python {

namespace py = pybind11;

// A scenario shared by every object built from it (models, controllers and plants point into it).
using ScenarioPtr = std::shared_ptr<Scenario>;

// A float64 array, converted (copied) only when it is not one already.
using InArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A run and, when the scenario names one, its comparison run.
struct RunHandle {
  ScenarioPtr scenario;
  std::shared_ptr<const RunOutput> run;
  std::shared_ptr<const RunOutput> compare;
};

// Any array-like as a float64 array; ValueError "WHAT: expected an array of numbers" if it is not.
InArray arrayArg(const py::handle& o, const char* what);
// A str or os.PathLike as a path string (TypeError otherwise).
std::string pathArg(const py::object& o);
// The 1-D array a as a vector of n values; ValueError "WHAT: expected N values, got M".
Eigen::Map<const Vector> vectorArg(const InArray& a, int n, const char* what);
// A copy of v as a new 1-D numpy array.
py::array_t<double> toNumpy(const Vector& v);
// A copy of M as a new 2-D numpy array (row-major).
py::array_t<double> toNumpy(const Matrix& M);
// JSON as Python objects (dicts, lists, numbers, strings, None).
py::object toPython(const nlohmann::json& j);

// Fast path of vectorArg for the per-sample calls: a C-contiguous float64 1-D numpy array is read
// in place (no conversion object); anything else goes through arrayArg and is copied into buf.
Eigen::Map<const Vector> vectorArgFast(const py::handle& o, int n, const char* what, Vector& buf);

// msg with every byte that is not part of a valid UTF-8 sequence replaced by U+FFFD: a message
// quoting a malformed input file must still reach Python (which raises an empty exception when it
// cannot decode one).
std::string utf8Message(const std::string& msg);

// Python callables looked up once, when the module is imported. A function-local static would
// deadlock under threads: its initialiser imports a module, which can hand the GIL to another
// thread that then waits on the same initialisation guard while holding the GIL.
struct PyCallables {
  py::object fspath;      // os.fspath
  py::object json_loads;  // json.loads
  py::object json_dumps;  // json.dumps
};
// The callables; valid once the module's init has run (kept for the process, never released: a
// py::object released after the interpreter ends would crash).
const PyCallables& callables();
void initCallables();

// Registers each concept's classes and functions on the module.
void bindScenario(py::module_& m);
void bindResult(py::module_& m);
void bindModel(py::module_& m);
void bindController(py::module_& m);
void bindPlant(py::module_& m);

}  // namespace apfc::python

// apfc._apfc: the compiled part of the apfc Python package (apfc/__init__.py re-exports it).
#include "common.hpp"

#ifndef APFC_VERSION
#define APFC_VERSION "unknown"
#endif

namespace apfc::python {

Eigen::Map<const Vector> vectorArg(const InArray& a, int n, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != n) {
    std::string got = a.ndim() == 1 ? std::to_string(a.shape(0)) + " values"
                                    : "an array of " + std::to_string(a.ndim()) + " dimensions";
    throw py::value_error(std::string(what) + ": expected " + std::to_string(n) + " values, got " +
                          got);
  }
  return {a.data(), n};
}

InArray arrayArg(const py::handle& o, const char* what) {
  InArray a = InArray::ensure(o);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(std::string(what) + ": expected an array of numbers");
  }
  return a;
}

std::string pathArg(const py::object& o) {
  static auto* fspath = new py::object(py::module_::import("os").attr("fspath"));
  return (*fspath)(o).cast<std::string>();
}

Eigen::Map<const Vector> vectorArgFast(const py::handle& o, int n, const char* what, Vector& buf) {
  if (py::isinstance<py::array_t<double, py::array::c_style>>(o)) {
    const auto a = py::reinterpret_borrow<py::array>(o);
    if (a.ndim() == 1 && a.shape(0) == n) return {static_cast<const double*>(a.data()), n};
  }
  buf = vectorArg(arrayArg(o, what), n, what);
  return {buf.data(), n};
}

py::array_t<double> toNumpy(const Vector& v) {
  py::array_t<double> out(v.size());
  std::copy(v.data(), v.data() + v.size(), out.mutable_data());
  return out;
}

py::array_t<double> toNumpy(const Matrix& M) {
  py::array_t<double> out({M.rows(), M.cols()});
  auto w = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) w(i, j) = M(i, j);
  return out;
}

py::object toPython(const nlohmann::json& j) {
  // kept for the process (a static py::object would be released after Python ends)
  static auto* loads = new py::object(py::module_::import("json").attr("loads"));
  return (*loads)(j.dump());
}

}  // namespace apfc::python

PYBIND11_MODULE(_apfc, m) {
  m.doc() =
      "apfc: adaptive position/force control of constrained robot arms without a force sensor.\n"
      "The compiled core; import it as `apfc`.";
  m.attr("__version__") = APFC_VERSION;
#ifdef APFC_FIGURES_SOURCE
  // where Result.write finds the CLI's figure script: the source tree, then the install
  m.attr("_figure_scripts") = pybind11::make_tuple(APFC_FIGURES_SOURCE, APFC_FIGURES_INSTALLED);
#else
  m.attr("_figure_scripts") = pybind11::tuple();
#endif
#ifdef APFC_PYTHON_INSTALL_DIR
  m.attr("_install_dir") = APFC_PYTHON_INSTALL_DIR;  // the package's folder below the prefix
#else
  m.attr("_install_dir") = "";
#endif
  apfc::python::bindScenario(m);
  apfc::python::bindResult(m);
  apfc::python::bindModel(m);
  apfc::python::bindController(m);
  apfc::python::bindPlant(m);
}

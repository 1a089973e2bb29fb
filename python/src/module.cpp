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

namespace {
const PyCallables* g_callables = nullptr;
}  // namespace

const PyCallables& callables() { return *g_callables; }

void initCallables() {
  if (g_callables) return;
  g_callables = new PyCallables{py::module_::import("os").attr("fspath"),
                                py::module_::import("json").attr("loads"),
                                py::module_::import("json").attr("dumps")};
}

std::string utf8Message(const std::string& msg) {
  std::string out;
  out.reserve(msg.size());
  const auto* b = reinterpret_cast<const unsigned char*>(msg.data());
  const std::size_t n = msg.size();
  for (std::size_t i = 0; i < n;) {
    // the length a lead byte announces, and the range its first continuation byte must lie in
    // (overlong forms, surrogates and code points past U+10FFFF excluded, RFC 3629)
    int len = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (b[i] < 0x80)
      len = 1;
    else if (b[i] >= 0xC2 && b[i] <= 0xDF)
      len = 2;
    else if (b[i] >= 0xE0 && b[i] <= 0xEF) {
      len = 3;
      if (b[i] == 0xE0) lo = 0xA0;
      if (b[i] == 0xED) hi = 0x9F;
    } else if (b[i] >= 0xF0 && b[i] <= 0xF4) {
      len = 4;
      if (b[i] == 0xF0) lo = 0x90;
      if (b[i] == 0xF4) hi = 0x8F;
    }
    bool ok = len > 0 && i + len <= n;
    for (int k = 1; ok && k < len; ++k) {
      const unsigned char c = b[i + k];
      ok = k == 1 ? (c >= lo && c <= hi) : (c >= 0x80 && c <= 0xBF);
    }
    if (ok) {
      out.append(msg, i, len);
      i += len;
    } else {
      out += "\xEF\xBF\xBD";  // U+FFFD
      ++i;
    }
  }
  return out;
}

std::string pathArg(const py::object& o) { return callables().fspath(o).cast<std::string>(); }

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

py::object toPython(const nlohmann::json& j) { return callables().json_loads(j.dump()); }

}  // namespace apfc::python

PYBIND11_MODULE(_apfc, m) {
  m.doc() =
      "apfc: adaptive position/force control of constrained robot arms without a force sensor.\n"
      "The compiled core; import it as `apfc`.";
  m.attr("__version__") = APFC_VERSION;
  apfc::python::initCallables();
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

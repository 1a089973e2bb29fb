#include "apfc/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

#include "apfc/constraint/projection.hpp"
#include "apfc/constraint/worktable.hpp"
#include "apfc/model/two_link.hpp"
#include "apfc/scenario/keys.hpp"
#ifdef APFC_HAVE_MUJOCO
#include "apfc/mujoco/mujoco_plant.hpp"
#endif
#ifdef APFC_HAVE_URDF
#include "apfc/constraint/task_line.hpp"
#include "apfc/constraint/task_plane.hpp"
#include "apfc/constraint/task_sphere.hpp"
#include "apfc/model/rbd/chain_robot_model.hpp"
#include "apfc/urdf/urdf_loader.hpp"
#endif

namespace apfc {

namespace {

// Reads typed values by dotted path, with the table's defaults, and fails with FILE:LINE: KEY.
class Reader {
 public:
  Reader(std::string file, YAML::Node root, nlohmann::json& values)
      : file_(std::move(file)), root_(std::move(root)), values_(values) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    std::ostringstream os;
    os << file_;
    const int line = lineOf(path);
    if (line > 0) os << ":" << line;
    os << ": " << path << ": " << what;
    throw ScenarioError(os.str());
  }

  // The node at a path, or an undefined node.
  YAML::Node node(const std::string& path) const {
    std::stringstream ss(path);
    std::string part;
    YAML::Node n = root_;
    while (std::getline(ss, part, '.')) {
      if (!n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
      YAML::Node next;
      bool found = false;
      for (auto it = n.begin(); it != n.end(); ++it) {
        if (it->first.as<std::string>() == part) {
          next = it->second;
          found = true;
          break;
        }
      }
      if (!found) return YAML::Node(YAML::NodeType::Undefined);
      n.reset(next);  // rebind (operator= would write into the tree)
    }
    return n;
  }

  bool has(const std::string& path) const {
    const YAML::Node n = node(path);
    return n.IsDefined() && !n.IsNull();
  }

  // 1-based line of the key at path, or of its nearest present parent; 0 if none.
  int lineOf(const std::string& path) const {
    std::string p = path;
    while (!p.empty()) {
      const YAML::Node n = node(p);
      if (n.IsDefined() && n.Mark().line >= 0) return n.Mark().line + 1;
      const auto dot = p.rfind('.');
      if (dot == std::string::npos) break;
      p = p.substr(0, dot);
    }
    return 0;
  }

  // The YAML text of a value, from the file or the table's default.
  YAML::Node valueOrDefault(const std::string& path) const {
    if (has(path)) return node(path);
    const KeySpec* k = findKey(path);
    if (k == nullptr || k->fallback[0] == '\0' || k->fallback[0] == '(')
      fail(path, "missing required key");
    return YAML::Load(k->fallback);
  }

  double number(const std::string& path) const { return toNumber(path, valueOrDefault(path)); }

  double toNumber(const std::string& path, const YAML::Node& n) const {
    if (!n.IsScalar()) fail(path, "expected a number");
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(path, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(path, "expected a finite number, got '" + n.Scalar() + "'");
    return v;
  }

  double positive(const std::string& path) const {
    const double v = number(path);
    if (!(v > 0.0)) fail(path, "expected a number > 0, got " + fmt(v));
    record(path, v);
    return v;
  }
  double nonnegative(const std::string& path) const {
    const double v = number(path);
    if (!(v >= 0.0)) fail(path, "expected a number >= 0, got " + fmt(v));
    record(path, v);
    return v;
  }
  double any(const std::string& path) const {
    const double v = number(path);
    record(path, v);
    return v;
  }

  long integer(const std::string& path, long min) const {
    const YAML::Node n = valueOrDefault(path);
    long v;
    try {
      v = n.as<long>();
    } catch (const YAML::Exception&) {
      fail(path, "expected an integer");
    }
    if (v < min)
      fail(path, "expected an integer >= " + std::to_string(min) + ", got " + std::to_string(v));
    record(path, v);
    return v;
  }

  bool boolean(const std::string& path) const {
    const YAML::Node n = valueOrDefault(path);
    bool v;
    try {
      v = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(path, "expected true or false");
    }
    record(path, v);
    return v;
  }

  std::string choice(const std::string& path, const std::vector<std::string>& allowed) const {
    const YAML::Node n = valueOrDefault(path);
    if (!n.IsScalar()) fail(path, "expected one of " + join(allowed));
    const std::string v = n.Scalar();
    for (const auto& a : allowed)
      if (a == v) {
        record(path, v);
        return v;
      }
    fail(path, "expected one of " + join(allowed) + ", got '" + v + "'");
  }

  std::string string(const std::string& path, const std::string& fallback) const {
    if (!has(path)) {
      record(path, fallback);
      return fallback;
    }
    const YAML::Node n = node(path);
    if (!n.IsScalar()) fail(path, "expected a string");
    record(path, n.Scalar());
    return n.Scalar();
  }

  // A vector of `size` numbers (size < 0: any length >= 1).
  Vector vector(const std::string& path, int size) const {
    return toVector(path, valueOrDefault(path), size);
  }
  Vector toVector(const std::string& path, const YAML::Node& n, int size) const {
    if (!n.IsSequence()) fail(path, "expected a list of numbers");
    if (size >= 0 && static_cast<int>(n.size()) != size)
      fail(path, "expected " + std::to_string(size) + " numbers, got " + std::to_string(n.size()));
    if (n.size() == 0) fail(path, "expected a non-empty list of numbers");
    Vector v(static_cast<int>(n.size()));
    for (size_t i = 0; i < n.size(); ++i) v[static_cast<int>(i)] = toNumber(path, n[i]);
    record(path, std::vector<double>(v.data(), v.data() + v.size()));
    return v;
  }

  // A matrix rows x cols from a scalar (s I), a list (diagonal) or a list of rows.
  Matrix matrix(const std::string& path, int rows, int cols) const {
    const YAML::Node n = valueOrDefault(path);
    Matrix M = Matrix::Zero(rows, cols);
    if (n.IsScalar()) {
      if (rows != cols) fail(path, "a scalar is only allowed for a square matrix");
      M.diagonal().setConstant(toNumber(path, n));
    } else if (n.IsSequence() && n.size() > 0 && n[0].IsScalar()) {
      if (rows != cols || static_cast<int>(n.size()) != rows)
        fail(path, "expected a scalar, " + std::to_string(rows) + " diagonal entries or " +
                       std::to_string(rows) + " rows of " + std::to_string(cols) +
                       ", got a list of " + std::to_string(n.size()));
      for (int i = 0; i < rows; ++i) M(i, i) = toNumber(path, n[i]);
    } else if (n.IsSequence()) {
      if (static_cast<int>(n.size()) != rows)
        fail(path, "expected " + std::to_string(rows) + " rows");
      for (int i = 0; i < rows; ++i) {
        const Vector row = toVector(path, n[i], cols);
        M.row(i) = row.transpose();
      }
    } else {
      fail(path, "expected a scalar, a list or a list of rows");
    }
    std::vector<std::vector<double>> rec(static_cast<size_t>(rows),
                                         std::vector<double>(static_cast<size_t>(cols)));
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) rec[static_cast<size_t>(i)][static_cast<size_t>(j)] = M(i, j);
    record(path, rec);
    return M;
  }

  // Fails on the first key of the file that the table does not know.
  void checkUnknown() const { walk(root_, ""); }

  template <typename T>
  void record(const std::string& path, const T& v) const {
    values_[nlohmann::json::json_pointer("/" + replaceDots(path))] = v;
  }

 private:
  static std::string replaceDots(std::string s) {
    for (auto& c : s)
      if (c == '.') c = '/';
    return s;
  }
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
  }
  static std::string fmt(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }
  void walk(const YAML::Node& n, const std::string& prefix) const {
    if (!n.IsMap()) {
      if (prefix.empty()) throw ScenarioError(file_ + ": expected a YAML map of sections");
      return;
    }
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      if (findKey(path) != nullptr) continue;
      // a section: some known key starts with "path."
      bool section = false;
      for (const auto& k : scenarioKeys())
        if (std::string(k.path).rfind(path + ".", 0) == 0) section = true;
      if (!section) {
        std::ostringstream os;
        os << file_ << ":" << it->first.Mark().line + 1 << ": " << path
           << ": unknown key (see docs/scenario-reference.md)";
        throw ScenarioError(os.str());
      }
      if (!it->second.IsMap()) {
        std::ostringstream os;
        os << file_ << ":" << it->second.Mark().line + 1 << ": " << path
           << ": expected a map (a section)";
        throw ScenarioError(os.str());
      }
      walk(it->second, path);
    }
  }

  std::string file_;
  YAML::Node root_;
  nlohmann::json& values_;
};

// Applies "a.b.c=value" on the tree.
void applyOverride(YAML::Node root, const std::string& file, const std::string& ov) {
  const auto eq = ov.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set " + ov + ": expected KEY=VALUE");
  const std::string path = ov.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(ov.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ScenarioError("--set " + ov + ": value is not YAML: " + e.msg);
  }
  if (findKey(path) == nullptr)
    throw ScenarioError(file + ": --set " + path +
                        ": unknown key (see docs/scenario-reference.md)");
  std::vector<std::string> parts;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  std::function<void(YAML::Node, size_t)> set = [&](YAML::Node n, size_t i) {
    if (i + 1 == parts.size()) {
      n[parts[i]] = value;
      return;
    }
    if (!n[parts[i]].IsMap()) n[parts[i]] = YAML::Node(YAML::NodeType::Map);
    set(n[parts[i]], i + 1);
  };
  set(root, 0);
}

double minEigenvalue(const Matrix& A) {
  Eigen::SelfAdjointEigenSolver<Matrix> es(0.5 * (A + A.transpose()), Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

// A symmetric positive definite dim x dim matrix at key.
Matrix spdMatrix(const Reader& rd, const char* key, int dim) {
  Matrix A = rd.matrix(key, dim, dim);
  if ((A - A.transpose()).norm() > 1e-12 * (1.0 + A.norm()))
    rd.fail(key, "expected a symmetric matrix");
  if (!(minEigenvalue(A) > 0.0)) rd.fail(key, "expected a positive definite matrix");
  return A;
}

}  // namespace

std::unique_ptr<ReferenceGenerator> Scenario::makeReference() const {
  auto motion = makeMotionReference();
  if (force_steps.empty()) return motion;
  return std::make_unique<ForceSchedule>(std::move(motion), ref_template.lambda_d, force_steps);
}

std::unique_ptr<ReferenceGenerator> Scenario::makeMotionReference() const {
  if (trajectory_type == "joint")
    return std::make_unique<ConstrainedReference>(*constraint, independent, JointTrajectory(laws),
                                                  q_guess);
  // task: the inverse kinematics is solved once, on the run's time span (plus a margin)
  auto kin = makePointKinematics(*constraint, tool_point);
  return std::make_unique<TaskSpaceReference>(*constraint, *kin, TaskPath(task_path), q_guess,
                                              posture, sim.t0, sim.duration + 0.01, task_options);
}

std::unique_ptr<Controller> Scenario::makeController() const {
  if (controller_type == "reduced_state")
    return std::make_unique<ReducedStateController>(*model, *constraint, reduced_state);
  if (controller_type == "impedance")
    return std::make_unique<ImpedanceController>(*model, *constraint, impedance);
  return std::make_unique<PaperController>(*model, *constraint, paper);  // paper, adaptive_sensor
}

std::unique_ptr<ConstrainedDynamics> Scenario::makeDynamics() const {
  return std::make_unique<ConstrainedDynamics>(*model, model->parameters(), *constraint,
                                               disturbance.get(), dynamics);
}

std::unique_ptr<Scenario> loadScenario(const std::string& file,
                                       const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(file + ": cannot open the scenario file");
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file + ":" + std::to_string(e.mark.line + 1) +
                        ": not valid YAML: " + e.msg);
  }
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  for (const auto& ov : overrides) applyOverride(root, file, ov);

  auto sc = std::make_unique<Scenario>();
  sc->file = file;
  Reader rd(file, root, sc->values);
  rd.checkUnknown();
  sc->name = rd.string("name", std::filesystem::path(file).stem().string());
  rd.string("description", "");

  // ---- robot
  const std::string robot_type = rd.choice("robot.type", {"two_link", "urdf"});
#ifdef APFC_HAVE_URDF
  std::shared_ptr<const rbd::Chain> chain;
#endif
  if (robot_type == "two_link") {
    const Vector m = rd.vector("robot.masses", 2);
    const Vector l = rd.vector("robot.lengths", 2);
    const Vector lc = rd.vector("robot.com", 2);
    for (int i = 0; i < 2; ++i) {
      if (!(m[i] > 0.0)) rd.fail("robot.masses", "expected masses > 0");
      if (!(l[i] > 0.0)) rd.fail("robot.lengths", "expected lengths > 0");
      if (!(lc[i] >= 0.0)) rd.fail("robot.com", "expected distances >= 0");
    }
    TwoLinkParams tp;
    tp.m1 = m[0];
    tp.m2 = m[1];
    tp.l1 = l[0];
    tp.l2 = l[1];
    tp.lc1 = lc[0];
    tp.lc2 = lc[1];
    const YAML::Node inert = rd.node("robot.inertias");
    if (!inert.IsDefined() || (inert.IsScalar() && inert.Scalar() == "rod")) {
      tp.I1 = m[0] * l[0] * l[0] / 12.0;
      tp.I2 = m[1] * l[1] * l[1] / 12.0;
      rd.record("robot.inertias", "rod");
    } else {
      const Vector I = rd.toVector("robot.inertias", inert, 2);
      if (!(I.minCoeff() >= 0.0)) rd.fail("robot.inertias", "expected inertias >= 0");
      tp.I1 = I[0];
      tp.I2 = I[1];
    }
    tp.g = rd.has("robot.gravity") ? rd.any("robot.gravity") : 0.0;
    if (!rd.has("robot.gravity")) rd.record("robot.gravity", 0.0);
    const std::string par = rd.has("robot.parameterization")
                                ? rd.choice("robot.parameterization", {"masses", "base"})
                                : std::string("masses");
    rd.record("robot.parameterization", par);
    sc->model = std::make_unique<TwoLinkModel>(
        tp, par == "masses" ? TwoLinkParameterization::Masses : TwoLinkParameterization::Base);
  } else {
#ifdef APFC_HAVE_URDF
    std::string urdf = rd.string("robot.urdf", "");
    if (urdf.empty()) rd.fail("robot.urdf", "missing required key (the URDF file)");
    const std::filesystem::path up(urdf);
    if (up.is_relative()) urdf = (std::filesystem::path(file).parent_path() / up).string();
    rbd::Pose tool;
    if (rd.has("robot.tip_offset")) tool.p = rd.vector("robot.tip_offset", 3);
    try {
      chain = std::make_shared<const rbd::Chain>(urdf::loadChainFromUrdf(
          urdf, rd.string("robot.base", ""), rd.string("robot.tip", ""), tool));
    } catch (const std::exception& e) {
      rd.fail("robot.urdf", e.what());
    }
    Eigen::Vector3d g(0, 0, -9.81);
    if (rd.has("robot.gravity")) g = rd.vector("robot.gravity", 3);
    rd.record("robot.gravity", std::vector<double>{g[0], g[1], g[2]});
    rbd::ChainRobotModelOptions mo;
    const std::string par = rd.has("robot.parameterization")
                                ? rd.choice("robot.parameterization", {"full", "base"})
                                : std::string("base");
    rd.record("robot.parameterization", par);
    mo.parameterisation = par == "full" ? rbd::Parameterisation::Full : rbd::Parameterisation::Base;
    mo.friction = rd.boolean("robot.friction");
    sc->model = std::make_unique<rbd::ChainRobotModel>(chain, g, mo);
#else
    rd.fail("robot.type", "this build has no URDF support (APFC_WITH_URDF=OFF)");
#endif
  }
  const int n = sc->model->nq();
  const int l = sc->model->numParameters();

  // ---- constraint
  const std::string ctype = rd.choice("constraint.type", {"worktable", "plane", "sphere", "line"});
  if (ctype == "worktable") {
    const auto* two = dynamic_cast<const TwoLinkModel*>(sc->model.get());
    if (two == nullptr) rd.fail("constraint.type", "worktable needs robot.type: two_link");
    auto table = std::make_unique<PlanarWorktable>(
        std::vector<double>{two->params().l1, two->params().l2}, rd.any("constraint.y0"));
    const PlanarWorktable* tp = table.get();
    sc->tool_point = [tp](const VectorCRef& q, ConstraintData&, VectorRef p) { p = tp->tip(q); };
    sc->constraint = std::move(table);
  } else {
#ifdef APFC_HAVE_URDF
    if (!chain) rd.fail("constraint.type", ctype + " needs robot.type: urdf");
    auto unit3 = [&](const char* key, const char* fallback) {
      Eigen::Vector3d v =
          rd.has(key) ? Eigen::Vector3d(rd.vector(key, 3))
                      : Eigen::Vector3d(YAML::Load(fallback).as<std::vector<double>>().data());
      if (!rd.has(key)) rd.record(key, std::vector<double>{v[0], v[1], v[2]});
      if (!(v.norm() > 0.0)) rd.fail(key, "expected a nonzero direction");
      return v;
    };
    try {
      if (ctype == "plane") {
        sc->constraint = std::make_unique<TaskPlaneConstraint>(
            chain, unit3("constraint.normal", "[0, 0, 1]"), rd.any("constraint.offset"));
      } else if (ctype == "sphere") {
        sc->constraint = std::make_unique<TaskSphereConstraint>(
            chain, Eigen::Vector3d(rd.vector("constraint.center", 3)),
            rd.positive("constraint.radius"));
      } else {
        sc->constraint = std::make_unique<TaskLineConstraint>(
            chain, Eigen::Vector3d(rd.vector("constraint.point", 3)),
            unit3("constraint.direction", "[1, 0, 0]"));
      }
    } catch (const std::invalid_argument& e) {
      rd.fail("constraint", e.what());
    }
    const auto* tpc = dynamic_cast<const TaskPointConstraint*>(sc->constraint.get());
    sc->tool_point = [tpc](const VectorCRef& q, ConstraintData& d, VectorRef p) {
      p = tpc->point(q, d);
    };
#endif
  }
  const int r = sc->constraint->dim();
  if (n - r < 1) rd.fail("constraint.type", "leaves the arm no freedom of motion (n - r < 1)");

  // ---- trajectory
  sc->trajectory_type = rd.choice("trajectory.type", {"joint", "task"});
  if (sc->trajectory_type == "joint") {
    const YAML::Node ind = rd.valueOrDefault("trajectory.independent");
    const Vector iv = rd.toVector("trajectory.independent", ind, n - r);
    std::set<int> seen;
    for (int k = 0; k < iv.size(); ++k) {
      const int j = static_cast<int>(std::lround(iv[k]));
      if (j != iv[k] || j < 1 || j > n || !seen.insert(j).second)
        rd.fail("trajectory.independent", "expected " + std::to_string(n - r) +
                                              " distinct joint numbers in 1.." + std::to_string(n));
      sc->independent.push_back(j - 1);
    }
    const YAML::Node laws = rd.valueOrDefault("trajectory.laws");
    if (!laws.IsSequence() || static_cast<int>(laws.size()) != n - r)
      rd.fail("trajectory.laws", "expected a list of " + std::to_string(n - r) + " time laws");
    nlohmann::json rec = nlohmann::json::array();
    for (size_t k = 0; k < laws.size(); ++k) {
      const YAML::Node law = laws[k];
      if (!law.IsMap()) rd.fail("trajectory.laws", "expected each law to be a map");
      SineLaw sl;
      for (auto it = law.begin(); it != law.end(); ++it) {
        const std::string key = it->first.as<std::string>();
        const double v = rd.toNumber("trajectory.laws." + key, it->second);
        if (key == "amplitude")
          sl.amplitude = v;
        else if (key == "omega")
          sl.omega = v;
        else if (key == "phase")
          sl.phase = v;
        else if (key == "offset")
          sl.offset = v;
        else if (key == "rate")
          sl.rate = v;
        else
          rd.fail("trajectory.laws",
                  "unknown law key '" + key + "' (expected amplitude, omega, phase, offset, rate)");
      }
      sc->laws.push_back(sl);
      rec.push_back({{"amplitude", sl.amplitude},
                     {"omega", sl.omega},
                     {"phase", sl.phase},
                     {"offset", sl.offset},
                     {"rate", sl.rate}});
    }
    rd.record("trajectory.laws", rec);
  } else {
    const int m = sc->constraint->sensorDim();
    TaskPathParams& tp = sc->task_path;
    const std::string shape = rd.choice("trajectory.path", {"circle", "figure_eight", "line"});
    tp.shape = shape == "circle"         ? TaskPathParams::Shape::Circle
               : shape == "figure_eight" ? TaskPathParams::Shape::FigureEight
                                         : TaskPathParams::Shape::Line;
    tp.center = rd.vector("trajectory.center", m);
    auto dir = [&](const char* key, int axis) {
      Vector v = Vector::Zero(m);
      if (rd.has(key)) {
        v = rd.vector(key, m);
      } else {
        if (axis < m) v[axis] = 1.0;
        rd.record(key, std::vector<double>(v.data(), v.data() + m));
      }
      return v;
    };
    tp.u = dir("trajectory.u", 0);
    tp.v = dir("trajectory.v", 1);
    if (std::abs(tp.u.norm() - 1.0) > 1e-9) rd.fail("trajectory.u", "expected a unit vector");
    if (shape != "line" && std::abs(tp.v.norm() - 1.0) > 1e-9)
      rd.fail("trajectory.v", "expected a unit vector");
    if (shape != "line" && std::abs(tp.u.dot(tp.v)) > 1e-9)
      rd.fail("trajectory.v", "expected a direction orthogonal to trajectory.u");
    if (shape == "line") tp.end = rd.vector("trajectory.end", m);
    tp.radius = rd.positive("trajectory.radius");
    tp.period = rd.positive("trajectory.period");
    sc->task_options.grid_dt = rd.positive("trajectory.grid_dt");
  }
  // ---- force set-point
  sc->ref_template = Reference(n, r, sc->constraint->sensorDim());
  if (rd.has("force.lambda_d") == rd.has("force.F_sd"))
    rd.fail("force", "expected exactly one of lambda_d or F_sd");
  if (rd.has("force.lambda_d")) {
    sc->ref_template.lambda_d = rd.vector("force.lambda_d", r);
    if (rd.has("force.schedule")) {
      const YAML::Node steps = rd.node("force.schedule");
      if (!steps.IsSequence())
        rd.fail("force.schedule", "expected a list of {t: time, lambda_d: [values]}");
      nlohmann::json rec = nlohmann::json::array();
      for (size_t k = 0; k < steps.size(); ++k) {
        const YAML::Node st = steps[k];
        if (!st.IsMap() || st.size() != 2 || !st["t"] || !st["lambda_d"])
          rd.fail("force.schedule",
                  "step " + std::to_string(k + 1) + ": expected a map with keys t and lambda_d");
        ForceStep fs;
        fs.t = rd.toNumber("force.schedule", st["t"]);
        fs.lambda_d = rd.toVector("force.schedule", st["lambda_d"], r);
        if (!sc->force_steps.empty() && !(fs.t > sc->force_steps.back().t))
          rd.fail("force.schedule",
                  "step " + std::to_string(k + 1) + ": expected times increasing");
        rec.push_back(
            {{"t", fs.t},
             {"lambda_d", std::vector<double>(fs.lambda_d.data(), fs.lambda_d.data() + r)}});
        sc->force_steps.push_back(std::move(fs));
      }
      rd.record("force.schedule", rec);
    }
  } else {
    if (rd.has("force.schedule")) rd.fail("force.schedule", "needs force.lambda_d, not F_sd");
    if (sc->constraint->sensorDim() == 0)
      rd.fail("force.F_sd", "this constraint has no sensor frame; give lambda_d");
    sc->ref_template.F_sd = rd.vector("force.F_sd", sc->constraint->sensorDim());
    sc->ref_template.cartesian_force = true;
  }

  // ---- simulation
  {
    SimulationOptions& s = sc->sim;
    const std::string mode = rd.choice("simulation.mode", {"continuous", "sampled"});
    s.mode = mode == "continuous" ? SimulationOptions::Mode::Continuous
                                  : SimulationOptions::Mode::Sampled;
    s.duration = rd.positive("simulation.duration");
    s.output_dt = rd.positive("simulation.output_dt");
    if (s.output_dt > s.duration) rd.fail("simulation.output_dt", "expected <= duration");
    const double rate = rd.positive("simulation.control_rate");
    s.control_period = 1.0 / rate;
    if (s.mode == SimulationOptions::Mode::Sampled) {
      const double ratio = s.output_dt / s.control_period;
      if (std::abs(ratio - std::round(ratio)) > 1e-9 || std::round(ratio) < 1)
        rd.fail("simulation.output_dt", "in sampled mode, expected a multiple of 1/control_rate");
    }
    const std::string integ = rd.choice("simulation.integrator", {"rk4", "dopri5"});
    s.integrator.kind =
        integ == "rk4" ? IntegratorOptions::Kind::Rk4 : IntegratorOptions::Kind::Dopri5;
    s.integrator.dt = rd.positive("simulation.dt");
    s.integrator.abs_tol = rd.positive("simulation.abs_tol");
    s.integrator.rel_tol = rd.positive("simulation.rel_tol");
    s.integrator.dt_min = rd.positive("simulation.dt_min");
    s.integrator.dt_max = rd.positive("simulation.dt_max");
    s.integrator.max_steps = rd.integer("simulation.max_steps", 1);
    s.project = rd.boolean("simulation.project");
    sc->dynamics.baumgarte_alpha = rd.nonnegative("simulation.baumgarte_alpha");
    sc->dynamics.baumgarte_beta = rd.nonnegative("simulation.baumgarte_beta");
  }

  // ---- joint sensor (sampled mode)
  {
    JointSensorParams& js = sc->sim.sensor;
    js.counts_per_turn = rd.integer("sensor.counts_per_turn", 0);
    js.q_noise_std = rd.nonnegative("sensor.q_noise_std");
    js.qd_noise_std = rd.nonnegative("sensor.qd_noise_std");
    js.velocity = rd.choice("sensor.velocity", {"direct", "difference"}) == "direct"
                      ? JointSensorParams::Velocity::Direct
                      : JointSensorParams::Velocity::Difference;
    js.qd_filter_time_constant = rd.nonnegative("sensor.velocity_filter");
    js.delay_samples = static_cast<int>(rd.integer("sensor.delay_samples", 0));
    if (js.delay_samples > 16) rd.fail("sensor.delay_samples", "expected an integer in 0..16");
    js.seed = static_cast<std::uint64_t>(rd.integer("sensor.seed", 0));
    if (!js.ideal() && sc->sim.mode != SimulationOptions::Mode::Sampled)
      rd.fail("sensor", "a non-ideal joint sensor needs simulation.mode: sampled");
  }

  // ---- initial state
  {
    const bool from_ref = rd.boolean("initial.from_reference");
    if (rd.has("initial.q"))
      sc->q0 = rd.vector("initial.q", n);
    else if (from_ref)
      sc->q0 = Vector::Zero(n);
    else
      rd.fail("initial.q", "missing required key");
    sc->qd0 = rd.has("initial.qd") ? rd.vector("initial.qd", n) : Vector::Zero(n);
    if (!rd.has("initial.qd")) rd.record("initial.qd", std::vector<double>(n, 0.0));
    const bool complete = rd.boolean("initial.complete");
    const bool project = rd.boolean("initial.project");
    const double tol = rd.positive("initial.tolerance");
    sc->q_guess = rd.has("trajectory.q_guess") ? rd.vector("trajectory.q_guess", n) : sc->q0;
    if (sc->trajectory_type == "task") {
      sc->posture = rd.has("trajectory.posture") ? rd.vector("trajectory.posture", n) : sc->q0;
    }
    if (from_ref) {
      // at rest at q_d(t0)
      std::unique_ptr<ReferenceGenerator> gen;
      try {
        gen = sc->makeReference();
      } catch (const std::exception& e) {
        rd.fail("trajectory", e.what());
      }
      Reference ref(n, r, sc->constraint->sensorDim());
      if (gen->evaluate(sc->sim.t0, ref) != Status::Ok)
        rd.fail("trajectory", "the desired motion cannot be evaluated at t0");
      sc->q0 = ref.q;
      sc->qd0.setZero();
    } else if (complete && sc->trajectory_type == "joint") {
      ConstrainedReference completion(*sc->constraint, sc->independent, JointTrajectory(sc->laws),
                                      sc->q0);
      const Status s = completion.complete(sc->q0, sc->qd0);
      if (s != Status::Ok)
        rd.fail("initial.q", std::string("cannot complete the dependent coordinates from "
                                         "Phi(q) = 0: ") +
                                 toString(s));
    } else {
      ManifoldProjector proj(*sc->constraint);
      auto cdata = sc->constraint->createData();
      Matrix J(r, n);
      sc->constraint->jacobian(sc->q0, *cdata, J);
      const double phi = proj.residual(sc->q0);
      const double vel = (J * sc->qd0).cwiseAbs().maxCoeff();
      if (project || complete) {
        if (proj.projectConfiguration(sc->q0) != Status::Ok ||
            proj.projectVelocity(sc->q0, sc->qd0) != Status::Ok)
          rd.fail("initial.q", "cannot project the initial state onto the constraint");
      } else if (phi > tol || vel > tol) {
        std::ostringstream os;
        os << "initial state off the constraint: |Phi(q0)| = " << phi << ", |J qd0| = " << vel
           << " > tolerance " << tol << " (set initial.project: true to project it)";
        rd.fail(phi > tol ? "initial.q" : "initial.qd", os.str());
      }
    }
    rd.record("initial.q_effective", std::vector<double>(sc->q0.data(), sc->q0.data() + n));
    rd.record("initial.qd_effective", std::vector<double>(sc->qd0.data(), sc->qd0.data() + n));
  }

  // ---- controller
  sc->controller_type =
      rd.choice("controller.type", {"paper", "reduced_state", "adaptive_sensor", "impedance"});
  {
    PaperControllerParams& p = sc->paper;
    p.taylor.p = static_cast<int>(rd.integer("controller.taylor.p", 1));
    p.taylor.T = rd.positive("controller.taylor.T");
    p.taylor.continuity = rd.boolean("controller.taylor.continuity");
    const int rp = r * p.taylor.p;
    auto spd = [&](const char* key, int dim) { return spdMatrix(rd, key, dim); };
    p.K_v = spd("controller.K_v", n);
    p.P = spd("controller.P", n);
    p.K_f = spd("controller.K_f", n);
    if (!p.K_f.isDiagonal(0.0)) rd.fail("controller.K_f", "expected a diagonal matrix (eq. 20)");
    p.Gamma1 = spd("controller.Gamma1", l);
    p.Gamma3 = spd("controller.Gamma3", rp);
    p.B = rd.matrix("controller.B", n, n);
    if (std::abs(p.B.determinant()) < 1e-12)
      rd.fail("controller.B", "expected a nonsingular matrix");
    p.rho_f = rd.nonnegative("controller.rho_f");
    if (rd.has("controller.lambda_p_bound")) {
      const Vector G = rd.vector("controller.lambda_p_bound", r);
      if (!(G.minCoeff() >= 0.0)) rd.fail("controller.lambda_p_bound", "expected bounds >= 0");
      p.rho_lambda = rhoLambdaFromBound(G, p.taylor.T, p.taylor.p);
      rd.record("controller.rho_lambda", p.rho_lambda);
    } else {
      p.rho_lambda = rd.nonnegative("controller.rho_lambda");
    }
    p.eta = rd.nonnegative("controller.eta");
    p.k_eps = rd.positive("controller.k_eps");
    p.eps0 = rd.positive("controller.eps0");
    p.eps_min = rd.nonnegative("controller.eps_min");
    if (rd.has("controller.theta_hat0") == rd.has("controller.theta_hat0_scale"))
      rd.fail("controller", "expected exactly one of theta_hat0 or theta_hat0_scale");
    if (rd.has("controller.theta_hat0")) {
      p.theta_hat0 = rd.vector("controller.theta_hat0", l);
    } else {
      p.theta_hat0 = rd.positive("controller.theta_hat0_scale") * sc->model->parameters();
      rd.record("controller.theta_hat0",
                std::vector<double>(p.theta_hat0.data(), p.theta_hat0.data() + l));
    }
    // sensorless extensions (docs/sensorless.md); defaults are the paper's law
    p.estimator = parseMultiplierEstimator(
        rd.choice("controller.estimator",
                  {"taylor", "model_multiplier", "momentum_observer", "blend", "measured"}));
    if (sc->controller_type == "adaptive_sensor") {
      // the paper's law with the force sensor's reading in place of W_lambda psi_hat
      if (p.estimator != MultiplierEstimator::Taylor &&
          p.estimator != MultiplierEstimator::Measured)
        sc->warnings.push_back(file + ": controller.estimator: " + toString(p.estimator) +
                               " replaced by measured (controller.type adaptive_sensor)");
      p.estimator = MultiplierEstimator::Measured;
      rd.record("controller.estimator", "measured");
    }
    p.model_multiplier.torque =
        parseMultiplierTorque(rd.choice("controller.model_multiplier.torque", {"current", "held"}));
    p.model_multiplier.time_constant = rd.nonnegative("controller.model_multiplier.time_constant");
    p.momentum_observer.gain = rd.positive("controller.momentum_observer.gain");
    p.blend.weight = rd.nonnegative("controller.blend.weight");
    if (p.blend.weight > 1.0) rd.fail("controller.blend.weight", "expected a number in [0, 1]");
    p.blend.source = parseMultiplierEstimator(
        rd.choice("controller.blend.source", {"model_multiplier", "momentum_observer"}));
    p.adaptation =
        parseAdaptationLaw(rd.choice("controller.adaptation", {"gradient", "composite"}));
    p.composite.gain = rd.nonnegative("controller.composite.gain");
    p.composite.filter_bandwidth = rd.positive("controller.composite.filter_bandwidth");
    p.inertia_floor = rd.nonnegative("controller.inertia_floor");
    if (rd.has("controller.theta_min") != rd.has("controller.theta_max"))
      rd.fail("controller", "expected both theta_min and theta_max, or neither");
    if (rd.has("controller.theta_min")) {
      p.theta_min = rd.vector("controller.theta_min", l);
      p.theta_max = rd.vector("controller.theta_max", l);
    }
    try {
      p.validate(n, r, l);
    } catch (const std::invalid_argument& e) {
      rd.fail("controller", e.what());
    }
    // Theorem 1's gain condition (46)
    if (!(minEigenvalue(p.K_v) > 0.5))
      sc->warnings.push_back(file +
                             ": controller.K_v: smallest eigenvalue <= 1/2 violates "
                             "Theorem 1's condition (46) K_vm > 1/2");
    if (!(minEigenvalue(p.P) > 0.5))
      sc->warnings.push_back(file +
                             ": controller.P: smallest eigenvalue <= 1/2 violates "
                             "Theorem 1's condition (46) P_m > 1/2");
  }

  // ---- plant
  sc->plant = rd.choice("plant", {"analytic", "mujoco"});
  if (sc->plant == "analytic") {
    if (rd.has("mujoco")) rd.fail("mujoco", "given, but plant is analytic (set plant: mujoco)");
  } else {
#ifdef APFC_HAVE_MUJOCO
    if (sc->sim.mode != SimulationOptions::Mode::Sampled)
      rd.fail("simulation.mode",
              "plant: mujoco runs in sampled mode only (simulation.mode: "
              "sampled): MuJoCo steps with the torque held over each sample");
    auto o = std::make_shared<MujocoPlantOptions>();
    std::string model = rd.string("mujoco.model", "");
    if (model.empty()) rd.fail("mujoco.model", "missing required key (the MJCF file)");
    if (std::filesystem::path(model).is_relative())
      model = (std::filesystem::path(file).parent_path() / model).string();
    o->model = std::filesystem::path(model).lexically_normal().string();
    if (rd.has("mujoco.joints")) {
      const YAML::Node js = rd.node("mujoco.joints");
      if (!js.IsSequence() || static_cast<int>(js.size()) != n)
        rd.fail("mujoco.joints", "expected a list of " + std::to_string(n) + " joint names");
      for (const auto& j : js) o->joints.push_back(j.as<std::string>());
      rd.record("mujoco.joints", o->joints);
    }
    o->actuation = rd.choice("mujoco.actuation", {"motors", "applied"}) == "motors"
                       ? MujocoPlantOptions::Actuation::Motors
                       : MujocoPlantOptions::Actuation::Applied;
    if (rd.has("mujoco.timestep")) o->timestep = rd.positive("mujoco.timestep");
    if (rd.has("mujoco.integrator")) {
      const std::string in = rd.choice("mujoco.integrator", {"euler", "rk4", "implicit"});
      o->integrator = in == "euler" ? MujocoPlantOptions::Integrator::Euler
                      : in == "rk4" ? MujocoPlantOptions::Integrator::Rk4
                                    : MujocoPlantOptions::Integrator::Implicit;
    }
    if (rd.has("mujoco.solver_tolerance"))
      o->solver_tolerance = rd.positive("mujoco.solver_tolerance");
    if (rd.has("mujoco.solver_iterations"))
      o->solver_iterations = static_cast<int>(rd.integer("mujoco.solver_iterations", 1));
    o->tool_geom = rd.string("mujoco.tool_geom", "tool");
    o->table_geom = rd.string("mujoco.table_geom", "table");
    o->equality = rd.string("mujoco.equality", "");
    if (rd.has("mujoco.normal")) o->normal = rd.vector("mujoco.normal", 3);
    if (rd.has("mujoco.table_shift")) o->table_shift = rd.vector("mujoco.table_shift", 3);
    if (rd.has("mujoco.solref")) {
      const Vector v = rd.vector("mujoco.solref", 2);
      o->solref = std::array<double, 2>{v[0], v[1]};
    }
    if (rd.has("mujoco.solimp")) {
      const Vector v = rd.vector("mujoco.solimp", 5);
      o->solimp = std::array<double, 5>{v[0], v[1], v[2], v[3], v[4]};
    }
    if (rd.has("mujoco.friction")) {
      const Vector v = rd.vector("mujoco.friction", 3);
      o->friction = std::array<double, 3>{v[0], v[1], v[2]};
    }
    if (rd.has("mujoco.condim")) o->condim = static_cast<int>(rd.integer("mujoco.condim", 1));
    o->check_reachable = rd.boolean("mujoco.check_reachable");
    {
      // a number > 0, or .inf (never)
      const YAML::Node t = rd.valueOrDefault("mujoco.contact_loss_timeout");
      double v = 0.0;
      try {
        v = t.as<double>();
      } catch (const YAML::Exception&) {
        rd.fail("mujoco.contact_loss_timeout", "expected a number > 0 or .inf");
      }
      if (!(v > 0.0)) rd.fail("mujoco.contact_loss_timeout", "expected a number > 0 or .inf");
      o->contact_loss_timeout = v;
      if (std::isfinite(v))
        rd.record("mujoco.contact_loss_timeout", v);
      else
        rd.record("mujoco.contact_loss_timeout", ".inf");
    }
    o->bilateral_tolerance = rd.positive("mujoco.bilateral_tolerance");
    // every bound at once, then the model itself: loading it here turns a bad file, a missing
    // geom or joint, an unreachable table or a timestep that does not divide the control period
    // into an input error before anything runs
    const auto bad = o->violations();
    if (!bad.empty()) {
      const auto colon = bad.front().find(':');
      rd.fail("mujoco." + bad.front().substr(0, colon), bad.front().substr(colon + 2));
    }
    try {
      MujocoPlant probe(*o, sc->constraint.get());
      if (probe.nq() != n)
        rd.fail("mujoco.joints", "the MuJoCo model drives " + std::to_string(probe.nq()) +
                                     " joints, the robot has " + std::to_string(n));
      try {
        probe.stepsPerPeriod(sc->sim.control_period);
      } catch (const std::invalid_argument& e) {
        rd.fail(rd.has("mujoco.timestep") ? "mujoco.timestep" : "simulation.control_rate",
                e.what());
      }
    } catch (const ScenarioError&) {
      throw;
    } catch (const std::exception& e) {
      const std::string what = e.what();
      rd.fail(what.find("reach") != std::string::npos ? "mujoco.table_shift" : "mujoco.model",
              what);
    }
    sc->mujoco = std::move(o);
#else
    rd.fail("plant", "this build has no MuJoCo support (APFC_WITH_MUJOCO=OFF)");
#endif
  }

  // ---- baselines (docs/baselines.md)
  {
    auto spd = [&](const char* key, int dim) { return spdMatrix(rd, key, dim); };
    ReducedStateParams& rs = sc->reduced_state;
    rs.K_p = spd("controller.reduced_state.K_p", n);
    rs.K_d = spd("controller.reduced_state.K_d", n);
    rs.K_F = rd.matrix("controller.reduced_state.K_F", r, r);
    if ((rs.K_F - rs.K_F.transpose()).norm() > 1e-12 * (1.0 + rs.K_F.norm()))
      rd.fail("controller.reduced_state.K_F", "expected a symmetric matrix");
    if (!(minEigenvalue(rs.K_F) >= 0.0))
      rd.fail("controller.reduced_state.K_F", "expected a positive semidefinite matrix");
    rs.theta = sc->model->parameters();
    ImpedanceParams& im = sc->impedance;
    im.K = spd("controller.impedance.K", n);
    im.D = spd("controller.impedance.D", n);
    im.k_env = rd.positive("controller.impedance.k_env");
    im.theta_hat0 = sc->paper.theta_hat0;

    ForceSensorParams& fs = sc->sim.force_sensor;
    fs.bandwidth = rd.nonnegative("force_sensor.bandwidth");
    fs.noise_std = rd.nonnegative("force_sensor.noise_std");
    fs.bias = rd.any("force_sensor.bias");
    fs.seed = static_cast<std::uint64_t>(rd.integer("force_sensor.seed", 0));

    // the sensor loop: a reading one step (continuous) or one sample (sampled) old feeds back
    // through a gain k, with the filter gain a per reading: e_k+1 = (1 - a (1 + k)) e_k, stable
    // for a (1 + k) < 2 (k = max K_f for adaptive_sensor, whose loop gain is K_f when K_f = k I)
    double k_loop = -1.0;
    const char* k_key = "";
    if (sc->controller_type == "reduced_state") {
      Eigen::SelfAdjointEigenSolver<Matrix> es(rs.K_F, Eigen::EigenvaluesOnly);
      k_loop = es.eigenvalues().maxCoeff();
      k_key = "controller.reduced_state.K_F";
    } else if (sc->paper.estimator == MultiplierEstimator::Measured) {
      k_loop = sc->paper.K_f.diagonal().maxCoeff();
      k_key = "controller.K_f";
    }
    if (k_loop >= 0.0) {
      const SimulationOptions& so = sc->sim;
      const double dt = so.mode == SimulationOptions::Mode::Sampled          ? so.control_period
                        : so.integrator.kind == IntegratorOptions::Kind::Rk4 ? so.integrator.dt
                                                                             : so.integrator.dt_max;
      const double a = ForceSensor::filterGain(fs.bandwidth, dt);
      if (a * (1.0 + k_loop) >= 2.0) {
        std::ostringstream os;
        os << "the force-sensor loop e_k+1 = (1 - a (1 + k)) e_k is unstable: k = " << k_loop
           << " (" << k_key << "), a = " << a << " (force_sensor.bandwidth " << fs.bandwidth
           << " Hz over " << dt << " s); expected a (1 + k) < 2 (lower the gain or set a "
           << "bandwidth > 0)";
        rd.fail("force_sensor.bandwidth", os.str());
      }
    }
  }

  // ---- report
  {
    if (rd.has("report.t_transient")) {
      sc->t_transient = rd.nonnegative("report.t_transient");
      if (!(sc->t_transient < sc->sim.duration))
        rd.fail("report.t_transient", "expected a time < simulation.duration");
    } else {
      rd.record("report.t_transient", 0.5 * sc->sim.duration);
    }
    const std::string cw = rd.string("report.compare_with", "");
    if (!cw.empty()) {
      std::filesystem::path cp(cw);
      if (cp.is_relative()) cp = std::filesystem::path(file).parent_path() / cp;
      if (!std::filesystem::exists(cp))
        rd.fail("report.compare_with", "no such file " + cp.string());
      sc->compare_with = cp.string();
    }
  }

  // ---- disturbance
  {
    DisturbanceParams d;
    const std::string type =
        rd.choice("disturbance.type", {"none", "constant", "sinusoidal", "friction"});
    auto vec = [&](const char* key) {
      if (rd.has(key)) return rd.vector(key, n);
      rd.record(key, std::vector<double>(n, 0.0));
      return Vector(Vector::Zero(n));
    };
    d.amplitude = vec("disturbance.amplitude");
    d.viscous = vec("disturbance.viscous");
    d.coulomb = vec("disturbance.coulomb");
    d.omega = rd.any("disturbance.omega");
    d.coulomb_velocity = rd.positive("disturbance.coulomb_velocity");
    using K = DisturbanceParams::Kind;
    d.kind = type == "none"         ? K::None
             : type == "constant"   ? K::Constant
             : type == "sinusoidal" ? K::Sinusoidal
                                    : K::Friction;
    if (d.kind != K::None && sc->plant == "mujoco")
      rd.fail("disturbance.type",
              "the joint disturbance T_d is applied by the analytic plant "
              "only; with plant: mujoco expected none");
    sc->disturbance = std::make_unique<Disturbance>(d);
  }
  return sc;
}

}  // namespace apfc

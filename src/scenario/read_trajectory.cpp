// trajectory.*: joint time laws completed by Phi(q) = 0, or a task-space path on the surface;
// force.*: the force set-point and its schedule.
#include <set>

#include "component_readers.hpp"

namespace apfc::scenario {

namespace {

void readJointLaws(const Reader& rd, Scenario& sc, int n, int r) {
  const YAML::Node ind = rd.valueOrDefault("trajectory.independent");
  const Vector iv = rd.toVector("trajectory.independent", ind, n - r);
  std::set<int> seen;
  for (int k = 0; k < iv.size(); ++k) {
    const int j = static_cast<int>(std::lround(iv[k]));
    if (j != iv[k] || j < 1 || j > n || !seen.insert(j).second)
      rd.fail("trajectory.independent", "expected " + std::to_string(n - r) +
                                            " distinct joint numbers in 1.." + std::to_string(n));
    sc.independent.push_back(j - 1);
  }
  const YAML::Node laws = rd.valueOrDefault("trajectory.laws");
  if (!laws.IsSequence() || static_cast<int>(laws.size()) != n - r)
    rd.fail("trajectory.laws", "expected a list of " + std::to_string(n - r) + " time laws");
  nlohmann::json rec = nlohmann::json::array();
  for (size_t k = 0; k < laws.size(); ++k) {
    const YAML::Node law = laws[k];
    if (!law.IsMap()) rd.fail("trajectory.laws", "expected each law to be a map");
    SineLaw sl;
    std::set<std::string> given;
    for (auto it = law.begin(); it != law.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (!given.insert(key).second)
        rd.fail("trajectory.laws",
                "law " + std::to_string(k + 1) + ": duplicate key '" + key + "'");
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
    sc.laws.push_back(sl);
    rec.push_back({{"amplitude", sl.amplitude},
                   {"omega", sl.omega},
                   {"phase", sl.phase},
                   {"offset", sl.offset},
                   {"rate", sl.rate}});
  }
  rd.record("trajectory.laws", rec);
}

void readTaskPath(const Reader& rd, Scenario& sc) {
  const int m = sc.constraint->sensorDim();
  TaskPathParams& tp = sc.task_path;
  const std::string shape = rd.choice("trajectory.path", {"circle", "figure_eight", "line"});
  tp.shape = shape == "circle"         ? TaskPathParams::Shape::Circle
             : shape == "figure_eight" ? TaskPathParams::Shape::FigureEight
                                       : TaskPathParams::Shape::Line;
  tp.center = rd.vector("trajectory.center", m);
  // the in-plane directions default to the first two axes, sized to the surface
  auto dir = [&](const char* key, int axis) {
    Vector v = Vector::Zero(m);
    if (rd.has(key)) {
      v = rd.vector(key, m);
    } else {
      if (axis < m) v[axis] = 1.0;
      rd.recordVector(key, v);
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
  tp.radius = rd.number("trajectory.radius");
  tp.period = rd.number("trajectory.period");
  sc.task_options.grid_dt = rd.number("trajectory.grid_dt");
}

}  // namespace

void readTrajectory(const Reader& rd, Scenario& sc, const LoadState& ls) {
  sc.trajectory_type = rd.choice("trajectory.type", {"joint", "task"});
  if (sc.trajectory_type == "joint")
    readJointLaws(rd, sc, ls.n, ls.r);
  else
    readTaskPath(rd, sc);
}

void readForce(const Reader& rd, Scenario& sc, const LoadState& ls) {
  const int r = ls.r;
  sc.ref_template = Reference(ls.n, r, sc.constraint->sensorDim());
  if (rd.has("force.lambda_d") == rd.has("force.F_sd"))
    rd.fail("force", "expected exactly one of lambda_d or F_sd");
  if (!rd.has("force.lambda_d")) {
    if (rd.has("force.schedule")) rd.fail("force.schedule", "needs force.lambda_d, not F_sd");
    if (sc.constraint->sensorDim() == 0)
      rd.fail("force.F_sd", "this constraint has no sensor frame; give lambda_d");
    sc.ref_template.F_sd = rd.vector("force.F_sd", sc.constraint->sensorDim());
    sc.ref_template.cartesian_force = true;
    return;
  }
  sc.ref_template.lambda_d = rd.vector("force.lambda_d", r);
  if (!rd.has("force.schedule")) return;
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
    if (!sc.force_steps.empty() && !(fs.t > sc.force_steps.back().t))
      rd.fail("force.schedule", "step " + std::to_string(k + 1) + ": expected times increasing");
    rec.push_back({{"t", fs.t},
                   {"lambda_d", std::vector<double>(fs.lambda_d.data(), fs.lambda_d.data() + r)}});
    sc.force_steps.push_back(std::move(fs));
  }
  rd.record("force.schedule", rec);
}

}  // namespace apfc::scenario

// The arm's animation frames and the scene they are drawn in.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "apfc/scenario/arm_geometry.hpp"
#include "report_parts.hpp"

using nlohmann::json;

namespace apfc::cli::report {

double round5(double x) {
  if (!std::isfinite(x)) return x;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.5g", x);
  return std::strtod(buf, nullptr);
}

namespace {

// The joint vector of base columns (q or qd) at row k; false when a column is missing.
bool jointRow(const Csv& csv, const char* base, int n, size_t k, Vector& out) {
  for (int i = 0; i < n; ++i) {
    const int c = csv.find(std::string(base) + "_" + std::to_string(i + 1));
    if (c < 0) return false;
    out[i] = csv.cols[c][k];
  }
  return true;
}

void put(json& arr, const Eigen::Vector3d& p) {
  for (int i = 0; i < 3; ++i) arr.push_back(round5(p[i]));
}

}  // namespace

ToolSeries toolSeries(const Scenario& sc, const Csv& csv) {
  ToolSeries out;
  if (!sc.tool_point) return out;
  ArmGeometry geo(sc);
  const int n = sc.model->nq(), r = sc.constraint->dim();
  Vector q(n), qd(n);
  for (size_t k = 0; k < csv.rows(); ++k) {
    if (!jointRow(csv, "q", n, k, q) || !jointRow(csv, "qd", n, k, qd)) return {};
    const Eigen::Vector3d e = geo.tool(q) - geo.tool(qd);
    // the normal: the force direction of lambda = 1 (r = 1), else no normal component
    double en = 0.0;
    if (r == 1) en = e.dot(geo.force(q, Vector::Ones(1)).normalized());
    out.error_mm.push_back(1e3 * e.norm());
    out.normal_error_mm.push_back(1e3 * en);
  }
  return out;
}

void SceneBuilder::add(const Eigen::Vector3d& p) {
  lo_ = lo_.cwiseMin(p);
  hi_ = hi_.cwiseMax(p);
}

json animation(const Scenario& sc, const Csv& csv, bool estimates, SceneBuilder& scene) {
  ArmGeometry geo(sc);
  const int n = sc.model->nq(), r = sc.constraint->dim();
  const size_t rows = csv.rows();
  const size_t frames = std::min<size_t>(rows, kMaxFrames);
  Vector q(n), qd(n), lam(r), lam_hat(r);
  const bool has_hat = estimates && csv.find("lambda_hat_1") >= 0;
  json t = json::array(), pts = json::array(), tool = json::array(), tool_d = json::array();
  json F = json::array(), F_hat = json::array(), mag = json::array(), mag_hat = json::array();
  int nj = 0;
  for (size_t f = 0; f < frames; ++f) {
    const size_t k = frames > 1 ? f * (rows - 1) / (frames - 1) : 0;
    if (!jointRow(csv, "q", n, k, q) || !jointRow(csv, "qd", n, k, qd) ||
        !jointRow(csv, "lambda", r, k, lam))
      return nullptr;
    if (has_hat) jointRow(csv, "lambda_hat", r, k, lam_hat);
    t.push_back(round5(csv.cols[0][k]));
    const auto p = geo.points(q);
    nj = static_cast<int>(p.size());
    for (const auto& x : p) {
      put(pts, x);
      scene.add(x);
    }
    const Eigen::Vector3d tp = geo.tool(q), td = geo.tool(qd);
    put(tool, tp);
    put(tool_d, td);
    scene.add(td);
    const Eigen::Vector3d f1 = geo.force(q, lam);
    put(F, f1);
    mag.push_back(round5(f1.norm()));
    scene.addForce(f1.norm());
    scene.mean_ += td;
    scene.normal_sum_ += f1;
    ++scene.count_;
    if (has_hat) {
      const Eigen::Vector3d f2 = geo.force(q, lam_hat);
      put(F_hat, f2);
      mag_hat.push_back(round5(f2.norm()));
    }
  }
  return {{"t", t},
          {"nj", nj},
          {"pts", pts},
          {"tool", tool},
          {"tool_d", tool_d},
          {"F", F},
          {"F_hat", has_hat ? F_hat : json(nullptr)},
          {"lam", mag},
          {"lam_hat", has_hat ? mag_hat : json(nullptr)}};
}

json SceneBuilder::finish(const Scenario& sc, const json& values) {
  json out;
  const bool flat = (hi_.z() - lo_.z()) < 1e-9 && std::abs(hi_.z()) < 1e-9;
  const int dim = flat ? 2 : 3;
  const Eigen::Vector3d mean =
      count_ > 0 ? Eigen::Vector3d(mean_ / count_) : Eigen::Vector3d::Zero();
  Eigen::Vector3d nsum =
      normal_sum_.norm() > 0 ? normal_sum_.normalized() : Eigen::Vector3d::UnitZ();
  const json& c = values.value("constraint", json::object());
  const std::string type = c.value("type", std::string());
  json sf = nullptr;
  auto vec3 = [&](const char* key, Eigen::Vector3d fallback) {
    if (c.contains(key) && c[key].is_array() && c[key].size() == 3)
      return Eigen::Vector3d(c[key][0].get<double>(), c[key][1].get<double>(),
                             c[key][2].get<double>());
    return fallback;
  };
  if (type == "worktable") {
    const double y0 = c.value("y0", 0.0);
    sf = {{"type", "line2d"},
          {"n", {0.0, 1.0}},
          {"c", y0},
          {"side", nsum.y() >= 0 ? 1 : -1},
          {"label", "worktable y = " + std::to_string(y0).substr(0, 5) + " m"}};
  } else if (type == "plane") {
    const Eigen::Vector3d nn = vec3("normal", Eigen::Vector3d::UnitZ()).normalized();
    const double off = c.value("offset", 0.0) / vec3("normal", Eigen::Vector3d::UnitZ()).norm();
    const Eigen::Vector3d anchor = mean - (nn.dot(mean) - off) * nn;
    if (dim == 2)
      sf = {{"type", "line2d"},
            {"n", {nn.x(), nn.y()}},
            {"c", off},
            {"side", nn.dot(nsum) >= 0 ? 1 : -1},
            {"label", "constraint plane"}};
    else
      sf = {{"type", "plane"},
            {"normal", {nn.x(), nn.y(), nn.z()}},
            {"anchor", {anchor.x(), anchor.y(), anchor.z()}}};
    add(anchor);
  } else if (type == "sphere") {
    const Eigen::Vector3d ctr = vec3("center", Eigen::Vector3d::Zero());
    sf = {{"type", "sphere"},
          {"center", {ctr.x(), ctr.y(), ctr.z()}},
          {"radius", c.value("radius", 0.1)}};
  } else if (type == "line") {
    const Eigen::Vector3d p = vec3("point", Eigen::Vector3d::Zero());
    const Eigen::Vector3d d = vec3("direction", Eigen::Vector3d::UnitX()).normalized();
    const Eigen::Vector3d anchor = p + d * d.dot(mean - p);
    sf = {{"type", "line"},
          {"direction", {d.x(), d.y(), d.z()}},
          {"anchor", {anchor.x(), anchor.y(), anchor.z()}}};
  }
  (void)sc;
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.08 * (hi_ - lo_).norm() + 0.02);
  const Eigen::Vector3d lo = lo_ - pad, hi = hi_ + pad;
  // arrows: the 95th percentile of |F| drawn a third of the scene long, at a round scale
  std::vector<double> fs = forces_;
  double fref = 1.0;
  if (!fs.empty()) {
    std::nth_element(fs.begin(), fs.begin() + fs.size() * 95 / 100, fs.end());
    fref = std::max(fs[fs.size() * 95 / 100], 1e-3);
  }
  const double want = 0.35 * (hi - lo).head(dim).norm() / fref;  // m per N
  const double per01 = 0.1 / want;                               // N per 0.1 m
  const double mag = std::pow(10.0, std::floor(std::log10(per01)));
  double nice = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= per01) {
      nice = m * mag;
      break;
    }
  out["dim"] = dim;
  out["bounds"] = {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};
  out["surface"] = sf;
  out["force_scale"] = 0.1 / nice;
  return out;
}

}  // namespace apfc::cli::report

// The report's time series: every column group of trajectory.csv, decimated to min/max pairs per
// time bucket (a bucket is about one pixel column of a wide screen), so that chattering keeps its
// envelope while the page stays small. The exact values stay in the CSV.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "report_parts.hpp"

using nlohmann::json;

namespace apfc::cli::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr long kValueBudget = 300000;  // numbers in the page's plots, all series together
constexpr int kMaxBuckets = 2000, kMinBuckets = 400;

struct Series {
  std::string label;
  int run = 0, component = 0;
  bool dash = false;
  std::vector<double> y;  // one per CSV row of its run
};

struct Group {
  std::string title, unit;
  std::vector<Series> series;
};

std::vector<double> column(const Csv& csv, const std::string& name) {
  const int c = csv.find(name);
  return c < 0 ? std::vector<double>{} : csv.cols[c];
}

std::vector<double> diff(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out(a.size());
  for (size_t k = 0; k < a.size(); ++k) out[k] = a[k] - b[k];
  return out;
}

int count(const Csv& csv, const std::string& base) {
  int i = 0;
  while (csv.find(base + "_" + std::to_string(i + 1)) >= 0) ++i;
  return i;
}

// The groups of one run, appended to groups (matched by title across the runs).
void addRun(std::vector<Group>& groups, const RunInput& run, int r, const ToolSeries& tool,
            bool many) {
  const Csv& csv = run.csv;
  const std::string pre = many ? run.name + ": " : "";
  auto group = [&](const std::string& title, const std::string& unit) -> Group& {
    for (auto& g : groups)
      if (g.title == title) return g;
    groups.push_back({title, unit, {}});
    return groups.back();
  };
  auto add = [&](Group& g, std::string label, int comp, std::vector<double> y, bool dash = false) {
    if (y.empty()) return;
    g.series.push_back({pre + label, r, comp, dash, std::move(y)});
  };
  auto idx = [](const std::string& b, int i) { return b + "_" + std::to_string(i + 1); };
  const int n = count(csv, "q"), m = count(csv, "lambda"), l = count(csv, "theta_hat");
  const bool estimates = run.summary.value("estimates_multipliers", true);

  Group& qe = group("Joint position error q − q_d", "rad");
  for (int i = 0; i < n; ++i)
    add(qe, "q" + std::to_string(i + 1) + " − q" + std::to_string(i + 1) + "d", i,
        diff(column(csv, idx("q", i)), column(csv, idx("qd", i))));
  Group& ve = group("Joint velocity error q̇ − q̇_d", "rad/s");
  for (int i = 0; i < n; ++i)
    add(ve, "dq" + std::to_string(i + 1) + " − dq" + std::to_string(i + 1) + "d", i,
        diff(column(csv, idx("dq", i)), column(csv, idx("dqd", i))));
  Group& qq = group("Joint positions q (solid) and q_d (dashed)", "rad");
  for (int i = 0; i < n; ++i) {
    add(qq, "q" + std::to_string(i + 1), i, column(csv, idx("q", i)));
    if (!many) add(qq, "q" + std::to_string(i + 1) + "d", i, column(csv, idx("qd", i)), true);
  }
  Group& vv = group("Joint velocities q̇", "rad/s");
  for (int i = 0; i < n; ++i) add(vv, "dq" + std::to_string(i + 1), i, column(csv, idx("dq", i)));
  Group& lg = group("Contact force λ, estimate λ̂, set-point λ_d", "N");
  for (int j = 0; j < m; ++j) {
    const std::string s = std::to_string(j + 1);
    add(lg, "λ" + s, 3 * j, column(csv, idx("lambda", j)));
    if (estimates) add(lg, "λ̂" + s, 3 * j + 1, column(csv, idx("lambda_hat", j)));
    add(lg, "λ" + s + "_d", 3 * j + 2, column(csv, idx("lambda_d", j)), true);
  }
  if (estimates) {
    Group& le = group("Force estimation error λ − λ̂", "N");
    for (int j = 0; j < m; ++j)
      add(le, "λ" + std::to_string(j + 1) + " − λ̂" + std::to_string(j + 1), j,
          diff(column(csv, idx("lambda", j)), column(csv, idx("lambda_hat", j))));
  }
  // the parameters: raw with their true values when few, else each over its true value
  const json& model = run.summary.value("model", json::object());
  const auto names = model.value("parameter_names", std::vector<std::string>{});
  const auto truth = model.value("true_parameters", std::vector<double>{});
  const bool normalise = l > 6 && truth.size() == static_cast<size_t>(l);
  Group& th = group(normalise ? "Parameter estimates θ̂_k / θ_k (1 = the true value)"
                              : "Parameter estimates θ̂ (dashed: true values)",
                    normalise ? "" : "SI");
  for (int k = 0; k < l; ++k) {
    const std::string nm = k < static_cast<int>(names.size()) ? names[k] : idx("theta", k);
    std::vector<double> y = column(csv, idx("theta_hat", k));
    if (normalise) {
      const double d = std::abs(truth[k]) > 1e-12 ? truth[k] : kNaN;
      for (auto& v : y) v /= d;
      add(th, nm, k, std::move(y));
    } else {
      add(th, nm, k, y);
      if (!many && k < static_cast<int>(truth.size()))
        add(th, nm + " true", k, std::vector<double>(y.size(), truth[k]), true);
    }
  }
  Group& tg = group("Joint torques τ", "N m");
  for (int i = 0; i < n; ++i) add(tg, "τ" + std::to_string(i + 1), i, column(csv, idx("tau", i)));
  // the actuator torque, when it differs from tau (saturation, actuator dynamics)
  bool differs = false;
  for (int i = 0; i < n && !differs; ++i) {
    const auto a = column(csv, idx("tau", i)), b = column(csv, idx("Gamma", i));
    for (size_t k = 0; k < b.size() && !differs; ++k) differs = std::abs(a[k] - b[k]) > 1e-9;
  }
  if (differs) {
    Group& ag = group("Actuator torques Γ", "N m");
    for (int i = 0; i < n; ++i)
      add(ag, "Γ" + std::to_string(i + 1), i, column(csv, idx("Gamma", i)));
  }
  add(group("Constraint residual Φ", "m"), "Φ", 0, column(csv, "phi"));
  if (!tool.error_mm.empty()) {
    Group& tp = group("Tool point error (Cartesian)", "mm");
    add(tp, "|p − p_d|", 0, tool.error_mm);
    add(tp, "normal component", 1, tool.normal_error_mm, true);
  }
  const int phi = csv.find("phi");
  if (phi >= 0 && phi + 1 < static_cast<int>(csv.names.size())) {
    Group& sg = group("Controller signals", "");
    for (size_t c = phi + 1; c < csv.names.size(); ++c)
      add(sg, csv.names[c], static_cast<int>(c) - phi - 1, csv.cols[c]);
  }
}

}  // namespace

json plotData(const std::vector<RunInput>& runs, const std::vector<ToolSeries>& tools) {
  std::vector<Group> groups;
  for (size_t r = 0; r < runs.size(); ++r)
    addRun(groups, runs[r], static_cast<int>(r), tools[r], runs.size() > 1);
  long nseries = 0;
  size_t rows = 0;
  double t0 = 1e300, t1 = -1e300;
  for (const auto& g : groups) nseries += static_cast<long>(g.series.size());
  for (const auto& run : runs) {
    rows = std::max(rows, run.csv.rows());
    t0 = std::min(t0, run.csv.cols[0].front());
    t1 = std::max(t1, run.csv.cols[0].back());
  }
  const long budget = kValueBudget / std::max(1L, 2 * nseries);
  const int buckets = static_cast<int>(std::min<long>(
      std::max<long>(rows / 2, 1), std::clamp<long>(budget, kMinBuckets, kMaxBuckets)));
  const double w = (t1 - t0) / buckets;
  json x = json::array();
  for (int b = 0; b < buckets; ++b) {
    x.push_back(round5(t0 + (b + 0.25) * w));
    x.push_back(round5(t0 + (b + 0.75) * w));
  }
  // bucket of each row, per run
  std::vector<std::vector<int>> bucket_of(runs.size());
  for (size_t r = 0; r < runs.size(); ++r)
    for (double t : runs[r].csv.cols[0])
      bucket_of[r].push_back(std::min(buckets - 1, static_cast<int>((t - t0) / w)));
  json jgroups = json::array();
  for (const auto& g : groups) {
    if (g.series.empty()) continue;
    json js = json::array();
    for (const auto& s : g.series) {
      // per bucket the minimum and the maximum, in the order they occur
      std::vector<double> lo(buckets, kNaN), hi(buckets, kNaN);
      std::vector<long> klo(buckets, -1), khi(buckets, -1);
      const auto& bo = bucket_of[s.run];
      for (size_t k = 0; k < s.y.size(); ++k) {
        const int b = bo[k];
        const double v = s.y[k];
        if (!std::isfinite(v)) continue;
        if (klo[b] < 0 || v < lo[b]) lo[b] = v, klo[b] = static_cast<long>(k);
        if (khi[b] < 0 || v > hi[b]) hi[b] = v, khi[b] = static_cast<long>(k);
      }
      json d = json::array();
      for (int b = 0; b < buckets; ++b) {
        const bool lo_first = klo[b] <= khi[b];
        d.push_back(round5(lo_first ? lo[b] : hi[b]));
        d.push_back(round5(lo_first ? hi[b] : lo[b]));
      }
      js.push_back({{"label", s.label},
                    {"run", s.run},
                    {"component", s.component},
                    {"dash", s.dash},
                    {"data", std::move(d)}});
    }
    jgroups.push_back({{"title", g.title}, {"unit", g.unit}, {"series", std::move(js)}});
  }
  return {{"x", std::move(x)},
          {"groups", std::move(jgroups)},
          {"buckets", buckets},
          {"note", "min and max of each of " + std::to_string(buckets) + " time buckets (" +
                       std::to_string(rows) + " CSV rows; exact values in trajectory.csv)"}};
}

}  // namespace apfc::cli::report

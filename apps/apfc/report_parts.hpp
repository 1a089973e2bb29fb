// The pieces of a report page's data (report_data.hpp): the animation and its scene
// (report_anim.cpp) and the decimated time series (report_series.cpp).
#pragma once

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <vector>

#include "apfc/scenario/scenario.hpp"
#include "report_data.hpp"

namespace apfc::cli::report {

// x rounded to 5 significant digits (the page's precision; the CSV keeps the exact values).
double round5(double x);

// The tool point's error against the desired one at every CSV row [mm]: its norm, and its
// component along the constraint normal. Empty when the run has no tool point.
struct ToolSeries {
  std::vector<double> error_mm, normal_error_mm;
};
ToolSeries toolSeries(const Scenario& scenario, const Csv& csv);

// Bounds of everything drawn, gathered over the runs' animations.
class SceneBuilder {
 public:
  void add(const Eigen::Vector3d& p);
  void addForce(double magnitude) { forces_.push_back(magnitude); }
  // {dim, bounds, surface, force_scale} for the scenario's constraint (values: summary.scenario).
  nlohmann::json finish(const Scenario& scenario, const nlohmann::json& values);

 private:
  Eigen::Vector3d lo_ = Eigen::Vector3d::Constant(1e300), hi_ = Eigen::Vector3d::Constant(-1e300);
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero(), normal_sum_ = Eigen::Vector3d::Zero();
  long count_ = 0;
  std::vector<double> forces_;
  friend nlohmann::json animation(const Scenario&, const Csv&, bool, SceneBuilder&);
};

// Up to kMaxFrames frames: {t, nj, pts, tool, tool_d, F, F_hat, lam, lam_hat}, flat arrays.
constexpr int kMaxFrames = 1500;
nlohmann::json animation(const Scenario& scenario, const Csv& csv, bool estimates,
                         SceneBuilder& scene);

// {x, groups: [{title, unit, series: [{label, run, component, dash, data}]}], note}: every
// column group, min/max per bucket on a time grid shared by the runs.
nlohmann::json plotData(const std::vector<RunInput>& runs, const std::vector<ToolSeries>& tools);

}  // namespace apfc::cli::report

#include "report_command.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "apfc/scenario/run.hpp"
#include "report_data.hpp"
#include "report_page.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace apfc::cli {

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitOutputFailed = 4;

// The runs of a directory: itself (summary.json), or the controllers of an `apfc compare`
// directory (comparison.json naming the subdirectories).
std::vector<report::RunInput> readRuns(const fs::path& dir, std::string& title,
                                       std::string& subtitle) {
  std::vector<report::RunInput> runs;
  const fs::path cmp = dir / "comparison.json";
  if (!fs::exists(dir / "summary.json") && fs::exists(cmp)) {
    std::ifstream in(cmp);
    json c;
    try {
      c = json::parse(in);
    } catch (const json::exception& e) {
      throw std::runtime_error(cmp.string() + ": not valid JSON: " + e.what());
    }
    std::vector<std::string> names;
    for (const auto& e : c.value("controllers", json::array()))
      if (e.is_object() && (e.contains("dir") || e.contains("name")))
        names.push_back(e.value("dir", e.value("name", std::string())));
      else if (e.is_string())
        names.push_back(e.get<std::string>());
    if (names.empty())  // the subdirectories that hold a run
      for (const auto& e : fs::directory_iterator(dir))
        if (e.is_directory() && fs::exists(e.path() / "summary.json"))
          names.push_back(e.path().filename().string());
    for (const auto& n : names) {
      if (!fs::exists(dir / n / "trajectory.csv")) continue;  // a failed run has no series
      runs.push_back(report::readRun((dir / n).string(), n));
    }
    if (runs.empty())
      throw std::runtime_error(cmp.string() + ": no controller directory with a trajectory.csv");
    title = "apfc compare: " + runs[0].summary["scenario"].value("name", std::string());
    subtitle = std::to_string(runs.size()) + " controllers on one scenario (" + dir.string() + ")";
    return runs;
  }
  runs.push_back(report::readRun(dir.string(), ""));
  const json& s = runs[0].summary["scenario"];
  title = "apfc run: " + s.value("name", std::string());
  subtitle = s.value("description", std::string()) + " (" + dir.string() + ")";
  return runs;
}

}  // namespace

void addReportCommand(CLI::App& app, ReportRequest& req) {
  auto* r = app.add_subcommand(
      "report",
      "Write one self-contained HTML page of a run directory (or of an `apfc compare` "
      "directory): interactive plots, the summary, the arm animated on its constraint");
  r->add_option("run_dir", req.dir, "A directory written by `apfc run` or `apfc compare`")
      ->required();
  r->add_option("--out,-o", req.out, "The HTML file (default: RUN_DIR/report.html)");
  r->add_flag("--quiet,-q", req.quiet, "Print nothing on success");
}

std::string writeReport(const std::string& dir, const std::string& out, bool* bad_input) {
  if (bad_input) *bad_input = false;
  if (!report::havePageAssets())
    return "report: this apfc was built without the report page (APFC_WITH_REPORT=OFF)";
  std::string title, subtitle;
  json data;
  try {
    const auto runs = readRuns(fs::path(dir), title, subtitle);
    data = report::reportData(runs, title, subtitle);
  } catch (const std::exception& e) {
    if (bad_input) *bad_input = true;
    return std::string("report: ") + e.what();
  }
  try {
    apfc::writeFileAtomically(out, report::pageHtml(data));
  } catch (const std::exception& e) {
    return std::string("report: ") + e.what();
  }
  return "";
}

int reportCommand(const ReportRequest& req) {
  const std::string out = req.out.empty() ? (fs::path(req.dir) / "report.html").string() : req.out;
  bool bad = false;
  const std::string err = writeReport(req.dir, out, &bad);
  if (!err.empty()) {
    std::fprintf(stderr, "apfc: %s\n", err.c_str());
    return bad ? kExitBadInput : kExitOutputFailed;
  }
  if (!req.quiet)
    std::fprintf(stderr, "apfc: report %s (%.1f MB)\n", out.c_str(),
                 static_cast<double>(fs::file_size(out)) / 1e6);
  return 0;
}

}  // namespace apfc::cli

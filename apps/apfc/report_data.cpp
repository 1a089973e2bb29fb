#include "report_data.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "apfc/scenario/keys.hpp"
#include "report_parts.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace apfc::cli::report {

int Csv::find(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

Csv readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  Csv csv;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ":1: expected a header line");
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) csv.names.push_back(h);
  csv.cols.assign(csv.names.size(), {});
  long lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const char* p = line.c_str();
    for (size_t c = 0; c < csv.names.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p || (*end != ',' && *end != '\0'))
        throw std::runtime_error(path + ":" + std::to_string(lineno) + ": " + csv.names[c] +
                                 ": expected a number");
      csv.cols[c].push_back(v);
      p = *end == ',' ? end + 1 : end;
    }
  }
  if (csv.find("t") != 0) throw std::runtime_error(path + ":1: expected the first column t");
  if (csv.rows() < 2) throw std::runtime_error(path + ": expected at least two rows");
  return csv;
}

RunInput readRun(const std::string& dir, const std::string& name) {
  RunInput run;
  run.dir = dir;
  run.name = name;
  const std::string sp = (fs::path(dir) / "summary.json").string();
  std::ifstream in(sp);
  if (!in) throw std::runtime_error(sp + ": cannot read (not a run directory?)");
  try {
    run.summary = json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(sp + ": not valid JSON: " + e.what());
  }
  if (!run.summary.is_object() || !run.summary.contains("scenario"))
    throw std::runtime_error(sp + ": scenario: expected the scenario values of an apfc run");
  const std::string cp = (fs::path(dir) / "trajectory.csv").string();
  if (!fs::exists(cp))
    throw std::runtime_error(cp + ": missing (a run made with --no-csv has no time series)");
  run.csv = readCsv(cp);
  if (name.empty()) run.name = run.summary["scenario"].value("name", fs::path(dir).filename());
  return run;
}

namespace {

// A relative file key resolved against the folder of the scenario file the run came from, else
// looked up by name in the source tree's models/.
void resolveFile(json& values, const char* section, const char* key, const fs::path& base) {
  if (!values.contains(section) || !values[section].contains(key)) return;
  auto& v = values[section][key];
  if (!v.is_string() || v.get<std::string>().empty()) return;
  const fs::path p(v.get<std::string>());
  if (p.is_absolute()) return;
  for (const fs::path& c : {base / p, fs::path(APFC_MODELS_SOURCE_DIR) / p.filename()})
    if (fs::exists(c)) {
      v = fs::absolute(c).lexically_normal().string();
      return;
    }
}

// Only the keys of the scenario reference: summary.json also records derived values (such as
// initial.q_effective) that a scenario file may not set.
void keepScenarioKeys(json& node, const std::string& prefix) {
  for (auto it = node.begin(); it != node.end();) {
    const std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (findKey(path) != nullptr) {
      ++it;
      continue;
    }
    if (it->is_object()) {
      keepScenarioKeys(*it, path);
      if (!it->empty()) {
        ++it;
        continue;
      }
    }
    it = node.erase(it);
  }
}

}  // namespace

std::unique_ptr<Scenario> rebuildScenario(const RunInput& run, std::string& why) {
  json values = run.summary["scenario"];
  if (!values.is_object()) {
    why = "summary.json has no scenario values";
    return nullptr;
  }
  keepScenarioKeys(values, "");
  // both recorded: the scale and the initial estimate it gave; one of them may be set
  if (values.contains("controller") && values["controller"].contains("theta_hat0"))
    values["controller"].erase("theta_hat0_scale");
  fs::path base = fs::path(run.summary.value("scenario_file", std::string())).parent_path();
  resolveFile(values, "robot", "urdf", base);
  // only the robot and the constraint are wanted: the plant is taken analytic
  values["plant"] = "analytic";
  values.erase("mujoco");
  for (const char* k : {"phases", "task", "payload"}) values.erase(k);  // a contact task's (MuJoCo)
  if (values.contains("report")) values["report"].erase("compare_with");
  static int counter = 0;
  const fs::path tmp = fs::temp_directory_path() / ("apfc-report-" + std::to_string(getpid()) +
                                                    "-" + std::to_string(++counter) + ".yaml");
  {
    std::ofstream os(tmp);
    os << values.dump(1) << "\n";  // JSON is YAML
  }
  std::unique_ptr<Scenario> sc;
  try {
    sc = loadScenario(tmp.string());
  } catch (const std::exception& e) {
    why = std::string("the scenario could not be rebuilt from summary.json: ") + e.what();
  }
  std::error_code ec;
  fs::remove(tmp, ec);
  return sc;
}

json reportData(const std::vector<RunInput>& runs, const std::string& title,
                const std::string& subtitle) {
  json data;
  data["title"] = title;
  data["subtitle"] = subtitle;
  data["kind"] = runs.size() > 1 ? "compare" : "run";
  std::vector<std::unique_ptr<Scenario>> scenarios;
  std::vector<ToolSeries> tools(runs.size());
  SceneBuilder scene;
  std::string why;
  json jruns = json::array();
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunInput& r = runs[i];
    json jr{
        {"name", r.name}, {"summary", r.summary}, {"scenario_text", r.summary["scenario"].dump(2)}};
    std::string w;
    auto sc = rebuildScenario(r, w);
    if (sc) {
      jr["anim"] = animation(*sc, r.csv, r.summary.value("estimates_multipliers", true), scene);
      tools[i] = toolSeries(*sc, r.csv);
    } else {
      jr["anim"] = nullptr;
      why = w;
      std::fprintf(stderr, "apfc: report: %s: %s; the page has no animation\n", r.dir.c_str(),
                   w.c_str());
    }
    scenarios.push_back(std::move(sc));
    jruns.push_back(std::move(jr));
  }
  data["scene"] = nullptr;
  for (size_t i = 0; i < runs.size(); ++i)
    if (scenarios[i]) {
      data["scene"] = scene.finish(*scenarios[i], runs[i].summary["scenario"]);
      break;
    }
  if (!why.empty()) data["no_anim_reason"] = why;
  data["runs"] = std::move(jruns);
  data["plot"] = plotData(runs, tools);
  return data;
}

}  // namespace apfc::cli::report

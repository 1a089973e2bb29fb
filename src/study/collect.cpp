#include "apfc/study/collect.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace apfc::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json readSummary(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error(p.string() + ": cannot read");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(p.string() + ": not a summary (" + e.what() + ")");
  }
}

// A table cell: numbers to 4 significant digits, null as n/a, lists in brackets.
std::string cell(const json& v) {
  if (v.is_null()) return "n/a";
  if (v.is_number()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
    return buf;
  }
  if (v.is_array()) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + cell(v[i]);
    return s + "]";
  }
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

// Text for a Markdown table cell: pipes escaped.
std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

// "ok", or the failure and when it happened.
std::string statusText(const json& summary) {
  const std::string st = summary.value("status", "missing");
  if (st == "ok") return st;
  char buf[64];
  std::snprintf(buf, sizeof buf, " at t = %.3g s", summary["run"].value("t_end", 0.0));
  return st + buf;
}

double transientOf(const json& summary) {
  const json& r = summary["scenario"]["report"];
  return r.contains("t_transient") ? r["t_transient"].get<double>() : 0.0;
}

std::string transientNote(double t) {
  std::ostringstream os;
  os << "\"After the transient\" means t >= t0 + " << t
     << " s (report.t_transient; by default the second half of the run). Errors are 2-norms of "
        "the error vector; RMS |tau| and peak |tau_i| are over the whole run; TV(tau)/s is "
        "sum_k |tau(t_k+1) - tau(t_k)|_1 over the log rows divided by the duration.";
  return os.str();
}

// the comparison's metric columns, in table order (keys of summary.json "metrics")
const char* const kCompareKeys[] = {"rms_q_error_after_transient",
                                    "max_q_error_after_transient",
                                    "rms_lambda_minus_lambda_d_after_transient",
                                    "max_lambda_minus_lambda_d_after_transient",
                                    "rms_lambda_minus_lambda_hat_after_transient",
                                    "max_lambda_minus_lambda_hat_after_transient",
                                    "rms_tau",
                                    "max_abs_tau",
                                    "tau_total_variation_per_s"};

}  // namespace

const std::vector<std::string>& wallTimeKeys() {
  static const std::vector<std::string> keys = {"wall_time_s", "controller_time_per_call_s"};
  return keys;
}

json collectStudy(const Study& study, const std::string& dir, const std::string& base,
                  const std::vector<std::string>& sets) {
  std::vector<std::string> missing;
  for (const auto& c : study.cases)
    if (!fs::exists(fs::path(dir) / "cases" / c.id / "summary.json")) missing.push_back(c.id);
  if (!missing.empty()) {
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 8; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 8) list += ", ...";
    throw StudyError(dir + ": " + std::to_string(missing.size()) + " of " +
                     std::to_string(study.cases.size()) + " cases of study " + study.name +
                     " have no summary.json (" + list + ")");
  }
  json out;
  out["study"] = study.name;
  out["title"] = study.title;
  out["question"] = study.question;
  out["base_scenario"] = base;
  out["sets"] = sets;
  out["params"] = study.params;
  out["metrics"] = json::array();
  for (const auto& m : study.metrics)
    out["metrics"].push_back({{"key", m.key}, {"header", m.header}});
  const FigureSpec& f = study.figure;
  out["figure"] = {{"x", f.x},       {"series", f.series}, {"y", f.y},
                   {"logx", f.logx}, {"logy", f.logy},     {"categorical", f.categorical}};
  out["cases"] = json::array();
  int ok = 0;
  double t_tr = 0.0;
  for (const auto& c : study.cases) {
    const json s = readSummary(fs::path(dir) / "cases" / c.id / "summary.json");
    json row;
    row["id"] = c.id;
    row["params"] = json::object();
    for (const auto& [k, v] : c.params) row["params"][k] = v;
    row["overrides"] = c.overrides;
    row["status"] = s.value("status", "missing");
    row["status_text"] = statusText(s);
    if (s.contains("error")) row["error"] = s["error"];
    row["metrics"] = json::object();
    for (const auto& m : study.metrics) row["metrics"][m.key] = s["metrics"].value(m.key, json());
    if (row["status"] != "ok")
      for (const auto& m : study.metrics) row["metrics"][m.key] = nullptr;
    row["wall_time_s"] = s["run"].value("wall_time_s", 0.0);
    row["controller_time_per_call_s"] = s["run"].value("controller_time_per_call_s", 0.0);
    if (row["status"] == "ok") ++ok;
    t_tr = transientOf(s);
    out["cases"].push_back(row);
  }
  out["t_transient"] = t_tr;
  out["count"] = {{"cases", study.cases.size()},
                  {"ok", ok},
                  {"failed", static_cast<int>(study.cases.size()) - ok}};
  return out;
}

std::string studyMarkdown(const json& st) {
  std::ostringstream md;
  md << "# Study `" << st["study"].get<std::string>() << "`: " << st["title"].get<std::string>()
     << "\n\n"
     << st["question"].get<std::string>() << "\n\n"
     << "Base scenario: `" << st["base_scenario"].get<std::string>() << "`";
  if (!st["sets"].empty()) {
    md << ", with";
    for (const auto& s : st["sets"]) md << " `" << s.get<std::string>() << "`";
  }
  md << ". " << st["count"]["cases"] << " cases, " << st["count"]["ok"] << " ok, "
     << st["count"]["failed"] << " failed (a failed case is a result: where the method breaks).\n\n"
     << transientNote(st["t_transient"].get<double>()) << "\n\n";
  md << "| case |";
  for (const auto& p : st["params"]) md << " " << p.get<std::string>() << " |";
  md << " status |";
  for (const auto& m : st["metrics"]) md << " " << escaped(m["header"].get<std::string>()) << " |";
  md << "\n|---|";
  for (size_t i = 0; i < st["params"].size() + 1 + st["metrics"].size(); ++i) md << "---|";
  md << "\n";
  for (const auto& c : st["cases"]) {
    md << "| " << c["id"].get<std::string>() << " |";
    for (const auto& p : st["params"])
      md << " " << escaped(c["params"][p.get<std::string>()].get<std::string>()) << " |";
    md << " " << c["status_text"].get<std::string>() << " |";
    for (const auto& m : st["metrics"])
      md << " " << (c["status"] == "ok" ? cell(c["metrics"][m["key"].get<std::string>()]) : "—")
         << " |";
    md << "\n";
  }
  return md.str();
}

json collectComparison(const std::vector<std::string>& names, const std::vector<std::string>& dirs,
                       const std::string& base, const std::vector<std::string>& sets) {
  json out;
  out["base_scenario"] = base;
  out["sets"] = sets;
  out["controllers"] = json::array();
  double t_tr = 0.0;
  for (size_t i = 0; i < names.size(); ++i) {
    const json s = readSummary(fs::path(dirs[i]) / "summary.json");
    json row;
    row["name"] = names[i];
    row["dir"] = fs::path(dirs[i]).filename().string();
    row["status"] = s.value("status", "missing");
    row["status_text"] = statusText(s);
    if (s.contains("error")) row["error"] = s["error"];
    row["estimates_multipliers"] = s.value("estimates_multipliers", true);
    row["metrics"] = json::object();
    for (const char* k : kCompareKeys)
      row["metrics"][k] = row["status"] == "ok" ? s["metrics"].value(k, json()) : json();
    row["simulation_mode"] = s["scenario"]["simulation"].value("mode", "");
    row["controller_calls"] = s["run"].value("controller_calls", 0L);
    row["controller_time_per_call_s"] = s["run"].value("controller_time_per_call_s", 0.0);
    row["wall_time_s"] = s["run"].value("wall_time_s", 0.0);
    t_tr = transientOf(s);
    out["controllers"].push_back(row);
  }
  out["t_transient"] = t_tr;
  return out;
}

std::string comparisonMarkdown(const json& cmp) {
  std::ostringstream md;
  md << "# Controller comparison\n\n"
     << "Base scenario: `" << cmp["base_scenario"].get<std::string>() << "`";
  if (!cmp["sets"].empty()) {
    md << ", with";
    for (const auto& s : cmp["sets"]) md << " `" << s.get<std::string>() << "`";
  }
  md << ". Every controller runs on the same plant, disturbance, sensor and reference; each "
        "run's files are in its own folder.\n\n"
     << transientNote(cmp["t_transient"].get<double>())
     << " n/a: the controller forms no "
        "estimate of lambda.\n\n"
     << "The time per controller call is measured in the loop with steady_clock around each "
        "SampledController::update (sampled mode) or Controller::evaluate (continuous mode, "
        "several evaluations per integrator step), on a shared machine with other jobs running: "
        "read it as an order of magnitude.\n\n"
     << "| controller | status | RMS \\|q - q_d\\| [rad] | max \\|q - q_d\\| [rad] | RMS "
        "\\|lambda - lambda_d\\| [N] | max \\|lambda - lambda_d\\| [N] | RMS \\|lambda - "
        "lambda_hat\\| [N] | max \\|lambda - lambda_hat\\| [N] | RMS \\|tau\\| [N m] | peak "
        "\\|tau_i\\| [N m] | TV(tau)/s [N m/s] | time per call [us] |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : cmp["controllers"]) {
    md << "| " << c["name"].get<std::string>() << " | " << c["status_text"].get<std::string>()
       << " |";
    for (const char* k : kCompareKeys)
      md << " " << (c["status"] == "ok" ? cell(c["metrics"][k]) : "—") << " |";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", 1e6 * c["controller_time_per_call_s"].get<double>());
    md << " " << buf << " |\n";
  }
  return md.str();
}

}  // namespace apfc::study

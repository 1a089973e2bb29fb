#include "study_command.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "apfc/scenario/run.hpp"
#include "apfc/study/case_runner.hpp"
#include "apfc/study/collect.hpp"
#include "apfc/study/controller_registry.hpp"
#include "apfc/study/study.hpp"
#include "data_dir.hpp"
#include "figures.hpp"
#include "report_command.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace apfc::cli {

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitOutputFailed = 4;

int badInput(const std::string& msg) {
  std::fprintf(stderr, "apfc: %s\n", msg.c_str());
  return kExitBadInput;
}

int jobsOf(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

std::string absolute(const std::string& p) { return fs::absolute(p).lexically_normal().string(); }

// This program's own path, for the listed commands.
std::string selfPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("apfc") : p.string();
}

// Shell quoting, only where needed.
std::string shellWord(const std::string& s) {
  bool plain = !s.empty();
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) ||
          std::string("_./=+-,:@%^").find(c) != std::string::npos))
      plain = false;
  if (plain) return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Cases done / total on stderr: redrawn in place on a terminal, and a final line in any case.
class CaseProgress {
 public:
  CaseProgress(std::string what, bool quiet)
      : what_(std::move(what)), quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}
  void operator()(int done, int total) {
    if (quiet_ || !tty_) return;
    std::fprintf(stderr, "\r  %s: %d/%d cases", what_.c_str(), done, total);
  }
  void finish(int total, int failed) {
    if (quiet_) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::fprintf(stderr, "%sapfc: %s: %d cases in %.1f s (%d ok, %d failed)\n", tty_ ? "\r" : "",
                 what_.c_str(), total, s, total - failed, failed);
  }

 private:
  std::string what_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

void writeText(const fs::path& p, const std::string& text) {
  apfc::writeFileAtomically(p.string(), text);
}

// The default base scenario: ./scenarios/paper_2link.yaml from the repository root, else the
// installed one (share/apfc beside the binary), else the source tree's.
std::string defaultScenario() {
  const fs::path here = fs::path("scenarios") / "paper_2link.yaml";
  if (fs::exists(here)) return absolute(here.string());
  const std::string found = findDataFile("scenarios/paper_2link.yaml");
  return found.empty() ? here.string() : found;
}

}  // namespace

void addCompareCommand(CLI::App& app, CompareRequest& req) {
  auto* c = app.add_subcommand(
      "compare",
      "Run registered controllers on the same scenario (plant, disturbance, sensor) and write "
      "comparison.json, comparison.md, overlay figures and each run's files in --out/<name>/");
  c->add_option("scenario", req.scenario, "Base scenario file (YAML)")->required();
  c->add_option(
      "--controllers", req.controllers,
      "Comma-separated registry names (default: all of " + apfc::study::controllerNames() + ")");
  c->add_option("--out,-o", req.out, "Output directory (created if missing)")->required();
  c->add_option("--set", req.sets, "Override a scenario key for every controller, KEY=VALUE");
  c->add_option("--jobs,-j", req.jobs, "Parallel runs (default: hardware threads)")
      ->check(CLI::NonNegativeNumber);
  c->add_flag("--no-figures", req.no_figures, "No PNGs");
  c->add_flag("--report", req.report,
              "Also write report.html: every controller overlaid, the arm of a chosen one");
  c->add_flag("--quiet,-q", req.quiet, "No progress or report on the terminal");
}

int compareCommand(const CompareRequest& req) {
  using namespace apfc::study;
  std::vector<const ControllerEntry*> entries;
  try {
    entries = parseControllerList(req.controllers);
  } catch (const std::invalid_argument& e) {
    return badInput(std::string("compare: ") + e.what());
  }
  CaseRunOptions opt;
  opt.base = absolute(req.scenario);
  opt.sets = req.sets;
  opt.jobs = jobsOf(req.jobs);
  opt.write_csv = true;
  std::vector<StudyCase> cases;
  std::vector<std::string> names;
  for (const auto* e : entries) {
    cases.push_back({e->name, {{"controller", e->name}}, e->overrides});
    names.push_back(e->name);
  }
  std::vector<std::unique_ptr<Scenario>> scenarios;
  try {
    scenarios = loadCases(opt, cases);
  } catch (const ScenarioError& e) {
    return badInput(e.what());
  }

  // everything is staged and moved in when complete
  const fs::path dir(req.out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "apfc: %s: cannot create the output directory: %s\n", req.out.c_str(),
                 ec.message().c_str());
    return kExitOutputFailed;
  }
  const fs::path stage = dir / (".partial-" + std::to_string(getpid()));
  fs::remove_all(stage, ec);
  std::vector<std::string> dirs;
  for (const auto& n : names) dirs.push_back((stage / n).string());
  CaseProgress progress("compare", req.quiet);
  opt.progress = [&](int d, int t) { progress(d, t); };
  int failed = 0;
  try {
    failed = runCases(scenarios, dirs, opt);
    progress.finish(static_cast<int>(cases.size()), failed);
    const json cmp = collectComparison(names, dirs, opt.base, opt.sets);
    writeText(stage / "comparison.json", cmp.dump(2) + "\n");
    writeText(stage / "comparison.md", comparisonMarkdown(cmp));
    if (!req.no_figures) {
      const std::string err = runFigureScript("compare.py", {stage.string()});
      if (!err.empty()) throw std::runtime_error(err);
    }
    for (const auto& entry : fs::directory_iterator(stage)) {
      const fs::path target = dir / entry.path().filename();
      fs::remove_all(target, ec);
      fs::rename(entry.path(), target);
    }
    fs::remove_all(stage, ec);
    if (req.report) {
      const std::string err = writeReport(dir.string(), (dir / "report.html").string());
      if (!err.empty()) throw std::runtime_error(err);
    }
    if (!req.quiet) std::cout << comparisonMarkdown(cmp);
  } catch (const std::exception& e) {
    fs::remove_all(stage, ec);
    std::fprintf(stderr, "apfc: compare: %s\n", e.what());
    return kExitOutputFailed;
  }
  return 0;
}

void addStudyCommand(CLI::App& app, StudyRequest& req) {
  auto* s = app.add_subcommand(
      "study", "Run a parameter study (" + apfc::study::studyNameList() +
                   ") on a base scenario: DIR/cases/<id>/summary.json, then DIR/study.json, "
                   "study.md and study.png");
  s->add_option("name", req.name, "Study: " + apfc::study::studyNameList())->required();
  s->add_option("--out,-o", req.out, "Output directory (created if missing)")->required();
  s->add_option("--scenario", req.scenario,
                "Base scenario file (default: scenarios/paper_2link.yaml of the repository)");
  s->add_option("--controllers", req.controllers,
                "Comma-separated registry names, replacing the study's default set");
  s->add_option("--set", req.sets, "Override a scenario key in every case, KEY=VALUE");
  s->add_option("--jobs,-j", req.jobs, "Threads (default: hardware threads)")
      ->check(CLI::NonNegativeNumber);
  s->add_flag("--list", req.list,
              "Print one self-contained `apfc run` command per case (for GNU parallel or a "
              "Slurm array) instead of running");
  s->add_option("--shard", req.shard,
                "K/N: only the cases i (0-based) with i % N == K - 1 (run or list)");
  s->add_flag("--collect", req.collect,
              "Build study.json/md/png from the case directories in --out (fails if any is "
              "missing)");
  s->add_flag("--csv", req.csv, "Also write each case's trajectory.csv");
  s->add_flag("--no-figures", req.no_figures, "No study.png");
  s->add_flag("--quiet,-q", req.quiet, "No progress on the terminal");
}

int studyCommand(const StudyRequest& req) {
  using namespace apfc::study;
  Study study;
  Shard shard;
  std::vector<std::string> controllers;
  try {
    if (!req.controllers.empty())
      for (const auto* e : parseControllerList(req.controllers)) controllers.push_back(e->name);
    study = makeStudy(req.name, controllers);
    if (!req.shard.empty()) shard = parseShard(req.shard);
  } catch (const std::invalid_argument& e) {
    return badInput(std::string("study: ") + e.what());
  }
  if (req.list && req.collect) return badInput("study: --list and --collect exclude each other");
  CaseRunOptions opt;
  opt.base = req.scenario.empty() ? defaultScenario() : absolute(req.scenario);
  if (!fs::exists(opt.base)) return badInput("study: " + opt.base + ": no such scenario file");
  opt.sets = req.sets;
  opt.jobs = jobsOf(req.jobs);
  opt.write_csv = req.csv;
  const fs::path dir = fs::absolute(req.out).lexically_normal();
  auto caseDir = [&](const StudyCase& c) { return (dir / "cases" / c.id).string(); };

  // the options the case directories are made with, so --collect sees the same study
  const json manifest = {{"study", study.name},
                         {"base_scenario", opt.base},
                         {"sets", opt.sets},
                         {"controllers", controllers}};
  const fs::path manifest_path = dir / "study-manifest.json";

  // a directory made with other options: refused by --collect and by shards (their cases would
  // mix), replaced by a full run
  bool other_study = false;
  if (fs::exists(manifest_path)) {
    std::ifstream in(manifest_path);
    json m;
    try {
      m = json::parse(in);
    } catch (const json::exception&) {
      return badInput("study: " + manifest_path.string() + ": unreadable");
    }
    other_study = m != manifest;
    if (other_study && (req.collect || req.list || shard.n > 1))
      return badInput("study: " + dir.string() + " holds study " + m.dump() +
                      "; use the same name, --scenario, --set and --controllers, or another --out");
  }

  if (req.collect) {
    try {
      const json st = collectStudy(study, dir.string(), opt.base, opt.sets);
      writeText(dir / "study.json", st.dump(2) + "\n");
      writeText(dir / "study.md", studyMarkdown(st));
      if (!req.no_figures) {
        const std::string err = runFigureScript("study.py", {(dir / "study.json").string()});
        if (!err.empty()) throw std::runtime_error(err);
      }
      if (!req.quiet)
        std::fprintf(stderr, "apfc: study %s: %d cases collected into %s\n", study.name.c_str(),
                     static_cast<int>(study.cases.size()), (dir / "study.md").c_str());
    } catch (const StudyError& e) {
      return badInput(std::string("study: ") + e.what());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "apfc: study: %s\n", e.what());
      return kExitOutputFailed;
    }
    return 0;
  }

  // this process's cases (the shard), every one loaded before anything runs
  std::vector<StudyCase> mine;
  for (size_t i = 0; i < study.cases.size(); ++i)
    if (shard.contains(i)) mine.push_back(study.cases[i]);
  std::vector<std::unique_ptr<Scenario>> scenarios;
  try {
    scenarios = loadCases(opt, mine);
  } catch (const ScenarioError& e) {
    return badInput(std::string("study ") + study.name + ": " + e.what());
  }
  std::error_code ec;
  if (other_study) fs::remove_all(dir / "cases", ec);
  fs::create_directories(dir / "cases", ec);
  if (ec) {
    std::fprintf(stderr, "apfc: %s: cannot create the output directory: %s\n", dir.c_str(),
                 ec.message().c_str());
    return kExitOutputFailed;
  }
  try {
    writeText(manifest_path, manifest.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apfc: study: %s\n", e.what());
    return kExitOutputFailed;
  }

  if (req.list) {
    const std::string self = shellWord(selfPath());
    for (const auto& c : mine) {
      std::string cmd = self + " run " + shellWord(opt.base);
      for (const auto& o : caseOverrides(opt, c)) cmd += " --set " + shellWord(o);
      cmd += " --out " + shellWord(caseDir(c)) + " --quiet --keep-failed";
      cmd += req.csv ? " --no-figures" : " --no-csv";
      std::cout << cmd << "\n";
    }
    return 0;
  }

  std::vector<std::string> dirs;
  for (const auto& c : mine) dirs.push_back(caseDir(c));
  CaseProgress progress("study " + study.name, req.quiet);
  opt.progress = [&](int d, int t) { progress(d, t); };
  try {
    const int failed = runCases(scenarios, dirs, opt);
    progress.finish(static_cast<int>(mine.size()), failed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\napfc: study: %s\n", e.what());
    return kExitOutputFailed;
  }
  if (shard.n > 1) {
    if (!req.quiet)
      std::fprintf(stderr,
                   "apfc: shard %d/%d done; when every shard is, run `apfc study %s --collect "
                   "--out %s` (with the same --scenario, --set, --controllers)\n",
                   shard.k, shard.n, study.name.c_str(), dir.c_str());
    return 0;
  }
  StudyRequest collect = req;
  collect.collect = true;
  collect.quiet = true;
  return studyCommand(collect);
}

}  // namespace apfc::cli

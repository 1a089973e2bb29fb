// apfc: adaptive position/force control of constrained manipulators without a force sensor.
//
//   apfc run SCENARIO.yaml --out DIR     simulate a scenario; write the CSV, summary and figures
//   apfc compare SCENARIO.yaml --out DIR  every registered controller on one scenario, side by side
//   apfc study NAME --out DIR             a parameter sweep (kf, taylor, mismatch, ...)
//   apfc report RUN_DIR [--out FILE]      one self-contained HTML page: plots and the arm animated
//   apfc keys                             print the scenario file reference (Markdown)
//   apfc model --urdf FILE --q ...        dynamics of a URDF chain at one state, as JSON
//
// Exit status: 0 success, 2 bad input, 3 numerical failure during the run, 4 output failure.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "apfc/scenario/arm_geometry.hpp"
#include "apfc/scenario/keys.hpp"
#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"
#include "figures.hpp"
#include "model_command.hpp"
#include "report_command.hpp"
#include "study_command.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitRunFailed = 3;
constexpr int kExitOutputFailed = 4;

const char* kResultFiles[] = {"trajectory.csv",   "summary.json",
                              "fig3.png",         "fig4.png",
                              "fig5.png",         "fig6.png",
                              "fig7.png",         "fig8.png",
                              "fig_compare.png",  "fig_mujoco_force.png",
                              "report.html",      "tool_path.csv",
                              "fig_tool_path.png"};

// Progress on stderr once a run has taken more than a second.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}
  void operator()(double f) {
    if (quiet_) return;
    const double el = elapsed();
    if (el < 1.0) return;
    const int pct = static_cast<int>(100.0 * f);
    if (tty_) {
      const int bars = pct / 4;
      std::fprintf(stderr, "\r  [%-25s] %3d%%  %.1f s", std::string(bars, '#').c_str(), pct, el);
      shown_ = true;
    } else if (pct >= next_) {
      std::fprintf(stderr, "  %d%% (%.1f s)\n", pct, el);
      next_ = pct / 25 * 25 + 25;
    }
  }
  void done() {
    if (shown_)
      std::fprintf(stderr, "\r  [%-25s] 100%%  %.1f s\n", std::string(25, '#').c_str(), elapsed());
  }

 private:
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  bool quiet_, tty_, shown_ = false;
  int next_ = 0;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

void removeStaleResults(const fs::path& dir) {
  std::error_code ec;
  for (const char* f : kResultFiles) fs::remove(dir / f, ec);
  fs::remove_all(dir / "compare", ec);
}

struct RunRequest {
  std::string file, out;
  std::vector<std::string> sets;
  bool no_figures = false, no_csv = false, keep_failed = false, quiet = false, report = false;
};

int runCommand(const RunRequest& req) {
  const std::string& file = req.file;
  const std::string& out = req.out;
  const bool figures = !req.no_figures && !req.no_csv, quiet = req.quiet;
  std::unique_ptr<apfc::Scenario> sc;
  try {
    sc = apfc::loadScenario(file, req.sets);
  } catch (const apfc::ScenarioError& e) {
    std::fprintf(stderr, "apfc: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apfc: %s: %s\n", file.c_str(), e.what());
    return kExitBadInput;
  }
  for (const auto& w : sc->warnings) std::fprintf(stderr, "apfc: warning: %s\n", w.c_str());

  const fs::path dir(out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "apfc: %s: cannot create the output directory: %s\n", out.c_str(),
                 ec.message().c_str());
    return kExitOutputFailed;
  }
  // results are staged and moved in only when complete
  const fs::path stage = dir / (".partial-" + std::to_string(getpid()));
  fs::remove_all(stage, ec);
  fs::create_directories(stage);
  auto abandon = [&](int code) {
    fs::remove_all(stage, ec);
    removeStaleResults(dir);
    return code;
  };

  if (!quiet) std::fprintf(stderr, "apfc: running %s (%s)\n", sc->name.c_str(), file.c_str());
  Progress progress(quiet);
  apfc::RunOutput run = apfc::runScenario(*sc, [&](double f) { progress(f); });
  progress.done();
  if (!run.result.ok()) {
    if (req.keep_failed) {
      // the failure is the result: its summary (status, error) is written, nothing else
      std::fprintf(stderr, "apfc: %s: run failed: %s; summary.json written\n", file.c_str(),
                   run.result.message.c_str());
      try {
        fs::remove_all(stage, ec);
        removeStaleResults(dir);
        apfc::writeFileAtomically((dir / "summary.json").string(), run.summary.dump(2) + "\n");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "apfc: %s\n", e.what());
        return kExitOutputFailed;
      }
      return kExitRunFailed;
    }
    std::fprintf(stderr, "apfc: %s: run failed: %s; no results written\n", file.c_str(),
                 run.result.message.c_str());
    return abandon(kExitRunFailed);
  }
  try {
    if (!req.no_csv) apfc::writeCsv(run.result.log, (stage / "trajectory.csv").string());
    if (!req.no_csv)
      apfc::writeToolPathCsv(*sc, run.result.log, (stage / "tool_path.csv").string());
    apfc::writeFileAtomically((stage / "summary.json").string(), run.summary.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apfc: %s\n", e.what());
    return abandon(kExitOutputFailed);
  }
  if (!sc->compare_with.empty()) {
    // the comparison run, written to compare/ beside this run's files
    std::unique_ptr<apfc::Scenario> other;
    try {
      other = apfc::loadScenario(sc->compare_with);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "apfc: report.compare_with: %s\n", e.what());
      return abandon(kExitBadInput);
    }
    if (!quiet) std::fprintf(stderr, "apfc: running %s for comparison\n", other->name.c_str());
    apfc::RunOutput o = apfc::runScenario(*other);
    if (!o.result.ok()) {
      std::fprintf(stderr, "apfc: %s: comparison run failed: %s\n", sc->compare_with.c_str(),
                   o.result.message.c_str());
      return abandon(kExitRunFailed);
    }
    fs::create_directories(stage / "compare");
    apfc::writeCsv(o.result.log, (stage / "compare" / "trajectory.csv").string());
    apfc::writeFileAtomically((stage / "compare" / "summary.json").string(),
                              o.summary.dump(2) + "\n");
  }
  if (figures) {
    const std::string err = apfc::cli::drawFigures(stage.string(), stage.string());
    if (!err.empty()) {
      std::fprintf(stderr, "apfc: %s\n", err.c_str());
      return abandon(kExitOutputFailed);
    }
  }
  removeStaleResults(dir);
  for (const auto& entry : fs::directory_iterator(stage)) {
    const fs::path target = dir / entry.path().filename();
    if (fs::is_directory(target)) fs::remove_all(target, ec);
    fs::rename(entry.path(), target);
  }
  fs::remove_all(stage, ec);
  if (req.report) {
    const std::string err = apfc::cli::writeReport(out, (dir / "report.html").string());
    if (!err.empty()) {
      std::fprintf(stderr, "apfc: %s\n", err.c_str());
      return kExitOutputFailed;
    }
  }

  if (quiet) return 0;
  const auto& m = run.metrics;
  std::printf("%s: %ld steps, %.2f s wall (%.0fx real time)\n", sc->name.c_str(), run.result.steps,
              run.result.wall_time, sc->sim.duration / run.result.wall_time);
  std::printf("  max|q - q_d| last quarter     %.3e rad\n", m.max_pos_err_last_quarter);
  std::printf("  max|lambda - lambda_d| 2nd half %.4f N (mean lambda %.4f N)\n",
              m.max_force_err_second_half, m.mean_lambda_second_half);
  std::printf("  max|lambda - lambda_hat| 2nd half %.4f N\n", m.max_est_err_second_half);
  std::printf("  final theta_hat               [");
  for (size_t i = 0; i < m.final_theta_hat.size(); ++i)
    std::printf("%s%.4f", i ? ", " : "", m.final_theta_hat[i]);
  std::printf("]\n  results in %s\n", out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "apfc: adaptive position/force control of constrained robot manipulators without a force "
      "sensor.\nExit status: 0 success, 2 bad input, 3 numerical failure during a run, 4 output "
      "failure."};
  app.require_subcommand(1);

  auto* run = app.add_subcommand("run",
                                 "Simulate a scenario and write trajectory.csv, "
                                 "summary.json and fig3.png..fig8.png into --out");
  RunRequest rreq;
  run->add_option("scenario", rreq.file, "Scenario file (YAML; see `apfc keys`)")->required();
  run->add_option("--out,-o", rreq.out, "Output directory (created if missing)")->required();
  run->add_option("--set", rreq.sets,
                  "Override a scenario key, KEY=VALUE with VALUE in YAML (repeatable), e.g. "
                  "--set controller.K_f=2");
  run->add_flag("--no-figures", rreq.no_figures, "Write the CSV and summary only");
  run->add_flag("--no-csv", rreq.no_csv, "Write summary.json only (no CSV, no figures)");
  run->add_flag("--keep-failed", rreq.keep_failed,
                "A numerically failed run still writes summary.json (its status and error); the "
                "exit status stays 3 (how study cases record where a method breaks)");
  run->add_flag("--quiet,-q", rreq.quiet, "No progress or report on the terminal");
  run->add_flag("--report", rreq.report,
                "Also write report.html (as `apfc report`: plots and the arm animated)")
      ->excludes("--no-csv");

  apfc::cli::CompareRequest creq;
  apfc::cli::addCompareCommand(app, creq);
  apfc::cli::StudyRequest sreq;
  apfc::cli::addStudyCommand(app, sreq);

  apfc::cli::ReportRequest repreq;
  apfc::cli::addReportCommand(app, repreq);

  auto* keys = app.add_subcommand("keys", "Print the scenario file reference (Markdown)");

  auto* model = app.add_subcommand(
      "model",
      "Print a URDF chain's M, C, C qd, G, RNEA torque, tip Jacobian and regressor at "
      "one state as JSON (to check a URDF against another tool)");
  apfc::cli::ModelRequest mreq;
  model->add_option("--urdf", mreq.urdf, "URDF file")->required();
  model->add_option("--base", mreq.base, "Base link (default: the URDF's root link)");
  model->add_option("--tip", mreq.tip, "Tip link (default: the single leaf)");
  model->add_option("--gravity", mreq.gravity, "Gravity gx,gy,gz in the base frame [m/s^2]")
      ->delimiter(',')
      ->expected(3);
  model->add_option("--q", mreq.q, "Joint positions q1,...,qn [rad or m]")
      ->delimiter(',')
      ->required();
  model->add_option("--qd", mreq.qd, "Joint velocities (default 0)")->delimiter(',');
  model->add_option("--qdd", mreq.qdd, "Joint accelerations: adds tau_rnea")->delimiter(',');

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  if (*run) return runCommand(rreq);
  if (app.got_subcommand("compare")) return apfc::cli::compareCommand(creq);
  if (app.got_subcommand("study")) return apfc::cli::studyCommand(sreq);
  if (*model) return apfc::cli::modelCommand(mreq);
  if (app.got_subcommand("report")) return apfc::cli::reportCommand(repreq);
  if (*keys) {
    std::cout << apfc::scenarioReferenceMarkdown();
    return 0;
  }
  return 0;
}

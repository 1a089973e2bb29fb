#include "run_command.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "apfc/scenario/arm_geometry.hpp"
#include "apfc/scenario/csv_sink.hpp"
#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"
#include "figures.hpp"
#include "progress.hpp"
#include "report_command.hpp"
#include "result_dir.hpp"

namespace apfc::cli {

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitRunFailed = 3;
constexpr int kExitOutputFailed = 4;

// --no-csv: the rows are neither kept nor written.
class DiscardSink : public LogSink {
 public:
  void begin(const std::vector<std::string>&) override {}
  void row(const double*) override {}
};

int outputFailed(const std::string& what) {
  std::fprintf(stderr, "apfc: %s\n", what.c_str());
  return kExitOutputFailed;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void report(const Scenario& sc, const RunOutput& run, const std::string& out, double figures_s) {
  const auto& m = run.metrics;
  std::printf("%s: %ld steps, simulation %.2f s wall (%.0fx real time)", sc.name.c_str(),
              run.result.steps, run.result.wall_time, sc.sim.duration / run.result.wall_time);
  if (figures_s >= 0.0) std::printf(", figures %.2f s", figures_s);
  std::printf("\n");
  const auto phases = run.summary.find("phases");
  if (phases != run.summary.end() && phases->is_array() && !phases->empty()) {
    // a contact task: the whole-run windows straddle free space and contact, the phases do not
    for (const auto& ph : *phases) {
      std::printf("  phase %-15s %7.3f .. %7.3f s", ph.value("name", "?").c_str(),
                  ph.value("start", 0.0), ph.value("end", 0.0));
      const auto e = ph.find("max_abs_lambda_minus_lambda_d");
      if (e != ph.end() && e->is_number())
        std::printf("  max|lambda - lambda_d| %.4f N", e->get<double>());
      std::printf("\n");
    }
    const auto ev = run.summary.find("events");
    if (ev != run.summary.end() && ev->is_object())
      for (const char* k : {"contact_detected_at", "release_detected_at", "false_detections"}) {
        const auto v = ev->find(k);
        if (v != ev->end() && v->is_number()) std::printf("  %-22s %g\n", k, v->get<double>());
      }
  } else {
    std::printf("  max|q - q_d| last quarter     %.3e rad\n", m.max_pos_err_last_quarter);
    std::printf("  max|lambda - lambda_d| 2nd half %.4f N (mean lambda %.4f N)\n",
                m.max_force_err_second_half, m.mean_lambda_second_half);
    std::printf("  max|lambda - lambda_hat| 2nd half %.4f N\n", m.max_est_err_second_half);
  }
  std::printf("  final theta_hat               [");
  for (size_t i = 0; i < m.final_theta_hat.size(); ++i)
    std::printf("%s%.4f", i ? ", " : "", m.final_theta_hat[i]);
  std::printf("]\n  results in %s\n", out.c_str());
}

}  // namespace

CLI::App* addRunCommand(CLI::App& app, RunRequest& req) {
  auto* run = app.add_subcommand("run",
                                 "Simulate a scenario and write trajectory.csv, "
                                 "summary.json and fig3.png..fig8.png into --out");
  run->add_option("scenario", req.file, "Scenario file (YAML; see `apfc keys`)")->required();
  run->add_option("--out,-o", req.out, "Output directory (created if missing)")->required();
  run->add_option("--set", req.sets,
                  "Override a scenario key, KEY=VALUE with VALUE in YAML (repeatable), e.g. "
                  "--set controller.K_f=2");
  run->add_flag("--no-figures", req.no_figures, "Write the CSV and summary only");
  run->add_flag("--no-csv", req.no_csv, "Write summary.json only (no CSV, no figures)");
  run->add_flag("--keep-failed", req.keep_failed,
                "A numerically failed run still writes summary.json (its status and error); the "
                "exit status stays 3 (how study cases record where a method breaks)");
  run->add_flag("--quiet,-q", req.quiet, "No progress or report on the terminal");
  run->add_flag("--report", req.report,
                "Also write report.html (as `apfc report`: plots and the arm animated)")
      ->excludes("--no-csv");
  return run;
}

int runCommand(const RunRequest& req) {
  const std::string& file = req.file;
  const bool figures = !req.no_figures && !req.no_csv, quiet = req.quiet;
  std::unique_ptr<Scenario> sc;
  try {
    sc = loadScenario(file, req.sets);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "apfc: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "apfc: %s: %s\n", file.c_str(), e.what());
    return kExitBadInput;
  }
  for (const auto& w : sc->warnings) std::fprintf(stderr, "apfc: warning: %s\n", w.c_str());

  // results are staged in --out and moved in only when complete
  ResultDir out(req.out);
  if (!out.error().empty()) return outputFailed(out.error());
  std::unique_ptr<CsvSink> csv;
  std::unique_ptr<CartesianSink> tool_path;  // tool_path.csv beside the CSV (task-space view)
  DiscardSink discard;
  try {
    if (!req.no_csv) {
      csv = std::make_unique<CsvSink>(out.stage("trajectory.csv"));
      if (sc->tool_point)
        tool_path = std::make_unique<CartesianSink>(*sc, sc->sim.t0, out.stage("tool_path.csv"));
    }
  } catch (const std::exception& e) {
    return outputFailed(e.what());
  }
  TeeSink rows(csv.get(), tool_path.get());

  if (!quiet) std::fprintf(stderr, "apfc: running %s (%s)\n", sc->name.c_str(), file.c_str());
  Progress progress(quiet, sc->sim.duration);
  RunOutput run;
  try {
    run = runScenario(
        *sc, [&](double f) { progress(f); }, csv ? static_cast<LogSink*>(&rows) : &discard);
  } catch (const std::exception& e) {
    // a part the loader let through refused to start: nothing is written
    progress.done();
    std::fprintf(stderr, "apfc: %s: run failed: %s; no results written, %s left as it was\n",
                 file.c_str(), e.what(), req.out.c_str());
    return kExitRunFailed;
  }
  progress.done();
  if (!run.result.ok()) {
    csv.reset();  // the partial CSV is dropped
    tool_path.reset();
    if (!req.keep_failed) {
      std::fprintf(stderr, "apfc: %s: run failed: %s; no results written, %s left as it was\n",
                   file.c_str(), run.result.message.c_str(), req.out.c_str());
      return kExitRunFailed;
    }
    // the failure is the result: its summary (status, error) is written, nothing else
    try {
      writeFileAtomically(out.stage("summary.json"), run.summary.dump(2) + "\n");
    } catch (const std::exception& e) {
      return outputFailed(e.what());
    }
    const std::string err = out.commit();
    if (!err.empty()) return outputFailed(err);
    std::fprintf(stderr, "apfc: %s: run failed: %s; summary.json written\n", file.c_str(),
                 run.result.message.c_str());
    return kExitRunFailed;
  }
  try {
    if (csv) csv->finish();
    if (tool_path) tool_path->finish();
    writeFileAtomically(out.stage("summary.json"), run.summary.dump(2) + "\n");
  } catch (const std::exception& e) {
    return outputFailed(e.what());
  }
  if (!sc->compare_with.empty()) {
    // the comparison run, written to compare/ beside this run's files
    std::unique_ptr<Scenario> other;
    try {
      other = loadScenario(sc->compare_with);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "apfc: report.compare_with: %s\n", e.what());
      return kExitBadInput;
    }
    if (!quiet) std::fprintf(stderr, "apfc: running %s for comparison\n", other->name.c_str());
    std::error_code ec;
    std::filesystem::create_directory(out.stage("compare"), ec);
    if (ec) return outputFailed(out.stage("compare") + ": " + ec.message());
    try {
      CsvSink ocsv(out.stage("compare/trajectory.csv"));
      RunOutput o = runScenario(*other, {}, &ocsv);
      if (!o.result.ok()) {
        std::fprintf(stderr, "apfc: %s: comparison run failed: %s; no results written\n",
                     sc->compare_with.c_str(), o.result.message.c_str());
        return kExitRunFailed;
      }
      ocsv.finish();
      writeFileAtomically(out.stage("compare/summary.json"), o.summary.dump(2) + "\n");
    } catch (const std::exception& e) {
      return outputFailed(e.what());
    }
  }
  double figures_s = -1.0;
  std::string figure_error;
  if (figures) {
    const auto f0 = std::chrono::steady_clock::now();
    figure_error = drawFigures(out.stage(), out.stage());
    figures_s = secondsSince(f0);
    if (!figure_error.empty()) {
      // no half set of figures beside the new CSV
      std::error_code ec;
      for (const auto& name : resultFileNames())
        if (name.size() > 4 && name.compare(name.size() - 4, 4, ".png") == 0)
          std::filesystem::remove(out.stage(name), ec);
    }
  }
  const std::string err = out.commit();
  if (!err.empty()) return outputFailed(err);
  if (req.report) {
    const std::string rerr =
        writeReport(req.out, (std::filesystem::path(req.out) / "report.html").string());
    if (!rerr.empty()) return outputFailed(rerr);
  }
  if (!figure_error.empty()) {
    std::fprintf(stderr,
                 "apfc: %s; the simulation succeeded: trajectory.csv and summary.json are in %s, "
                 "without figures (exit status 4)\n",
                 figure_error.c_str(), req.out.c_str());
    return kExitOutputFailed;
  }
  if (!quiet) report(*sc, run, req.out, figures_s);
  return 0;
}

}  // namespace apfc::cli

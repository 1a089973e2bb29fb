// apfc: adaptive position/force control of constrained manipulators without a force sensor.
//
//   apfc run SCENARIO.yaml --out DIR     simulate a scenario; write the CSV, summary and figures
//   apfc compare SCENARIO.yaml --out DIR  every registered controller on one scenario, side by side
//   apfc study NAME --out DIR             a parameter sweep (kf, taylor, mismatch, ...)
//   apfc report RUN_DIR [--out FILE]      one self-contained HTML page: plots and the arm animated
//   apfc tune SCENARIO.yaml               gains designed from the model, as YAML to paste
//   apfc keys                             print the scenario file reference (Markdown)
//   apfc model --urdf FILE --q ...        dynamics of a URDF chain at one state, as JSON
//   apfc --version
//
// Exit status: 0 success, 2 bad input, 3 numerical failure during the run, 4 output failure.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>

#include "apfc/scenario/keys.hpp"
#include "apfc/scenario/scenario.hpp"
#include "model_command.hpp"
#include "report_command.hpp"
#include "run_command.hpp"
#include "study_command.hpp"
#include "tune_command.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{
      "apfc: adaptive position/force control of constrained robot manipulators without a force "
      "sensor.\nExit status: 0 success, 2 bad input, 3 numerical failure during a run, 4 output "
      "failure."};
  app.set_version_flag("--version", std::string("apfc ") + APFC_VERSION);
  app.require_subcommand(1);

  apfc::cli::RunRequest rreq;
  auto* run = apfc::cli::addRunCommand(app, rreq);

  apfc::cli::CompareRequest creq;
  apfc::cli::addCompareCommand(app, creq);
  apfc::cli::StudyRequest sreq;
  apfc::cli::addStudyCommand(app, sreq);

  apfc::cli::ReportRequest repreq;
  apfc::cli::addReportCommand(app, repreq);

  std::string tune_file;
  std::vector<std::string> tune_sets;
  auto* tune = app.add_subcommand(
      "tune", "Print the gains designed from the model (docs/tuning.md) as YAML to paste");
  tune->add_option("scenario", tune_file, "Scenario file (YAML)")->required();
  tune->add_option("--set", tune_sets, "Override a scenario key, KEY=VALUE (repeatable)");

  auto* keys = app.add_subcommand("keys", "Print the scenario file reference (Markdown)");

  apfc::cli::ModelRequest mreq;
  auto* model = apfc::cli::addModelCommand(app, mreq);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (*run) return apfc::cli::runCommand(rreq);
  if (app.got_subcommand("compare")) return apfc::cli::compareCommand(creq);
  if (app.got_subcommand("study")) return apfc::cli::studyCommand(sreq);
  if (*model) return apfc::cli::modelCommand(mreq);
  if (app.got_subcommand("report")) return apfc::cli::reportCommand(repreq);
  if (*tune) {
    try {
      return apfc::cli::tuneCommand(*apfc::loadScenario(tune_file, tune_sets), std::cout);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "apfc: %s\n", e.what());
      return 2;
    }
  }
  if (*keys) {
    std::cout << apfc::scenarioReferenceMarkdown();
    return 0;
  }
  return 0;
}

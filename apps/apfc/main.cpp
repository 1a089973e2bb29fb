// apfc: adaptive position/force control of constrained manipulators without a force sensor.
//
//   apfc run SCENARIO.yaml --out DIR     simulate a scenario; write the CSV, summary and figures
//   apfc compare SCENARIO.yaml --out DIR  every registered controller on one scenario, side by side
//   apfc study NAME --out DIR             a parameter sweep (kf, taylor, mismatch, ...)
//   apfc keys                             print the scenario file reference (Markdown)
//   apfc model --urdf FILE --q ...        dynamics of a URDF chain at one state, as JSON
//   apfc --version
//
// Exit status: 0 success, 2 bad input, 3 numerical failure during the run, 4 output failure.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

#include "apfc/scenario/keys.hpp"
#include "model_command.hpp"
#include "run_command.hpp"
#include "study_command.hpp"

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
  if (*keys) {
    std::cout << apfc::scenarioReferenceMarkdown();
    return 0;
  }
  return 0;
}

// `apfc report RUN_DIR [--out FILE.html]`: one self-contained HTML page of a run (or of an
// `apfc compare` directory): interactive plots, the summary, and the arm animated on its
// constraint. Also written by `apfc run --report` and `apfc compare --report`.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace apfc::cli {

struct ReportRequest {
  std::string dir, out;  // out: default DIR/report.html
  bool quiet = false;
};

void addReportCommand(CLI::App& app, ReportRequest& req);
// Exit status: 0 written, 2 not a run directory (or a malformed one), 4 output failure.
int reportCommand(const ReportRequest& req);

// Writes the page of the run or compare directory dir to out (written through a temporary file).
// Returns "" or the error. *bad_input tells an unreadable run directory from an output failure.
std::string writeReport(const std::string& dir, const std::string& out, bool* bad_input = nullptr);

}  // namespace apfc::cli

#include "apfc/scenario/run_files.hpp"

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "apfc/scenario/arm_geometry.hpp"

namespace apfc {

namespace {

void writeOne(const RunOutput& run, const std::filesystem::path& dir, bool csv) {
  if (csv) writeCsv(run.result.log, (dir / "trajectory.csv").string());
  writeFileAtomically((dir / "summary.json").string(), run.summary.dump(2) + "\n");
}

}  // namespace

void writeRunFiles(const Scenario* sc, const RunOutput& run, const RunOutput* compare,
                   const std::string& dir, bool csv) {
  const std::filesystem::path d(dir);
  writeOne(run, d, csv);
  if (csv && sc != nullptr && sc->tool_point && run.result.log.numRows() > 0) {
    // the tool path as `apfc run` streams it, fed from the kept rows
    const std::string tmp = (d / ".tool_path.csv.tmp").string();
    CartesianSink tool_path(*sc, sc->sim.t0, tmp);
    const TrajectoryLog& log = run.result.log;
    tool_path.begin(log.columns());
    std::vector<double> row(static_cast<size_t>(log.numColumns()));
    for (long k = 0; k < log.numRows(); ++k) {
      for (int c = 0; c < log.numColumns(); ++c) row[static_cast<size_t>(c)] = log.at(k, c);
      tool_path.row(row.data());
    }
    tool_path.finish();
    moveIntoPlace(tmp, (d / "tool_path.csv").string());
  }
  if (compare == nullptr) return;
  std::error_code ec;
  std::filesystem::create_directories(d / "compare", ec);
  if (ec) throw std::runtime_error((d / "compare").string() + ": cannot create: " + ec.message());
  writeOne(*compare, d / "compare", true);
}

}  // namespace apfc

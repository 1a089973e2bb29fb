#include "apfc/scenario/run_files.hpp"

#include <filesystem>
#include <stdexcept>

namespace apfc {

namespace {

void writeOne(const RunOutput& run, const std::filesystem::path& dir, bool csv) {
  if (csv) writeCsv(run.result.log, (dir / "trajectory.csv").string());
  writeFileAtomically((dir / "summary.json").string(), run.summary.dump(2) + "\n");
}

}  // namespace

void writeRunFiles(const RunOutput& run, const RunOutput* compare, const std::string& dir,
                   bool csv) {
  const std::filesystem::path d(dir);
  writeOne(run, d, csv);
  if (compare == nullptr) return;
  std::error_code ec;
  std::filesystem::create_directories(d / "compare", ec);
  if (ec) throw std::runtime_error((d / "compare").string() + ": cannot create: " + ec.message());
  writeOne(*compare, d / "compare", true);
}

}  // namespace apfc

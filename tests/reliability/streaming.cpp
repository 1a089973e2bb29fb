// `apfc run` streams its CSV (CsvSink) instead of keeping the log: the streamed file equals the
// CSV of the kept log, the metrics are the same, and the streamed run keeps no rows in memory.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "apfc/scenario/csv_sink.hpp"
#include "apfc/scenario/run.hpp"
#include "apfc/scenario/scenario.hpp"
#include "test_support.hpp"

using namespace apfc;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Streaming : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(Streaming, StreamedCsvAndMetricsEqualTheKeptLogs) {
  const std::vector<std::string> sets{"simulation.duration=2.0"};
  auto sc = loadScenario(test::sourcePath(GetParam()), sets);
  const fs::path dir = fs::temp_directory_path() / ("apfc-stream-" + std::to_string(getpid()));
  fs::create_directories(dir);
  RunOutput kept = runScenario(*sc);
  ASSERT_TRUE(kept.result.ok()) << kept.result.message;
  writeCsv(kept.result.log, (dir / "kept.csv").string());

  CsvSink csv((dir / "streamed.csv").string());
  RunOutput streamed = runScenario(*sc, {}, &csv);
  ASSERT_TRUE(streamed.result.ok()) << streamed.result.message;
  csv.finish();
  EXPECT_EQ(streamed.result.log.numKeptRows(), 0);
  EXPECT_EQ(streamed.result.log.numRows(), kept.result.log.numRows());
  EXPECT_GT(kept.result.log.numRows(), 100);
  EXPECT_EQ(slurp(dir / "streamed.csv"), slurp(dir / "kept.csv"));
  EXPECT_FALSE(fs::exists(dir / "streamed.csv.tmp"));
  // the metrics accumulated on the fly: bit for bit those of the kept log
  const RunMetrics m = computeMetrics(kept.result.log, sc->model->nq(), sc->constraint->dim(),
                                      sc->model->numParameters(), sc->t_transient);
  EXPECT_EQ(metricsJson(streamed.metrics).dump(), metricsJson(m).dump());
  EXPECT_EQ(metricsJson(kept.metrics).dump(), metricsJson(m).dump());
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, Streaming,
                         ::testing::Values("scenarios/paper_2link.yaml",
                                           "scenarios/paper_2link_sensorless.yaml",
                                           "scenarios/planar3_table.yaml"));

TEST(CsvSink, DroppedWithoutFinishLeavesNoFile) {
  const fs::path p = fs::temp_directory_path() / ("apfc-drop-" + std::to_string(getpid()) + ".csv");
  {
    CsvSink csv(p.string());
    csv.begin({"t", "x"});
    const double row[] = {0.0, 1.0};
    csv.row(row);
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(fs::exists(p.string() + ".tmp"));
}

TEST(CsvSink, UnwritablePathThrows) {
  EXPECT_THROW(CsvSink("/proc/apfc-no/such.csv"), std::runtime_error);
}

// `apfc compare` and `apfc study` end to end: every file, row and column; identical results on
// rerun and for any number of threads; shards that partition the cases; GNU parallel giving the
// thread pool's table; bad input failing with exit status 2 and a one-line message.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "apfc/study/collect.hpp"
#include "apfc/study/study.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kShort = " --set simulation.duration=2";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path scratch(const std::string& tag) {
  const fs::path p =
      fs::temp_directory_path() / ("apfc-study-" + std::to_string(getpid()) + "-" + tag);
  fs::remove_all(p);
  return p;
}

// Runs a shell command; returns its exit status, stdout and stderr in out/err.
int sh(const std::string& cmd, std::string* out = nullptr, std::string* err = nullptr) {
  const fs::path o = scratch("stdout"), e = scratch("stderr");
  const int rc = std::system((cmd + " > " + o.string() + " 2> " + e.string()).c_str());
  if (out) *out = slurp(o);
  if (err) *err = slurp(e);
  fs::remove(o);
  fs::remove(e);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string cli() { return std::string(APFC_CLI); }
std::string paper() { return apfc::test::sourcePath("scenarios/paper_2link.yaml"); }

json readJson(const fs::path& p) { return json::parse(slurp(p)); }

// The JSON without its wall-clock entries (they differ between runs by nature).
json withoutWallTimes(json j) {
  for (const char* list : {"cases", "controllers"})
    if (j.contains(list))
      for (auto& row : j[list])
        for (const auto& k : apfc::study::wallTimeKeys()) row.erase(k);
  return j;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// The table rows of a Markdown file (lines starting with "| " after the separator).
std::vector<std::string> tableRows(const std::string& md) {
  std::vector<std::string> rows;
  std::stringstream ss(md);
  std::string line;
  bool body = false;
  while (std::getline(ss, line)) {
    if (line.rfind("|---", 0) == 0) {
      body = true;
      continue;
    }
    if (body && line.rfind("| ", 0) == 0) rows.push_back(line);
  }
  return rows;
}

int columns(const std::string& row) {
  int bars = 0;
  for (size_t i = 0; i < row.size(); ++i)
    if (row[i] == '|' && (i == 0 || row[i - 1] != '\\')) ++bars;
  return bars - 1;
}

const std::string kThree = " --controllers paper,paper_model_multiplier,paper_momentum_observer";

}  // namespace

TEST(CompareCommand, WritesEveryFileRowAndColumn) {
  const fs::path out = scratch("cmp");
  ASSERT_EQ(sh(cli() + " compare " + paper() + kThree + " --out " + out.string() + kShort +
               " --jobs 2 --quiet"),
            0);
  for (const char* f : {"comparison.json", "comparison.md", "compare_position_error.png",
                        "compare_force.png", "compare_torque.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const char* c : {"paper", "paper_model_multiplier", "paper_momentum_observer"}) {
    EXPECT_TRUE(fs::exists(out / c / "trajectory.csv")) << c;
    EXPECT_TRUE(fs::exists(out / c / "summary.json")) << c;
  }
  EXPECT_FALSE(fs::exists(out / "reduced_state"));
  const json cmp = readJson(out / "comparison.json");
  ASSERT_EQ(cmp["controllers"].size(), 3u);
  for (const auto& row : cmp["controllers"]) {
    EXPECT_EQ(row["status"], "ok") << row["name"];
    EXPECT_EQ(row["metrics"].size(), 9u);
    // every paper variant estimates lambda: no n/a
    for (const auto& [k, v] : row["metrics"].items()) EXPECT_TRUE(v.is_number()) << k;
    EXPECT_GT(row["controller_calls"].get<long>(), 0);
    EXPECT_GT(row["controller_time_per_call_s"].get<double>(), 0.0);
  }
  const std::string md = slurp(out / "comparison.md");
  const auto rows = tableRows(md);
  ASSERT_EQ(rows.size(), 3u) << md;
  for (const auto& r : rows) {
    EXPECT_EQ(columns(r), 12) << r;
    EXPECT_EQ(r.find("n/a"), std::string::npos) << r;
  }
  EXPECT_NE(md.find("measured in the loop"), std::string::npos);
  EXPECT_NE(md.find("After the transient"), std::string::npos);
  fs::remove_all(out);
}

TEST(CompareCommand, IdenticalForOneOrTwoThreads) {
  const fs::path a = scratch("cmp1"), b = scratch("cmp2");
  const std::string args = " compare " + paper() + kThree + kShort + " --no-figures --quiet";
  ASSERT_EQ(sh(cli() + args + " --jobs 1 --out " + a.string()), 0);
  ASSERT_EQ(sh(cli() + args + " --jobs 2 --out " + b.string()), 0);
  EXPECT_EQ(withoutWallTimes(readJson(a / "comparison.json")),
            withoutWallTimes(readJson(b / "comparison.json")));
  for (const char* c : {"paper", "paper_model_multiplier", "paper_momentum_observer"})
    EXPECT_EQ(slurp(a / c / "trajectory.csv"), slurp(b / c / "trajectory.csv")) << c;
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(CompareCommand, UnknownControllerIsBadInput) {
  std::string err;
  const fs::path out = scratch("cmpbad");
  EXPECT_EQ(sh(cli() + " compare " + paper() + " --controllers paper,pid --out " + out.string(),
               nullptr, &err),
            2);
  EXPECT_EQ(lines(err), 1) << err;
  EXPECT_NE(err.find("unknown controller 'pid'"), std::string::npos) << err;
  EXPECT_NE(err.find("paper_momentum_observer"), std::string::npos) << err;  // lists the names
  EXPECT_FALSE(fs::exists(out / "comparison.json"));
}

TEST(StudyCommand, KfStudyWritesEveryCaseRowAndColumn) {
  const fs::path out = scratch("kf");
  ASSERT_EQ(sh(cli() + " study kf --controllers paper --out " + out.string() + kShort +
               " --jobs 2 --scenario " + paper()),
            0);
  const auto study = apfc::study::makeStudy("kf", {"paper"});
  ASSERT_EQ(study.cases.size(), 7u);
  for (const auto& c : study.cases) EXPECT_TRUE(fs::exists(out / "cases" / c.id / "summary.json"));
  for (const char* f : {"study.json", "study.md", "study.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const json st = readJson(out / "study.json");
  EXPECT_EQ(st["count"]["cases"], 7);
  EXPECT_EQ(st["count"]["ok"], 7);
  ASSERT_EQ(st["cases"].size(), 7u);
  for (const auto& row : st["cases"]) {
    EXPECT_EQ(row["metrics"].size(), study.metrics.size());
    for (const auto& [k, v] : row["metrics"].items()) EXPECT_TRUE(v.is_number()) << k;
  }
  const auto rows = tableRows(slurp(out / "study.md"));
  ASSERT_EQ(rows.size(), 7u);
  // case, controller, K_f, status, then the metrics
  for (const auto& r : rows) EXPECT_EQ(columns(r), 4 + static_cast<int>(study.metrics.size())) << r;
  fs::remove_all(out);
}

TEST(StudyCommand, IdenticalForOneOrTwoThreadsAndOnRerun) {
  const fs::path a = scratch("t1"), b = scratch("t2"), c = scratch("t3");
  const std::string args = " study taylor --out ";
  const std::string tail = kShort + " --no-figures --quiet --set controller.taylor.continuity=true";
  ASSERT_EQ(sh(cli() + args + a.string() + tail + " --jobs 1"), 0);
  ASSERT_EQ(sh(cli() + args + b.string() + tail + " --jobs 2"), 0);
  ASSERT_EQ(sh(cli() + args + c.string() + tail + " --jobs 2"), 0);
  const json ja = withoutWallTimes(readJson(a / "study.json"));
  EXPECT_EQ(ja, withoutWallTimes(readJson(b / "study.json")));
  EXPECT_EQ(ja, withoutWallTimes(readJson(c / "study.json")));
  EXPECT_EQ(slurp(a / "study.md"), slurp(b / "study.md"));
  EXPECT_EQ(ja["count"]["cases"], 20);
  for (const auto& p : {a, b, c}) fs::remove_all(p);
}

TEST(StudyCommand, EveryStudyListsOneLoadableCommandPerCase) {
  for (const auto& name : apfc::study::studyNames()) {
    const fs::path out = scratch("list-" + name);
    std::string listing, err;
    ASSERT_EQ(sh(cli() + " study " + name + " --list --out " + out.string(), &listing, &err), 0)
        << name << ": " << err;
    EXPECT_EQ(lines(listing), static_cast<int>(apfc::study::makeStudy(name).cases.size())) << name;
    EXPECT_EQ(listing.rfind(cli() + " run ", 0), 0u) << listing;
    fs::remove_all(out);
  }
}

TEST(StudyCommand, ShardsPartitionTheCases) {
  const fs::path out = scratch("shard");
  std::string all;
  ASSERT_EQ(sh(cli() + " study mismatch --list --out " + out.string(), &all), 0);
  std::multiset<std::string> joined;
  for (int k = 1; k <= 4; ++k) {
    std::string part;
    ASSERT_EQ(sh(cli() + " study mismatch --list --shard " + std::to_string(k) + "/4 --out " +
                     out.string(),
                 &part),
              0);
    std::stringstream ss(part);
    std::string line;
    while (std::getline(ss, line)) joined.insert(line);
  }
  std::multiset<std::string> expected;
  std::stringstream ss(all);
  std::string line;
  while (std::getline(ss, line)) expected.insert(line);
  EXPECT_EQ(joined, expected);  // every case once, none twice
  EXPECT_EQ(expected.size(), 18u);
  fs::remove_all(out);
}

TEST(StudyCommand, ShardRunsThenCollectEqualsThePool) {
  const fs::path pool = scratch("pool"), sharded = scratch("sharded");
  const std::string tail = " --controllers paper" + kShort + " --no-figures --quiet";
  ASSERT_EQ(sh(cli() + " study kf --out " + pool.string() + tail), 0);
  ASSERT_EQ(sh(cli() + " study kf --shard 1/2 --out " + sharded.string() + tail), 0);
  EXPECT_FALSE(fs::exists(sharded / "study.json"));
  // a collect before the last shard fails clearly
  std::string err;
  EXPECT_EQ(sh(cli() + " study kf --collect --out " + sharded.string() + tail, nullptr, &err), 2);
  EXPECT_NE(err.find("3 of 7 cases"), std::string::npos) << err;
  ASSERT_EQ(sh(cli() + " study kf --shard 2/2 --out " + sharded.string() + tail), 0);
  ASSERT_EQ(sh(cli() + " study kf --collect --out " + sharded.string() + tail), 0);
  EXPECT_EQ(slurp(pool / "study.md"), slurp(sharded / "study.md"));
  EXPECT_EQ(withoutWallTimes(readJson(pool / "study.json")),
            withoutWallTimes(readJson(sharded / "study.json")));
  // collecting with other options than the directory was made with is refused
  EXPECT_EQ(sh(cli() + " study kf --collect --out " + sharded.string() + " --quiet", nullptr, &err),
            2);
  // and so is a shard that would mix its cases into them
  EXPECT_EQ(
      sh(cli() + " study kf --shard 1/2 --out " + sharded.string() + " --quiet", nullptr, &err), 2);
  EXPECT_NE(err.find("another --out"), std::string::npos) << err;
  fs::remove_all(pool);
  fs::remove_all(sharded);
}

TEST(StudyCommand, GnuParallelGivesThePoolsTable) {
  if (sh("command -v parallel") != 0) GTEST_SKIP() << "GNU parallel is not installed";
  const fs::path pool = scratch("ppool"), par = scratch("par");
  const std::string tail = " --controllers paper" + kShort + " --no-figures --quiet";
  ASSERT_EQ(sh(cli() + " study kf --out " + pool.string() + tail), 0);
  ASSERT_EQ(
      sh(cli() + " study kf --list --out " + par.string() + tail + " | parallel --will-cite -j2"),
      0);
  ASSERT_EQ(sh(cli() + " study kf --collect --out " + par.string() + tail), 0);
  EXPECT_EQ(slurp(pool / "study.md"), slurp(par / "study.md"));
  EXPECT_EQ(withoutWallTimes(readJson(pool / "study.json")),
            withoutWallTimes(readJson(par / "study.json")));
  fs::remove_all(pool);
  fs::remove_all(par);
}

TEST(StudyCommand, FailedCasesAreRowsNotAborts) {
  // a step budget too small for the run: every case fails numerically, the study still completes
  const fs::path out = scratch("fail"), listed = scratch("faillist");
  const std::string tail = " --controllers paper" + kShort +
                           " --set simulation.integrator=dopri5 --set simulation.max_steps=50"
                           " --no-figures --quiet";
  ASSERT_EQ(sh(cli() + " study kf --out " + out.string() + tail), 0);
  const json st = readJson(out / "study.json");
  EXPECT_EQ(st["count"]["failed"], 7);
  for (const auto& row : st["cases"]) {
    EXPECT_NE(row["status"], "ok");
    EXPECT_TRUE(row.contains("error"));
  }
  const auto rows = tableRows(slurp(out / "study.md"));
  ASSERT_EQ(rows.size(), 7u);
  for (const auto& r : rows) EXPECT_NE(r.find(" at t = "), std::string::npos) << r;
  // the listed commands record the failure too (exit 3, summary.json written)
  ASSERT_EQ(sh(cli() + " study kf --list --out " + listed.string() + tail + " | sh"), 3);
  ASSERT_EQ(sh(cli() + " study kf --collect --out " + listed.string() + tail), 0);
  EXPECT_EQ(slurp(out / "study.md"), slurp(listed / "study.md"));
  fs::remove_all(out);
  fs::remove_all(listed);
}

TEST(StudyCommand, BadInputFailsWithOneLine) {
  const fs::path out = scratch("bad");
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {" study nope --out " + out.string(), "unknown study 'nope'"},
      {" study kf --controllers paper,pid --out " + out.string(), "unknown controller 'pid'"},
      {" study kf --shard 0/2 --out " + out.string(), "expected K/N"},
      {" study kf --shard 3/2 --out " + out.string(), "expected K/N"},
      {" study kf --shard a/b --out " + out.string(), "expected K/N"},
      {" study kf --shard 2 --out " + out.string(), "expected K/N"},
      {" study kf --set controller.nope=1 --out " + out.string(), "controller.nope: unknown key"},
      {" study kf --scenario /no/such.yaml --out " + out.string(), "no such scenario file"},
  };
  for (const auto& c : cases) {
    std::string err;
    EXPECT_EQ(sh(cli() + c.args, nullptr, &err), 2) << c.args;
    EXPECT_EQ(lines(err), 1) << c.args << ": " << err;
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.args << ": " << err;
  }
  EXPECT_FALSE(fs::exists(out / "study.json"));
  fs::remove_all(out);
}

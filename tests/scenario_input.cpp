// Hostile or careless input to the scenario loader (issue 15): repeated keys, empty values,
// --set errors, oversized matrices, inconsistent integrator settings and runs too large to make.
// Each is refused at load time with one line per error "FILE:LINE: KEY: ..." (or "FILE: --set
// KEY=V: KEY: ..."), and by the CLI with exit status 2 and no output.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "apfc/scenario/controller_names.hpp"
#include "apfc/scenario/scenario.hpp"
#include "apfc/study/controller_registry.hpp"
#include "test_support.hpp"

using namespace apfc;
namespace fs = std::filesystem;

namespace {

const std::string kPaper = test::sourcePath("scenarios/paper_2link.yaml");

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path tmpDir() {
  static int counter = 0;
  fs::path d = fs::temp_directory_path() /
               ("apfc-input-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::create_directories(d);
  return d;
}

fs::path writeScenario(const std::string& text) {
  const fs::path p = tmpDir() / "input.yaml";
  std::ofstream(p) << text;
  return p;
}

// The loader's message for file + overrides ("" when it loads).
std::string loadError(const std::string& file, const std::vector<std::string>& overrides = {}) {
  try {
    loadScenario(file, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

// The exit status of `apfc ARGS`, its stderr in *err.
int runCli(const std::string& args, std::string* err) {
  const fs::path errf = tmpDir() / "stderr.txt";
  const std::string cmd =
      std::string(APFC_CLI) + " " + args + " 2> " + errf.string() + " > /dev/null";
  const int rc = std::system(cmd.c_str());
  *err = slurp(errf.string());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// `apfc run` of the paper scenario with overrides: exits 2 naming key, writes nothing.
void expectCliRefuses(const std::vector<std::string>& overrides, const std::string& key) {
  const fs::path out = tmpDir() / "out";
  std::string args = "run " + kPaper + " --no-figures --out " + out.string();
  for (const auto& o : overrides) args += " --set " + o;
  std::string err;
  EXPECT_EQ(runCli(args, &err), 2) << args << "\n" << err;
  EXPECT_NE(err.find(key), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
}

}  // namespace

TEST(ScenarioInput, DuplicateKeyNamesBothLines) {
  // yaml-cpp keeps both entries and a lookup finds the first: the loader refuses the file
  std::string text = slurp(kPaper);
  const auto at = text.find("  K_f: 1\n");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "  K_f: 5\n");
  const fs::path p = writeScenario(text);
  const int first = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  const std::string e = loadError(p.string());
  EXPECT_EQ(e, p.string() + ":" + std::to_string(first + 1) +
                   ": controller.K_f: duplicate key (first given at line " + std::to_string(first) +
                   ")");
}

TEST(ScenarioInput, EmptyValueInTheFile) {
  std::string text = slurp(kPaper);
  const auto at = text.find("  K_v: [30, 30]");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::string("  K_v: [30, 30]").size(), "  K_v:");
  const fs::path p = writeScenario(text);
  const std::string e = loadError(p.string());
  EXPECT_NE(e.find(p.string() + ":"), std::string::npos) << e;
  EXPECT_NE(e.find(": controller.K_v: expected a value, got nothing"), std::string::npos) << e;
}

TEST(ScenarioInput, EmptyValueOnTheCommandLine) {
  EXPECT_EQ(loadError(kPaper, {"controller.K_f="}),
            kPaper +
                ": --set controller.K_f=: controller.K_f: expected a value, got nothing (null "
                "removes the key)");
  // an explicit null removes the key (the default applies)
  EXPECT_EQ(loadError(kPaper, {"controller.K_f=null"}), "");
  EXPECT_EQ(loadScenario(kPaper, {"controller.K_f=3", "controller.K_f=~"})->paper.K_f(0, 0), 1.0);
  expectCliRefuses({"controller.K_f="}, "--set controller.K_f=: controller.K_f");
}

TEST(ScenarioInput, SetErrorNamesTheOverride) {
  const std::string e = loadError(kPaper, {"controller.K_f=abc"});
  EXPECT_EQ(e.rfind(kPaper + ": --set controller.K_f=abc: controller.K_f: expected ", 0), 0u) << e;
  // a range error on an override, and an unknown key
  EXPECT_EQ(
      loadError(kPaper, {"simulation.duration=-1"})
          .rfind(
              kPaper + ": --set simulation.duration=-1: simulation.duration: expected a number > 0",
              0),
      0u);
  EXPECT_EQ(loadError(kPaper, {"controller.nope=1"})
                .rfind(kPaper + ": --set controller.nope=1: controller.nope: unknown key", 0),
            0u);
}

TEST(ScenarioInput, MatrixLargerThanTheModelIsRefusedBeforeItIsBuilt) {
  // 5000 rows for a 2-joint arm: refused on its row count (a 5000 x 5000 matrix was once built)
  std::string rows = "[";
  for (int i = 0; i < 5000; ++i) rows += (i ? ", " : "") + std::string("1");
  rows += "]";
  const std::string e = loadError(kPaper, {"controller.K_v=" + rows});
  EXPECT_NE(e.find("controller.K_v: expected a scalar, 2 diagonal entries or 2 rows of 2, got a "
                   "list of 5000"),
            std::string::npos)
      << e.substr(0, 200);
}

TEST(ScenarioInput, OversizedScenarioFileIsRefused) {
  const fs::path p = tmpDir() / "huge.yaml";
  {
    std::ofstream out(p);
    out << slurp(kPaper) << "# ";
    out << std::string(5u << 20, 'x') << "\n";
  }
  EXPECT_NE(loadError(p.string()).find("over the limit"), std::string::npos);
}

TEST(ScenarioInput, Dopri5MinimumStepAboveMaximum) {
  const std::string e = loadError(
      kPaper, {"simulation.integrator=dopri5", "simulation.dt_min=1e-2", "simulation.dt_max=1e-3"});
  EXPECT_NE(e.find("simulation.dt_min: expected simulation.dt_min (0.01) <= simulation.dt_max"),
            std::string::npos)
      << e;
  expectCliRefuses({"simulation.integrator=dopri5", "simulation.dt_min=1e-2"}, "simulation.dt_min");
}

// Every size that once aborted, hung, ran 0 steps or ran something else than it reported.
TEST(ScenarioInput, RunsTooLargeOrTooFineAreRefusedUpFront) {
  struct Case {
    std::vector<std::string> set;
    const char* key;  // named in the message
  };
  const std::vector<Case> cases = {
      {{"simulation.duration=1e6"}, "simulation.limits.max_csv_bytes"},  // aborted allocating rows
      {{"simulation.output_dt=1e-9"}, "simulation.limits.max_csv_bytes"},
      {{"simulation.duration=1e17"}, "simulation.limits.max_steps"},  // exited 0 with 0 steps
      {{"simulation.output_dt=1e-300"}, "simulation.limits.max_csv_bytes"},
      {{"simulation.dt=1e-300"}, "simulation.dt"},  // ran at 1e-3, reported 1e-300
      {{"simulation.dt=1e-14"}, "simulation.dt"},   // hung
      {{"controller.taylor.T=1e-300"}, "controller.taylor.T"},
      {{"simulation.duration=1e9", "simulation.output_dt=1e3"}, "simulation.limits.max_steps"},
      {{"controller.taylor.p=20000"}, "controller.taylor.p"},  // took 6 GB
  };
  for (const auto& c : cases) {
    const std::string e = loadError(kPaper, c.set);
    EXPECT_NE(e.find(c.key), std::string::npos) << c.set[0] << ": " << e;
  }
  // the CLI: exit 2, nothing written (two of them; the rest share the loader path)
  expectCliRefuses({"simulation.duration=1e17"}, "simulation.limits.max_steps");
  expectCliRefuses({"simulation.dt=1e-300"}, "simulation.dt");
}

TEST(ScenarioInput, LimitsAreRaisedByKeysAndAllReportedAtOnce) {
  // every limit exceeded: each named, one line each
  const std::string e = loadError(kPaper, {"simulation.duration=1e7"});
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 2) << e;
  for (const std::string& key : std::vector<std::string>{
           "simulation.limits.max_steps: the run needs about 1e+11 integration",
           "simulation.limits.max_csv_bytes: the run needs about",
           "simulation.limits.max_memory_bytes: the run needs about", "\n" + kPaper + ":"})
    EXPECT_NE(e.find(key), std::string::npos) << key << " in " << e;
  // raised limits: the same run loads
  EXPECT_EQ(loadError(kPaper, {"simulation.duration=2e5", "simulation.limits.max_steps=1e10",
                               "simulation.limits.max_csv_bytes=1e13",
                               "simulation.limits.max_memory_bytes=1e13"}),
            "");
  EXPECT_NE(loadError(kPaper, {"simulation.duration=2e5"}), "");
}

TEST(ScenarioInput, TaskTrajectoryGridCountsInTheMemoryEstimate) {
  // 16 n bytes per IK node: 1e-9 s nodes over 8 s on 7 joints would take 9e11 bytes, refused
  // before the grid is built; the CSV and step limits alone would let this run through
  const std::string f = test::sourcePath("scenarios/iiwa14_table.yaml");
  const std::string e = loadError(f, {"trajectory.grid_dt=1e-9"});
  EXPECT_NE(e.find("simulation.limits.max_memory_bytes: the task trajectory's "
                   "inverse-kinematics grid needs about 8.96e+11"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("trajectory.grid_dt"), std::string::npos) << e;
  EXPECT_EQ(e.find("max_steps"), std::string::npos) << e;
}

TEST(ScenarioInput, OneHourSampledIiwaOnMujocoLoads) {
#ifdef APFC_HAVE_MUJOCO
  const std::string f = test::sourcePath("scenarios/iiwa14_table_mujoco.yaml");
  // (a coarse inverse-kinematics grid keeps the load short; the sizes checked are the run's)
  EXPECT_EQ(loadError(f, {"simulation.duration=3600", "trajectory.grid_dt=0.5"}), "");
#else
  GTEST_SKIP() << "no MuJoCo in this build";
#endif
}

TEST(ScenarioInput, WellConditionedSmallInputMatrixIsAccepted) {
  // B = 0.01 I: det 1e-4 here (1e-14 on 7 joints), condition number 1
  EXPECT_EQ(loadError(kPaper, {"controller.B=0.01"}), "");
  EXPECT_NE(loadError(kPaper, {"controller.B=[[1, 1], [1, 1]]"})
                .find("controller.B: expected a "
                      "nonsingular matrix"),
            std::string::npos);
}

TEST(ScenarioInput, EveryControllerViolationIsReported) {
  const std::string e =
      loadError(kPaper, {"controller.k_eps=-1", "controller.eps0=0", "controller.rho_f=-2"});
  for (const char* key : {"controller.k_eps", "controller.eps0", "controller.rho_f"})
    EXPECT_NE(e.find(std::string("--set ") + key), std::string::npos) << key << " in " << e;
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 2) << e;
}

TEST(ScenarioInput, RegistryNamesAreControllerTypes) {
  for (const auto& c : controllerNameTable()) {
    // the name in a file (controller.type) and in a comparison give the same controller
    auto by_type = loadScenario(kPaper, {std::string("controller.type=") + c.name});
    auto by_registry = loadScenario(kPaper, study::findController(c.name)->overrides);
    EXPECT_EQ(by_type->controller_type, c.law) << c.name;
    EXPECT_EQ(by_type->values["controller"]["type"], c.name);
    EXPECT_EQ(by_type->values["controller"]["law"], c.law);
    EXPECT_EQ(by_type->values["controller"]["estimator"], c.estimator) << c.name;
    EXPECT_EQ(by_type->values["controller"]["adaptation"], c.adaptation) << c.name;
    EXPECT_EQ(by_type->values, by_registry->values) << c.name;
  }
  // an explicit key overrides what the name sets
  auto sc = loadScenario(
      kPaper, {"controller.type=paper_model_multiplier", "controller.adaptation=gradient"});
  EXPECT_EQ(sc->values["controller"]["estimator"], "model_multiplier");
  EXPECT_EQ(sc->values["controller"]["adaptation"], "gradient");
  EXPECT_EQ(sc->paper.adaptation, AdaptationLaw::Gradient);
  EXPECT_EQ(sc->paper.estimator, MultiplierEstimator::ModelMultiplier);
}

TEST(ScenarioInput, FoldedMessagesAreOneLinePerError) {
  // a MuJoCo model that does not parse: MuJoCo's message spans lines, the loader's does not
#ifdef APFC_HAVE_MUJOCO
  const fs::path bad = tmpDir() / "bad.xml";
  std::ofstream(bad) << "<mujoco><worldbody><body name='a'><joint type='hinj'/></body>"
                        "</worldbody></mujoco>\n";
  const std::string f = test::sourcePath("scenarios/paper_2link_mujoco.yaml");
  const std::string e = loadError(f, {"mujoco.model=" + bad.string()});
  EXPECT_NE(e.find("mujoco.model: "), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
#else
  GTEST_SKIP() << "no MuJoCo in this build";
#endif
}

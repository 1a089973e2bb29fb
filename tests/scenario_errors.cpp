// Bad input: every case gives a one-line error naming the file, the line and the key, exit
// status 2 from the CLI, and no result files. Numerical trouble during a run gives exit status 3.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "apfc/scenario/scenario.hpp"
#include "test_support.hpp"

using namespace apfc;
namespace fs = std::filesystem;

namespace {

std::string paperText() {
  std::ifstream in(test::sourcePath("scenarios/paper_2link.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The paper scenario with one line replaced (the line starting with `from`, after trimming).
std::string withLine(const std::string& from, const std::string& to) {
  std::stringstream in(paperText()), out;
  std::string line;
  bool done = false;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(' ');
    if (!done && first != std::string::npos && line.compare(first, from.size(), from) == 0) {
      out << line.substr(0, first) << to << "\n";
      done = true;
    } else {
      out << line << "\n";
    }
  }
  EXPECT_TRUE(done) << "no line starting with " << from;
  return out.str();
}

fs::path tmpDir() {
  static int counter = 0;
  fs::path d = fs::temp_directory_path() /
               ("apfc-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  fs::create_directories(d);
  return d;
}

fs::path writeScenario(const std::string& text) {
  const fs::path p = tmpDir() / "bad.yaml";
  std::ofstream(p) << text;
  return p;
}

// Expects loading to fail with "FILE:LINE: KEY: ..." mentioning `what`.
void expectError(const std::string& text, const std::string& key, const std::string& what) {
  const fs::path p = writeScenario(text);
  try {
    loadScenario(p.string());
    ADD_FAILURE() << "no error for " << key;
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_TRUE(std::regex_search(
        msg,
        std::regex("^" +
                   std::regex_replace(p.string(), std::regex("[.^$|()\\[\\]{}*+?\\\\]"), "\\$&") +
                   ":[0-9]+: " + key + ": ")))
        << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

int runCli(const std::string& args, std::string* err = nullptr) {
  const fs::path errf = tmpDir() / "stderr.txt";
  const std::string cmd =
      std::string(APFC_CLI) + " " + args + " 2> " + errf.string() + " > /dev/null";
  const int rc = std::system(cmd.c_str());
  if (err) {
    std::ifstream in(errf);
    std::stringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
  }
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace

TEST(ScenarioErrors, PaperScenarioLoads) {
  auto sc = loadScenario(test::sourcePath("scenarios/paper_2link.yaml"));
  EXPECT_EQ(sc->name, "paper_2link");
  EXPECT_TRUE(sc->warnings.empty());
  EXPECT_NEAR(sc->q0[1], -0.2, 1e-12);  // completed from eq. 61 on the elbow branch
  EXPECT_NEAR(sc->qd0[1], 0.0, 1e-12);
  // every value is recorded, defaults included
  EXPECT_EQ(sc->values["simulation"]["integrator"], "rk4");
  EXPECT_EQ(sc->values["controller"]["taylor"]["p"], 2);
  EXPECT_EQ(sc->values["disturbance"]["type"], "none");
}

TEST(ScenarioErrors, UnknownKey) {
  expectError(withLine("k_eps:", "k_epsilon: 1.0"), "controller.k_epsilon", "unknown key");
}
TEST(ScenarioErrors, MissingKey) {
  expectError(withLine("q: [0.1", "# q removed"), "initial.q", "missing required key");
}
TEST(ScenarioErrors, MissingRequiredKey) {
  expectError(withLine("theta_hat0:", "# removed"), "controller", "exactly one of theta_hat0");
}
TEST(ScenarioErrors, WrongType) {
  expectError(withLine("k_eps:", "k_eps: fast"), "controller.k_eps", "expected a number");
}
TEST(ScenarioErrors, NonFinite) {
  expectError(withLine("eps0:", "eps0: .nan"), "controller.eps0", "finite");
}
TEST(ScenarioErrors, NonPositiveMass) {
  expectError(withLine("masses:", "masses: [1.0, 0.0]"), "robot.masses", "masses > 0");
}
TEST(ScenarioErrors, NonPositiveInterval) {
  expectError(withLine("taylor:", "taylor: {p: 2, T: 0.0, continuity: false}"),
              "controller.taylor.T", "in (0, 1e6]");
}
TEST(ScenarioErrors, TooFewTaylorTerms) {
  expectError(withLine("taylor:", "taylor: {p: 0, T: 0.4, continuity: false}"),
              "controller.taylor.p", "in 1..16");
}
TEST(ScenarioErrors, GainNotPositiveDefinite) {
  expectError(withLine("K_v:", "K_v: [30, -1]"), "controller.K_v", "positive definite");
}
TEST(ScenarioErrors, GainNotSymmetric) {
  expectError(withLine("P:", "P: [[3, 1], [0, 3]]"), "controller.P", "symmetric");
}
TEST(ScenarioErrors, DimensionMismatch) {
  expectError(withLine("theta_hat0:", "theta_hat0: [0.5, 0.5, 0.5]"), "controller.theta_hat0",
              "expected 2 numbers");
}
TEST(ScenarioErrors, BadChoice) {
  expectError(withLine("mode:", "mode: realtime"), "simulation.mode",
              "expected one of continuous, sampled");
}
TEST(ScenarioErrors, InitialStateOffTheConstraint) {
  std::string text = withLine("complete:", "complete: false");
  expectError(text, "initial.q", "off the constraint");
  // unless the scenario asks to project it
  const fs::path p = writeScenario(withLine("complete:", "complete: false\n  project: true"));
  auto sc = loadScenario(p.string());
  EXPECT_NEAR(std::sin(sc->q0[0]) + std::sin(sc->q0[0] + sc->q0[1]), 0.0, 1e-12);
}
TEST(ScenarioErrors, InvalidYaml) {
  const fs::path p = writeScenario("robot: [unclosed\n");
  try {
    loadScenario(p.string());
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("not valid YAML"), std::string::npos);
  }
}
TEST(ScenarioErrors, MissingFile) {
  try {
    loadScenario("/nonexistent/x.yaml");
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.yaml: cannot open"), std::string::npos);
  }
}

TEST(ScenarioErrors, Theorem1GainConditionWarns) {
  const fs::path p = writeScenario(withLine("P:", "P: [0.4, 3]"));
  auto sc = loadScenario(p.string());
  ASSERT_EQ(sc->warnings.size(), 1u);
  EXPECT_NE(sc->warnings[0].find("condition (46)"), std::string::npos);
}

TEST(ScenarioErrors, CliExitsWithTwoAndWritesNothing) {
  const fs::path p = writeScenario(withLine("k_eps:", "k_eps: -1"));
  const fs::path out = tmpDir() / "out";
  std::string err;
  EXPECT_EQ(runCli("run " + p.string() + " --out " + out.string(), &err), 2);
  EXPECT_NE(err.find(p.string() + ":"), std::string::npos) << err;
  EXPECT_NE(err.find("controller.k_eps"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out / "trajectory.csv"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST(ScenarioErrors, NumericalFailureExitsWithThreeAndWritesNothing) {
  // the adaptive stepper cannot meet an impossible tolerance with a large minimum step
  const fs::path out = tmpDir() / "out";
  fs::create_directories(out);
  // a previous run's file stays as it was (issue 15: a failed run leaves --out untouched)
  std::ofstream(out / "trajectory.csv") << "previous\n";
  std::string err;
  const std::string args = "run " + test::sourcePath("scenarios/paper_2link.yaml") + " --out " +
                           out.string() +
                           " --set simulation.integrator=dopri5 --set simulation.abs_tol=1e-300"
                           " --set simulation.rel_tol=1e-300 --set simulation.dt_min=1e-4";
  EXPECT_EQ(runCli(args, &err), 3);
  EXPECT_NE(err.find("minimum step"), std::string::npos) << err;
  std::ifstream previous(out / "trajectory.csv");
  std::string line;
  EXPECT_TRUE(std::getline(previous, line) && line == "previous");
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  for (const auto& e : fs::directory_iterator(out))
    if (e.path().filename() != "trajectory.csv") ADD_FAILURE() << "left behind: " << e.path();
}

TEST(ScenarioErrors, SingularConstraintDuringRunIsReported) {
  // table at the arm's full reach: J = 0 at the only admissible configuration
  std::string text = withLine("y0:", "y0: 2.0");
  text = std::regex_replace(text, std::regex("q: \\[0\\.1, -0\\.5\\]"),
                            "q: [1.5707963267948966, 0.0]");
  text = std::regex_replace(text, std::regex("complete: true"), "complete: false");
  text = std::regex_replace(text, std::regex("amplitude: 1\\.0, omega: 1\\.0"),
                            "amplitude: 0.0, offset: 1.5707963267948966");
  const fs::path q = writeScenario(text);
  const fs::path out = tmpDir() / "out";
  std::string err;
  const int rc = runCli("run " + q.string() + " --out " + out.string(), &err);
  EXPECT_TRUE(rc == 2 || rc == 3) << rc << " " << err;
  EXPECT_NE(err.find("singular"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST(ScenarioErrors, NaturalLawOnAZeroJointTermIsBadInputNotACrash) {
  // the natural law moves each joint term on a log scale, and iiwa14.urdf has no Coulomb friction
  // and no armature, so fc = 0 and ia = 0 cannot start it; this used to abort the CLI (an
  // exception thrown from the law's constructor inside the run)
  const std::string file = test::sourcePath("scenarios/iiwa14_table_sensorless.yaml");
  const std::string sets =
      " --set robot.parameterization=full --set robot.joint_dynamics=true"
      " --set controller.adaptation=natural_composite --set controller.inertia_floor=0";
  const fs::path out = tmpDir() / "out";
  std::string err;
  EXPECT_EQ(runCli("run " + file + " --out " + out.string() + sets, &err), 2) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find(file + ":"), std::string::npos) << err;
  EXPECT_NE(err.find("controller.theta_hat0_scale: parameter "), std::string::npos) << err;
  EXPECT_NE(err.find("needs values > 0"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

// The parameter tables (apfc/core/parameter.hpp): every range parses, every literal default lies
// in its range, and the scenario defaults are the components' in-class defaults. The tables read
// those defaults (core/default_text.hpp), so the numbers are written once; the checks below hold
// the text's round trip through YAML, which the loader parses.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "apfc/control/paper_params.hpp"
#include "apfc/core/default_text.hpp"
#include "apfc/core/matrix_checks.hpp"
#include "apfc/scenario/keys.hpp"
#include "apfc/sim/constrained_dynamics.hpp"
#include "apfc/sim/simulation.hpp"
#ifdef APFC_HAVE_MUJOCO
#include "apfc/mujoco/mujoco_plant.hpp"
#endif

using namespace apfc;

namespace {

bool numeric(const ParamSpec& k) {
  return std::strcmp(k.type, "number") == 0 || std::strcmp(k.type, "integer") == 0;
}

double tableDefault(const std::string& path) {
  const KeySpec* k = findKey(path);
  EXPECT_NE(k, nullptr) << path;
  return k ? YAML::Load(k->fallback).as<double>() : 0.0;
}

}  // namespace

TEST(ParameterTable, EveryKeyOnceWithADocLine) {
  const auto& keys = scenarioKeys();
  for (size_t i = 0; i < keys.size(); ++i) {
    EXPECT_GT(std::strlen(keys[i].doc), 5u) << keys[i].path;
    for (size_t j = i + 1; j < keys.size(); ++j) EXPECT_NE(keys[i].path, keys[j].path);
  }
}

TEST(ParameterTable, RangesParseAndLiteralDefaultsLieInThem) {
  for (const auto& k : scenarioKeys()) {
    if (!numeric(k)) continue;
    EXPECT_NO_THROW(parseRange(k.range)) << k.path;
    const std::string fb = k.fallback;
    if (fb.empty() || fb[0] == '(' || fb == ".inf") continue;
    EXPECT_EQ(checkRange(k, YAML::Load(fb).as<double>()), "") << k.path;
  }
}

TEST(ParameterTable, RangeChecksSayWhatWasExpected) {
  const ParamSpec pos{"x", "number", "1", "s", "> 0", "x"};
  EXPECT_EQ(checkRange(pos, 1.0), "");
  EXPECT_EQ(checkRange(pos, 0.0), "expected a number > 0, got 0");
  EXPECT_NE(checkRange(pos, std::nan("")), "");
  const ParamSpec unit{"w", "number", "0.5", "", "[0, 1]", "w"};
  EXPECT_EQ(checkRange(unit, 1.0), "");
  EXPECT_EQ(checkRange(unit, 1.5), "expected a number in [0, 1], got 1.5");
  const ParamSpec half{"T", "number", "1", "s", "(0, 1e6]", "T"};
  EXPECT_NE(checkRange(half, 0.0), "");
  EXPECT_EQ(checkRange(half, 1e6), "");
  const ParamSpec ints{"p", "integer", "2", "", "1..16", "p"};
  EXPECT_EQ(checkRange(ints, 17), "expected an integer in 1..16, got 17");
}

TEST(ParameterTable, DefaultTextReadsBackExactly) {
  EXPECT_STREQ(defaultText(20.0), "20");
  EXPECT_STREQ(defaultText(1e-3), "0.001");
  EXPECT_STREQ(defaultText(1e-9), "1e-9");
  EXPECT_STREQ(defaultText(1e10), "1e10");
  EXPECT_STREQ(defaultText(-2.5e-300), "-2.5e-300");
  EXPECT_STREQ(defaultText(20000000L), "20000000");
  // any double: the shortest text that the loader's YAML parse turns back into the same bits
  std::uint64_t x = 0x9E3779B97F4A7C15ull;
  for (int k = 0; k < 2000; ++k) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    double v;
    std::memcpy(&v, &x, sizeof v);
    if (!std::isfinite(v)) continue;
    const char* text = defaultText(v);
    EXPECT_EQ(YAML::Load(text).as<double>(), v) << text;
  }
}

TEST(ParameterTable, ScenarioDefaultsAreTheComponentsDefaults) {
  const PaperControllerParams p;
  EXPECT_EQ(tableDefault("controller.rho_f"), p.rho_f);
  EXPECT_EQ(tableDefault("controller.rho_lambda"), p.rho_lambda);
  EXPECT_EQ(tableDefault("controller.eta"), p.eta);
  EXPECT_EQ(tableDefault("controller.k_eps"), p.k_eps);
  EXPECT_EQ(tableDefault("controller.eps0"), p.eps0);
  EXPECT_EQ(tableDefault("controller.eps_min"), p.eps_min);
  EXPECT_EQ(tableDefault("controller.taylor.p"), p.taylor.p);
  EXPECT_EQ(tableDefault("controller.taylor.T"), p.taylor.T);
  EXPECT_EQ(tableDefault("controller.model_multiplier.time_constant"),
            p.model_multiplier.time_constant);
  EXPECT_EQ(tableDefault("controller.momentum_observer.gain"), p.momentum_observer.gain);
  EXPECT_EQ(tableDefault("controller.blend.weight"), p.blend.weight);
  EXPECT_EQ(tableDefault("controller.composite.gain"), p.composite.gain);
  EXPECT_EQ(tableDefault("controller.composite.filter_bandwidth"), p.composite.filter_bandwidth);
  EXPECT_EQ(tableDefault("controller.inertia_floor"), p.inertia_floor);

  const SimulationOptions s;
  EXPECT_EQ(tableDefault("simulation.duration"), s.duration);
  EXPECT_EQ(tableDefault("simulation.output_dt"), s.output_dt);
  EXPECT_EQ(1.0 / tableDefault("simulation.control_rate"), s.control_period);
  EXPECT_EQ(tableDefault("simulation.dt"), s.integrator.dt);
  EXPECT_EQ(tableDefault("simulation.abs_tol"), s.integrator.abs_tol);
  EXPECT_EQ(tableDefault("simulation.rel_tol"), s.integrator.rel_tol);
  EXPECT_EQ(tableDefault("simulation.dt_min"), s.integrator.dt_min);
  EXPECT_EQ(tableDefault("simulation.dt_max"), s.integrator.dt_max);
  EXPECT_EQ(tableDefault("simulation.max_steps"), s.integrator.max_steps);
  const DynamicsOptions d;
  EXPECT_EQ(tableDefault("simulation.baumgarte_alpha"), d.baumgarte_alpha);
  EXPECT_EQ(tableDefault("simulation.baumgarte_beta"), d.baumgarte_beta);
  EXPECT_EQ(tableDefault("force_sensor.bandwidth"), s.force_sensor.bandwidth);
  EXPECT_EQ(tableDefault("force_sensor.noise_std"), s.force_sensor.noise_std);
  EXPECT_EQ(tableDefault("force_sensor.bias"), s.force_sensor.bias);
  EXPECT_EQ(tableDefault("force_sensor.seed"), s.force_sensor.seed);
  EXPECT_EQ(tableDefault("sensor.counts_per_turn"), s.sensor.counts_per_turn);
  EXPECT_EQ(tableDefault("sensor.q_noise_std"), s.sensor.q_noise_std);
  EXPECT_EQ(tableDefault("sensor.qd_noise_std"), s.sensor.qd_noise_std);
  EXPECT_EQ(tableDefault("sensor.velocity_filter"), s.sensor.qd_filter_time_constant);
  EXPECT_EQ(tableDefault("sensor.delay_samples"), s.sensor.delay_samples);
  EXPECT_EQ(tableDefault("sensor.seed"), s.sensor.seed);
#ifdef APFC_HAVE_MUJOCO
  const MujocoPlantOptions m;
  EXPECT_EQ(findKey("mujoco.tool_geom")->fallback, m.tool_geom);
  EXPECT_EQ(findKey("mujoco.table_geom")->fallback, m.table_geom);
  EXPECT_EQ(tableDefault("mujoco.contact_loss_timeout"), m.contact_loss_timeout);
  EXPECT_EQ(tableDefault("mujoco.bilateral_tolerance"), m.bilateral_tolerance);
#endif
}

TEST(ParameterTable, ValidateReportsEveryViolationByKey) {
  PaperControllerParams p;
  const int n = 2, r = 1, l = 2;
  p.K_v = p.P = p.K_f = p.B = Matrix::Identity(n, n);
  p.Gamma1 = Matrix::Identity(l, l);
  p.Gamma3 = Matrix::Identity(r * p.taylor.p, r * p.taylor.p);
  p.theta_hat0 = Vector::Ones(l);
  EXPECT_TRUE(p.violations(n, r, l).empty());
  p.k_eps = -1.0;
  p.eps0 = 0.0;
  p.B = 0.01 * Matrix::Identity(n, n);  // well conditioned: accepted (det was once tested)
  const auto bad = p.violations(n, r, l);
  ASSERT_EQ(bad.size(), 2u);
  EXPECT_EQ(bad[0].rfind("k_eps: ", 0), 0u);
  EXPECT_EQ(bad[1].rfind("eps0: ", 0), 0u);
  EXPECT_THROW(p.validate(n, r, l), std::invalid_argument);
}

TEST(ParameterTable, ConditionNumberNotDeterminant) {
  EXPECT_EQ(checkWellConditioned(0.01 * Matrix::Identity(7, 7)), "");  // det 1e-14
  Matrix nearly = Matrix::Identity(3, 3);
  nearly(2, 2) = 1e-14;
  EXPECT_NE(checkWellConditioned(nearly), "");
  EXPECT_NE(checkWellConditioned(Matrix::Zero(2, 2)), "");
}

// An excitation trajectory for identification in free motion: a finite Fourier series per joint
// (Swevers, Ganseman, Tukel, De Schutter and Van Brussel 1997, "Optimal robot excitation and
// identification"), in a form that starts and ends at rest at q0:
//
//   q_i(t) = q0_i + sum_{k=1..K} a_ik (1 - cos(k w t))
//                 + sum_{k=2..K} b_ik (sin(k w t) - k sin(w t))
//
// w = 2 pi / period, tau = t - t0 in [0, cycles * period] (outside: q0 at rest). Each basis
// function and its derivative vanish at tau = 0 and at every whole period, so the excitation
// joins a hold at q0 without a velocity step.
//
// The rule that picks the coefficients (designFourierExcitation): among `candidates` seeded random
// draws (a_ik, b_ik uniform in [-1, 1]), each joint's series scaled so that max_t |q_i - q0_i| =
// amplitude_i, keep the admissible one (e.g. the tool stays clear of the table) whose stacked
// regressor over one period,
//   W = [Y(q(t_j), qd(t_j), qd(t_j), qdd(t_j))]_j   (grid points t_j, (n grid) x l),
// has the smallest condition number sigma_max / sigma_min over its identifiable columns (columns
// with |W e_c| > 1e-9 max_c |W e_c|: e.g. gravity columns vanish without gravity). The chosen
// condition number, the rank and the identifiable columns are reported in the design.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "apfc/model/robot_model.hpp"
#include "apfc/trajectory/reference_generator.hpp"

namespace apfc {

struct FourierExcitationParams {
  Vector q0;            // centre and start/end pose (n) [rad]
  Vector amplitude;     // max |q_i - q0_i| per joint (n), >= 0 [rad]
  double period = 4.0;  // base period 2 pi / w [s], > 0
  int harmonics = 3;    // K >= 1
  int cycles = 1;       // periods run, >= 1
  int candidates = 40;  // random draws compared, >= 1
  int grid = 200;       // regressor samples per period, >= 2 l / n
  std::uint64_t seed = 1;
};

class FourierExcitation final : public ReferenceGenerator {
 public:
  // a: n x K, b: n x K (column 0 of b unused). t0: start time.
  FourierExcitation(Vector q0, Matrix a, Matrix b, double period, int cycles, double t0 = 0.0);

  // q, qd, qdd of the series at t. Real-time safe.
  Status evaluate(double t, Reference& ref) noexcept override;
  void setStartTime(double t0) noexcept { t0_ = t0; }
  double startTime() const { return t0_; }
  double duration() const { return cycles_ * period_; }
  const Matrix& a() const { return a_; }
  const Matrix& b() const { return b_; }

 private:
  Vector q0_;
  Matrix a_, b_;
  double period_, w_;
  int cycles_;
  double t0_;
};

struct FourierExcitationDesign {
  Matrix a, b;                    // chosen coefficients (n x K)
  double condition = 0.0;         // of the stacked regressor over the identifiable columns
  int rank = 0;                   // numerical rank of the stacked regressor
  std::vector<int> identifiable;  // columns with a non-zero signal
  int admissible = 0;             // candidates that passed the admissibility test
  double worst_condition = 0.0;   // largest condition number among the admissible candidates
};

// Picks the coefficients by the rule in the file comment. admissible(q) (optional) must hold at
// every grid point. Throws std::invalid_argument on bad parameters, std::runtime_error when no
// candidate is admissible. Allocates.
FourierExcitationDesign designFourierExcitation(
    const RobotModel& model, const FourierExcitationParams& params,
    const std::function<bool(const Vector&)>& admissible = nullptr);

// Condition number and rank of the stacked regressor of `reference` over [t0, t0 + duration] on
// `grid` points (identifiable columns as above). Allocates.
FourierExcitationDesign regressorCondition(const RobotModel& model, ReferenceGenerator& reference,
                                           double t0, double duration, int grid);

}  // namespace apfc

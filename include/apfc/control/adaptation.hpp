// Parameter adaptation of the paper's controller: the paper's gradient law (eq. 31) or a composite
// law (Slotine and Li 1989) that adds a prediction-error term, the prediction being made in the
// tangent space of the constraint so that the unmeasured multipliers drop out exactly.
//
// The filter: Y_f theta = tau_f in the tangent space (tangent_prediction_filter.hpp).
//
// Composite law (the tracking term is eq. 31; theta_tilde = theta - theta_hat):
//   theta_hat_dot = -Gamma1^-1 (Y^T xb2 + k_e Y_f^T e),     Y = -Y1 (eq. 26)
// and the parameter-identifiability record Gram = integral Y_f^T Y_f dt (l x l): the squared
// singular values of the stacked tangent-space regressor over the run.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <memory>
#include <string>

#include "apfc/constraint/constraint.hpp"
#include "apfc/control/tangent_prediction_filter.hpp"
#include "apfc/model/robot_model.hpp"

namespace apfc {

// Natural, NaturalComposite: the physically consistent law (natural_adaptation_law.hpp).
enum class AdaptationLaw { Gradient, Composite, Natural, NaturalComposite };

// "gradient", "composite", "natural", "natural_composite".
const char* toString(AdaptationLaw a) noexcept;
// Inverse of toString; throws std::invalid_argument listing the valid names.
AdaptationLaw parseAdaptationLaw(const std::string& name);

struct CompositeAdaptationParams {
  // Weight k_e of the prediction-error term [(rad/s) / (N m)], finite, >= 0 (0: the gradient law
  // plus the identifiability record). The parameter error decays at the rate of the eigenvalues of
  // Gamma1^-1 k_e Y_f^T Y_f; the default suits the paper's scenario (Gamma1 = 10 I, |Y_f| ~ 1),
  // scale it with Gamma1 / |Y_f|^2 elsewhere. Sampled mode (explicit Euler) needs
  // h k_e max eig(Gamma1^-1 Y_f^T Y_f) < 2. Scenario key composite.gain.
  double gain = 1000.0;
  // Bandwidth lambda_f of the filter lambda_f / (s + lambda_f) [1/s], finite, > 0. In sampled mode
  // the filters are advanced exactly for a held input, so any lambda_f h is stable.
  // Scenario key composite.filter_bandwidth.
  double filter_bandwidth = 10.0;
  // Sample period of the filter [s], finite, >= 0, a multiple k h of the loop's period h (0: the
  // loop's, k = 1): its inputs taken every k-th sample and Y_f, tau_f held between
  // (tangent_prediction_filter.hpp). Scenario key composite.filter_period.
  double filter_period = 0.0;
  // The prediction-error term's metric (composite_metric.hpp): false, the plain -k_e Gamma1^-1
  // Y_f^T e; true, normalised per direction, -lambda_f P Y_f^T e with P^-1 a forgetting average
  // of Y_f^T Y_f plus cutoff times the plain law's metric, so that every direction above the
  // cutoff converges at lambda_f (the design's omega_a). The designed default (controller.tuning:
  // auto with composite.gain designed). Scenario key composite.metric: plain | least_squares.
  bool least_squares = false;
  // Its forgetting rate beta [1/s], finite, >= 0 (0: the average since the start). Scenario key
  // composite.forgetting.
  double forgetting = 0.05;
  // Its cutoff rho, finite, > 0: the generalised eigenvalue (against the plain law's metric, the
  // strongest direction at about 1) below which a direction stays at the plain law's pace.
  // With cutoff_time > 0 it is the final value of a start-up schedule (composite_metric.hpp),
  // rho(t) = cutoff + (cutoff_start - cutoff) e^(-(t - t0) / cutoff_time); designed with
  // controller.tuning: auto (docs/tuning.md). Scenario keys composite.cutoff,
  // composite.cutoff_start (finite, > 0) and composite.cutoff_time [s] (finite, >= 0; 0: constant).
  double cutoff = 1e-3;
  double cutoff_start = 1e-3;
  double cutoff_time = 0.0;
  // The least-squares term's prediction error normalised (prediction_normalisation.hpp):
  // e_n = e / m^2, m^2 = 1 + gamma_n tr(Y_f P Y_f^T), so that the term's rate is below
  // lambda_f / gamma_n along every direction whatever Y_f's size. gamma_n (dimensionless) finite,
  // >= 0 (0: off, the unnormalised term); with normalise_record the record takes Y_f^T Y_f / m^2
  // too. Scenario keys composite.normalisation, composite.normalise_record.
  double normalisation = 0.0;
  bool normalise_record = false;
  // The least-squares term held off during the start's transient (composite_gate.hpp): gate
  // s_0 [rad/s] (finite, >= 0; 0: off) weights the record's increment and the term by
  // 1 / (1 + (|x_b2| / s_0)^2); settle_time T_s [s] (finite, >= 0; 0: off) forgets the metric's
  // start term over T_s instead of 1 / lambda_f. gate_time T_w [s] (finite, >= 0; 0: the whole
  // run) confines the gate to the start: c1's weight up to T_w, a raised-cosine taper to 1 at
  // 2 T_w, 1 after. Scenario keys composite.gate, composite.settle_time, composite.gate_time.
  double gate = 0.0;
  double settle_time = 0.0;
  double gate_time = 0.0;
};

// Numerical summary of the identifiability record Gram = integral Y_f^T Y_f dt.
struct Identifiability {
  int rank = 0;            // singular values above 1e-8 sigma_max and above 1e-12 (rounding)
  double sigma_min = 0.0;  // smallest singular value of the stacked regressor [N m s^0.5]
  double sigma_max = 0.0;  // largest singular value
  double condition = 0.0;  // sigma_max / sigma_min (inf when sigma_min = 0)
};

// Summary of a Gram matrix (l x l, symmetric positive semidefinite). Allocates; not for the loop.
Identifiability identifiability(const MatrixCRef& gram);

// Box projection of a parameter rate (Ioannou and Sun 1996, sec. 8.5): components that would push
// theta beyond [theta_min, theta_max] from the boundary are set to zero. With a diagonal Gamma1
// this keeps theta_tilde^T Gamma1 theta_tilde non-increasing wherever the unprojected law does,
// when the true theta lies in the box. Real-time safe.
void projectRate(const VectorCRef& theta, const VectorCRef& theta_min, const VectorCRef& theta_max,
                 VectorRef theta_dot) noexcept;

}  // namespace apfc

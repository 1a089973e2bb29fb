// MuJoCo 2.2.2 as a Plant back-end: an independent physics engine for the controllers of apfc.
//
// The plant loads an MJCF (or URDF) file, drives n controlled joints (hinge or slide, named in
// order) with joint torques, advances by an integer number of mj_step of its own timestep per
// control sample (torque held) and reports the ground-truth normal force between a tool and a
// table as the single multiplier lambda_1:
//
//   unilateral (equality empty): the table is a geom; lambda_1 = sum over the MuJoCo contacts
//     between the tool geom and the table geom of the normal component of mj_contactForce [N]
//     (>= 0; 0 without contact). The tool pushing into the table is positive.
//   bilateral (equality = the name of a connect): the plane is a follower body that slides freely
//     in the plane, pinned to the tool body by the connect (models/two_link_bilateral.xml). With
//     F_tool the connect's force on the tool (its three efc_force rows, world frame),
//     lambda_1 = -F_tool . normal [N], signed: the force the tool exerts along `normal`, the world
//     direction from the tool into the table.
//
// For the paper's worktable (Phi = y - y0, J = dy/dq, tau = ... + J^T lambda, eq. 15, 19) both
// equal the paper's lambda when the table lies on the +y side of the tool (normal = +y), which is
// how models/two_link*.xml are built: lambda_d = 6 of the paper presses the tool into the table.
//
// Torques go to MuJoCo motors (one per controlled joint: gear * gain != 0, no dynamics or bias, no
// ctrl or force limits; ctrl = tau / (gear gain)), or, with Actuation::Applied, straight into
// qfrc_applied. Both give tau on the joint exactly; motors are the default because that is how
// MuJoCo models actuation (actuator_force, actuator sensors, and a model that states its inputs).
//
// Lifecycle: the constructor loads, validates and sizes everything and throws on bad input
// (std::runtime_error naming the file, or the option's key). advance() and multipliers() are
// real-time safe (no heap allocation, also none inside MuJoCo; no exceptions; no I/O except
// MuJoCo's own warning print); reset() throws nothing. All report trouble as a Status, with the
// reason in lastError().
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apfc/constraint/constraint.hpp"
#include "apfc/sim/plant.hpp"

// MuJoCo's types (mujoco/mjmodel.h, mjdata.h); the header of this plant does not need them
struct mjModel_;
struct mjData_;
struct mjContact_;

namespace apfc {

struct MujocoPlantOptions {
  enum class Integrator { Euler, Rk4, Implicit };
  enum class Actuation { Motors, Applied };

  // -- model
  std::string model;                // MJCF (or URDF) file; required
  std::vector<std::string> joints;  // controlled joints, in order; empty: every joint driven by a
                                    // motor, in model order
  Actuation actuation = Actuation::Motors;  // motors (MJCF <motor>) or qfrc_applied

  // -- joint dynamics (unset: the model's own <joint damping frictionloss armature>)
  struct JointDynamics {
    std::string joint;          // the controlled joint, by name (a URDF joint of the same name)
    double damping = 0.0;       // dof_damping [N m s/rad or N s/m], >= 0
    double frictionloss = 0.0;  // dof_frictionloss: MuJoCo's dry friction [N m or N], >= 0
  };
  // one entry per controlled joint, in any order (each name a controlled joint, each controlled
  // joint named once); empty: the model's damping and frictionloss
  std::vector<JointDynamics> joint_dynamics;
  // dof_armature of the controlled joints, in their order (n) [kg m^2 or kg], >= 0; empty: the
  // model's. MuJoCo's constants of qpos0 (mj_setConst) are recomputed with it.
  std::vector<double> armature;

  // -- integration (unset: the model's <option>)
  std::optional<double> timestep;          // MuJoCo step [s], > 0; must divide the control period
  std::optional<Integrator> integrator;    // euler (semi-implicit), rk4 or implicit
  std::optional<double> solver_tolerance;  // constraint solver tolerance, > 0
  std::optional<int> solver_iterations;    // constraint solver iterations, >= 1

  // -- tool and table
  std::string tool_geom = "tool";    // the tool geom (on the last link)
  std::string table_geom = "table";  // the table geom (unilateral)
  std::string equality;              // bilateral: the connect pinning the follower; empty: contact
  Eigen::Vector3d normal{0.0, 1.0, 0.0};       // bilateral: unit world direction tool -> table
  Eigen::Vector3d table_shift{0.0, 0.0, 0.0};  // moves the table geom (unilateral) or the follower
                                               // body (bilateral) in the world [m]

  // -- constraint parameters (unset: the model's; applied to the tool-table <pair> if the model
  //    has one, else to both geoms; to the equality in bilateral mode)
  std::optional<std::array<double, 2>> solref;    // (timeconst [s] > 0, dampratio > 0), or both < 0
                                                  // (-stiffness, -damping)
  std::optional<std::array<double, 5>> solimp;    // (dmin, dmax, width [m], midpoint, power),
                                                  // 0 < dmin <= dmax < 1, width >= 0
  std::optional<std::array<double, 3>> friction;  // (sliding, torsional, rolling), >= 0; unilateral
  std::optional<int> condim;                      // 1 (frictionless), 3, 4 or 6; unilateral

  // -- failure checks
  bool check_reachable = true;         // unilateral: throw if the tool can never reach the table
  double contact_loss_timeout = 0.25;  // unilateral: advance() fails after this long [s] without
                                       // a tool-table contact, > 0 (infinity: never)
  double bilateral_tolerance = 1e-6;   // bilateral: reset() fails if the plane is off by more [m]

  // Every violated bound, one "key: what" per entry (empty: valid). Does not open the model.
  std::vector<std::string> violations() const;
};

class MujocoPlant final : public Plant {
 public:
  // Loads options.model and configures the plant. constraint (optional, must outlive the plant):
  // the controller's Phi(q), used by constraintResidual(). Throws std::runtime_error.
  explicit MujocoPlant(const MujocoPlantOptions& options,
                       const HolonomicConstraint* constraint = nullptr);
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  // ---- Plant
  int nq() const override { return n_; }
  int numMultipliers() const override { return 1; }
  // MuJoCo's state to qpos0 with the controlled joints at (q0, qd0); in bilateral mode the
  // follower is moved onto the tool (fails with ProjectionFailed if the tool is off the plane).
  Status reset(double t0, const Vector& q0, const Vector& qd0) override;
  // round(dt / timestep) mj_step with tau held; dt must be a multiple of the timestep
  // (stepsPerPeriod). Fails on a bad dt, MuJoCo's bad-number warnings, full contact or constraint
  // buffers, or (unilateral) a contact loss longer than contact_loss_timeout.
  Status advance(double dt, const VectorCRef& tau) override;
  double time() const override { return t_; }
  const Vector& q() const override { return q_; }
  const Vector& qd() const override { return qd_; }
  // lambda_1 at the current state under tau (mj_forward; the trajectory is not changed).
  Status multipliers(const VectorCRef& tau, VectorRef lambda) override;
  // |Phi(q)|_inf of the constraint given at construction (0 without one).
  double constraintResidual() override;
  long steps() const override { return steps_; }
  std::string name() const override { return "mujoco"; }

  // ---- configuration checks
  // MuJoCo steps per control period; throws std::invalid_argument unless period is a multiple of
  // the timestep (to 1e-9 relative).
  int stepsPerPeriod(double period) const;
  double timestep() const;
  bool bilateral() const { return eq_id_ >= 0; }

  // Reach check of the unilateral table (done by the constructor when check_reachable).
  struct Reach {
    bool checked = false;   // false: not decidable (a slide or free joint in the chain)
    double distance = 0.0;  // from the chain's first joint anchor to the table geom [m]
    double bound = 0.0;     // upper bound of that anchor's distance to any tool point [m]
    bool reachable() const { return !checked || distance <= bound; }
  };
  const Reach& reach() const { return reach_; }

  // ---- contact events (unilateral): every change between contact and no contact of the tool
  // and the table, detected at each MuJoCo step from MuJoCo's contact list (the ground truth, not
  // what the controller sees). Recorded without allocation: the first kMaxContactEvents losses
  // are kept, all are counted. reset() clears them.
  struct ContactLoss {
    double lost_at = 0.0;       // time of the first step without contact [s]
    double regained_at = -1.0;  // time of the first step with contact again [s] (-1: not yet)
  };
  static constexpr int kMaxContactEvents = 64;
  int contactLosses() const { return losses_; }
  // The stored losses (min(contactLosses(), kMaxContactEvents)), in time order.
  std::vector<ContactLoss> contactLossEvents() const {
    return {events_.begin(), events_.begin() + std::min(losses_, kMaxContactEvents)};
  }
  bool inContactAtReset() const { return contact_at_reset_; }
  // Time of the first step in contact after a reset without contact (-1: none or in contact).
  double firstContactTime() const { return first_contact_; }

  // ---- diagnostics
  // Penetration of the tool into the table at the last step or forward pass [m] (unilateral).
  double penetration() const { return penetration_; }
  bool inContact() const { return in_contact_; }
  // Why the last failing call failed ("" after success).
  const char* lastError() const { return error_.data(); }
  const MujocoPlantOptions& options() const { return opt_; }
  // MuJoCo's model and data, for tests and tools (do not change the model's sizes).
  const mjModel_* model() const { return m_.get(); }
  mjData_* data() { return d_.get(); }
  // qpos / qvel addresses of the controlled joints in MuJoCo's arrays (n).
  const std::vector<int>& qposAddress() const { return qadr_; }
  const std::vector<int>& dofAddress() const { return vadr_; }

 private:
  struct ModelDeleter {
    void operator()(mjModel_* m) const noexcept;
  };
  struct DataDeleter {
    void operator()(mjData_* d) const noexcept;
  };

  void configureJoints();
  void configureJointDynamics();
  void configureActuation();
  void configureConstraint();
  void checkReachable();
  void applyTorque(const VectorCRef& tau) noexcept;
  void readState() noexcept;
  bool toolTableContact(const mjContact_& c) const noexcept;
  void scanContacts() noexcept;
  void noteContactChange(double t) noexcept;
  double normalForce() const noexcept;
  void solveFollower(const Eigen::Vector3d& residual) noexcept;  // into delta_
  Status placeFollower() noexcept;
  // Records the reason (printf-style, into a fixed buffer: no allocation) and returns s.
  Status fail(Status s, const char* fmt, double a = 0.0, double b = 0.0) noexcept;
  // A MuJoCo warning that ends the run, newly raised since the last check (or nullptr).
  const char* newFatalWarning() noexcept;

  MujocoPlantOptions opt_;
  const HolonomicConstraint* constraint_;
  std::unique_ptr<ConstraintData> cdata_;
  Vector phi_;
  std::unique_ptr<mjModel_, ModelDeleter> m_;
  std::unique_ptr<mjData_, DataDeleter> d_;
  int n_ = 0;
  std::vector<int> jnt_, qadr_, vadr_;  // controlled joints: id, qpos and dof addresses
  std::vector<int> act_;                // their motor (Motors) or -1
  std::vector<double> act_scale_;       // ctrl = tau * act_scale (1 / (gear gain))
  int tool_geom_ = -1, table_geom_ = -1, tool_body_ = -1;
  int eq_id_ = -1;
  double eq_sign_ = 1.0;                      // +1: the tool body is the connect's body1, -1: body2
  std::vector<int> free_qadr_, free_vadr_;    // follower's hinge/slide joints (bilateral)
  std::vector<double> jac1_, jac2_;           // mj_jac outputs, row-major 3 x nv (bilateral)
  Eigen::MatrixXd jfree_;                     // connect Jacobian on the follower's dofs (3 x nfree)
  Eigen::MatrixXd normal_;                    // jfree^T jfree + 1e-14 I (nfree x nfree)
  Eigen::LDLT<Eigen::MatrixXd> normal_ldlt_;  // its factorisation (nfree)
  Eigen::VectorXd grad_, delta_;              // jfree^T residual, the step (nfree)
  Vector warm_;                               // saved qacc_warmstart (nv)
  Reach reach_;
  Vector q_, qd_;
  double t_ = 0.0;
  long steps_ = 0;
  double last_dt_ = -1.0;
  int last_nsub_ = 0;
  double no_contact_time_ = 0.0;
  double penetration_ = 0.0;
  bool in_contact_ = false;
  int losses_ = 0;
  std::array<ContactLoss, kMaxContactEvents> events_{};
  bool contact_at_reset_ = false;
  bool stepped_contact_ = false;  // contact at the last MuJoCo step (event detection)
  double first_contact_ = -1.0;
  std::array<int, 6> warnings_{};  // counts of MuJoCo's fatal warnings (bad numbers, full buffers)
  std::array<char, 256> error_{};
};

}  // namespace apfc

#include "apfc/mujoco/mujoco_plant.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "mujoco_detail.hpp"

namespace apfc {

using namespace mujoco_detail;

void MujocoPlant::ModelDeleter::operator()(mjModel_* m) const noexcept { mj_deleteModel(m); }
void MujocoPlant::DataDeleter::operator()(mjData_* d) const noexcept { mj_deleteData(d); }

namespace {

[[noreturn]] void configError(const MujocoPlantOptions& o, const std::string& what) {
  throw std::runtime_error("MujocoPlant: " + o.model + ": " + oneLine(what));
}

MujocoPlantOptions validated(const MujocoPlantOptions& o) {
  const auto v = o.violations();
  if (!v.empty()) {
    std::string msg = "MujocoPlant: invalid options:";
    for (size_t i = 0; i < v.size(); ++i) msg += (i ? "; mujoco." : " mujoco.") + v[i];
    throw std::runtime_error(msg);
  }
  return o;
}

}  // namespace

MujocoPlant::MujocoPlant(const MujocoPlantOptions& options, const HolonomicConstraint* constraint)
    : opt_(validated(options)), constraint_(constraint) {
  // load
  char error[1024] = "";
  m_.reset(mj_loadXML(opt_.model.c_str(), nullptr, error, sizeof(error)));
  if (!m_) configError(opt_, std::string("MuJoCo cannot load the model: ") + error);
  mjModel* m = m_.get();

  // integration options
  if (opt_.timestep) m->opt.timestep = *opt_.timestep;
  if (opt_.integrator) {
    switch (*opt_.integrator) {
      case MujocoPlantOptions::Integrator::Euler:
        m->opt.integrator = mjINT_EULER;
        break;
      case MujocoPlantOptions::Integrator::Rk4:
        m->opt.integrator = mjINT_RK4;
        break;
      case MujocoPlantOptions::Integrator::Implicit:
        m->opt.integrator = mjINT_IMPLICIT;
        break;
    }
  }
  if (opt_.solver_tolerance) m->opt.tolerance = *opt_.solver_tolerance;
  if (opt_.solver_iterations) m->opt.iterations = *opt_.solver_iterations;

  configureJoints();
  configureJointDynamics();
  configureActuation();
  configureConstraint();

  d_.reset(mj_makeData(m));
  if (!d_) configError(opt_, "mj_makeData failed");
  if (bilateral()) {
    jac1_.assign(static_cast<size_t>(3 * m->nv), 0.0);
    jac2_.assign(static_cast<size_t>(3 * m->nv), 0.0);
    // the follower's normal equations, sized once (placeFollower runs in reset())
    const int nf = static_cast<int>(free_vadr_.size());
    jfree_.setZero(3, nf);
    normal_.setZero(nf, nf);
    normal_ldlt_ = Eigen::LDLT<Eigen::MatrixXd>(nf);
    grad_.setZero(nf);
    delta_.setZero(nf);
  }
  warm_.setZero(m->nv);
  if (!bilateral() && opt_.check_reachable) checkReachable();

  q_.setZero(n_);
  qd_.setZero(n_);
  if (constraint_ != nullptr) {
    if (constraint_->nq() != n_)
      configError(opt_, "the constraint acts on " + std::to_string(constraint_->nq()) +
                            " joints, the plant controls " + std::to_string(n_));
    cdata_ = constraint_->createData();
    phi_.setZero(constraint_->dim());
  }

  // a valid state: the model's reference configuration
  Vector q0(n_), qd0 = Vector::Zero(n_);
  for (int i = 0; i < n_; ++i) q0[i] = m->qpos0[qadr_[static_cast<size_t>(i)]];
  // (a bilateral plane moved by table_shift does not pass through qpos0: reset() will place it)
  if (reset(0.0, q0, qd0) != Status::Ok && !bilateral())
    configError(opt_, std::string("reset failed: ") + lastError());
  error_[0] = '\0';
}

MujocoPlant::~MujocoPlant() = default;

void MujocoPlant::configureJoints() {
  const mjModel* m = m_.get();
  std::vector<std::string> names = opt_.joints;
  if (names.empty()) {
    // every joint driven by a motor, in model order
    for (int j = 0; j < m->njnt; ++j)
      for (int a = 0; a < m->nu; ++a)
        if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j) {
          names.push_back(objName(m, mjOBJ_JOINT, j));
          break;
        }
    if (names.empty())
      configError(opt_, "no joint is driven by a motor; name the controlled joints (joints)");
  }
  for (const auto& s : names) {
    const int j = mj_name2id(m, mjOBJ_JOINT, s.c_str());
    if (j < 0) configError(opt_, "joints: no joint named '" + s + "'");
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE)
      configError(opt_, "joints: '" + s + "' is not a hinge or slide joint");
    if (std::find(jnt_.begin(), jnt_.end(), j) != jnt_.end())
      configError(opt_, "joints: '" + s + "' is named twice");
    jnt_.push_back(j);
    qadr_.push_back(m->jnt_qposadr[j]);
    vadr_.push_back(m->jnt_dofadr[j]);
  }
  n_ = static_cast<int>(jnt_.size());
}

void MujocoPlant::configureJointDynamics() {
  mjModel* m = m_.get();
  const auto controlled = [&](const std::string& s) {
    for (int i = 0; i < n_; ++i)
      if (objName(m, mjOBJ_JOINT, jnt_[static_cast<size_t>(i)]) == s) return i;
    return -1;
  };
  const auto list = [&] {
    std::string all;
    for (int i = 0; i < n_; ++i)
      all += (i ? ", " : "") + objName(m, mjOBJ_JOINT, jnt_[static_cast<size_t>(i)]);
    return all;
  };
  if (!opt_.joint_dynamics.empty()) {
    // matched by name, both ways: a renamed joint must not leave its MJCF values in place
    std::vector<bool> given(static_cast<size_t>(n_), false);
    for (const auto& jd : opt_.joint_dynamics) {
      const int i = controlled(jd.joint);
      if (i < 0)
        configError(opt_, "joint_dynamics: '" + jd.joint +
                              "' is not a controlled joint of the model (those are: " + list() +
                              ")");
      given[static_cast<size_t>(i)] = true;
      m->dof_damping[vadr_[static_cast<size_t>(i)]] = jd.damping;
      m->dof_frictionloss[vadr_[static_cast<size_t>(i)]] = jd.frictionloss;
    }
    for (int i = 0; i < n_; ++i)
      if (!given[static_cast<size_t>(i)])
        configError(opt_, "joint_dynamics: the controlled joint '" +
                              objName(m, mjOBJ_JOINT, jnt_[static_cast<size_t>(i)]) +
                              "' has no entry (no joint of that name in the robot's URDF chain)");
  }
  if (!opt_.armature.empty()) {
    if (static_cast<int>(opt_.armature.size()) != n_)
      configError(opt_, "armature: expected " + std::to_string(n_) +
                            " entries (one per controlled joint), got " +
                            std::to_string(opt_.armature.size()));
    for (int i = 0; i < n_; ++i)
      m->dof_armature[vadr_[static_cast<size_t>(i)]] = opt_.armature[static_cast<size_t>(i)];
    // the armature enters M(qpos0) and so the constraints' regularisation weights
    // (dof_invweight0, body_invweight0): recomputed as the compiler does
    std::unique_ptr<mjData_, DataDeleter> tmp(mj_makeData(m));
    if (!tmp) configError(opt_, "mj_makeData failed");
    mj_setConst(m, tmp.get());
  }
}

void MujocoPlant::configureActuation() {
  const mjModel* m = m_.get();
  act_.assign(static_cast<size_t>(n_), -1);
  act_scale_.assign(static_cast<size_t>(n_), 1.0);
  if (opt_.actuation == MujocoPlantOptions::Actuation::Applied) return;
  for (int i = 0; i < n_; ++i) {
    const int j = jnt_[static_cast<size_t>(i)];
    const std::string jn = objName(m, mjOBJ_JOINT, j);
    int found = -1;
    for (int a = 0; a < m->nu; ++a) {
      if (m->actuator_trntype[a] != mjTRN_JOINT || m->actuator_trnid[2 * a] != j) continue;
      if (found >= 0) configError(opt_, "joint '" + jn + "' is driven by more than one actuator");
      found = a;
    }
    if (found < 0)
      configError(opt_, "joint '" + jn + "' has no motor (add <motor joint=\"" + jn +
                            "\" gear=\"1\"/> or use actuation: applied)");
    const int a = found;
    const std::string an = objName(m, mjOBJ_ACTUATOR, a);
    if (m->actuator_dyntype[a] != mjDYN_NONE || m->actuator_gaintype[a] != mjGAIN_FIXED ||
        m->actuator_biastype[a] != mjBIAS_NONE)
      configError(opt_, "actuator '" + an + "' is not a plain motor (dynamics, gain or bias type)");
    if (m->actuator_ctrllimited[a] || m->actuator_forcelimited[a])
      configError(opt_, "motor '" + an +
                            "' limits its control or force: the plant must apply tau "
                            "exactly (ctrllimited=\"false\" forcelimited=\"false\")");
    const double k = m->actuator_gear[6 * a] * m->actuator_gainprm[mjNGAIN * a];
    if (!(std::abs(k) > 0.0)) configError(opt_, "motor '" + an + "' has gear * gain = 0");
    act_[static_cast<size_t>(i)] = a;
    act_scale_[static_cast<size_t>(i)] = 1.0 / k;
  }
}

void MujocoPlant::configureConstraint() {
  mjModel* m = m_.get();
  tool_geom_ = mj_name2id(m, mjOBJ_GEOM, opt_.tool_geom.c_str());
  if (tool_geom_ < 0) configError(opt_, "tool_geom: no geom named '" + opt_.tool_geom + "'");
  tool_body_ = m->geom_bodyid[tool_geom_];
  const bool shift = opt_.table_shift.squaredNorm() > 0.0;

  if (opt_.equality.empty()) {
    // ---- unilateral: the tool-table contact
    table_geom_ = mj_name2id(m, mjOBJ_GEOM, opt_.table_geom.c_str());
    if (table_geom_ < 0) configError(opt_, "table_geom: no geom named '" + opt_.table_geom + "'");
    if (shift) {
      if (m->geom_bodyid[table_geom_] != 0)
        configError(opt_, "table_shift: the table geom must belong to the world body");
      for (int k = 0; k < 3; ++k) m->geom_pos[3 * table_geom_ + k] += opt_.table_shift[k];
    }
    int pair = -1;
    for (int p = 0; p < m->npair; ++p) {
      const int g1 = m->pair_geom1[p], g2 = m->pair_geom2[p];
      if ((g1 == tool_geom_ && g2 == table_geom_) || (g1 == table_geom_ && g2 == tool_geom_))
        pair = p;
    }
    if (pair >= 0) {
      if (opt_.solref)
        std::copy(opt_.solref->begin(), opt_.solref->end(), m->pair_solref + mjNREF * pair);
      if (opt_.solimp)
        std::copy(opt_.solimp->begin(), opt_.solimp->end(), m->pair_solimp + mjNIMP * pair);
      if (opt_.friction) {
        // pair friction: tangent1, tangent2, spin, roll1, roll2
        const auto& f = *opt_.friction;
        const double pf[5] = {f[0], f[0], f[1], f[2], f[2]};
        std::copy(pf, pf + 5, m->pair_friction + 5 * pair);
      }
      if (opt_.condim) m->pair_dim[pair] = *opt_.condim;
    } else {
      const int a = tool_geom_, b = table_geom_;
      const bool collide = (m->geom_contype[a] & m->geom_conaffinity[b]) ||
                           (m->geom_contype[b] & m->geom_conaffinity[a]);
      if (!collide)
        configError(opt_,
                    "the tool and table geoms never collide: no <contact><pair> of the two "
                    "and their contype/conaffinity exclude each other");
      for (int g : {a, b}) {
        // the same values on both geoms: MuJoCo's mixing rules then give exactly these
        if (opt_.solref)
          std::copy(opt_.solref->begin(), opt_.solref->end(), m->geom_solref + mjNREF * g);
        if (opt_.solimp)
          std::copy(opt_.solimp->begin(), opt_.solimp->end(), m->geom_solimp + mjNIMP * g);
        if (opt_.friction)
          std::copy(opt_.friction->begin(), opt_.friction->end(), m->geom_friction + 3 * g);
        if (opt_.condim) m->geom_condim[g] = *opt_.condim;
      }
    }
    return;
  }

  // ---- bilateral: the connect between the follower and the tool body
  eq_id_ = mj_name2id(m, mjOBJ_EQUALITY, opt_.equality.c_str());
  if (eq_id_ < 0)
    configError(opt_, "equality: no equality constraint named '" + opt_.equality + "'");
  if (m->eq_type[eq_id_] != mjEQ_CONNECT)
    configError(opt_, "equality: '" + opt_.equality + "' is not a connect");
  if (!m->eq_active[eq_id_]) configError(opt_, "equality: '" + opt_.equality + "' is inactive");
  int follower;
  if (m->eq_obj1id[eq_id_] == tool_body_) {
    eq_sign_ = 1.0;
    follower = m->eq_obj2id[eq_id_];
  } else if (m->eq_obj2id[eq_id_] == tool_body_) {
    eq_sign_ = -1.0;
    follower = m->eq_obj1id[eq_id_];
  } else {
    configError(opt_, "equality: '" + opt_.equality + "' does not involve the tool's body '" +
                          objName(m, mjOBJ_BODY, tool_body_) + "'");
  }
  if (opt_.solref)
    std::copy(opt_.solref->begin(), opt_.solref->end(), m->eq_solref + mjNREF * eq_id_);
  if (opt_.solimp)
    std::copy(opt_.solimp->begin(), opt_.solimp->end(), m->eq_solimp + mjNIMP * eq_id_);
  if (shift) {
    if (m->body_parentid[follower] != 0)
      configError(opt_, "table_shift: the follower body must be a child of the world body");
    for (int k = 0; k < 3; ++k) m->body_pos[3 * follower + k] += opt_.table_shift[k];
    const int table = mj_name2id(m, mjOBJ_GEOM, opt_.table_geom.c_str());
    if (table >= 0 && m->geom_bodyid[table] == 0)
      for (int k = 0; k < 3; ++k) m->geom_pos[3 * table + k] += opt_.table_shift[k];
  }
  // The connect's regularisation R = (1 - d) / d * diagApprox uses the bodies' mean inverse
  // weights body_invweight0 (trn, rot); the nearly massless follower's ~1e6 would make the plane
  // ~1000 times softer than a constraint on the tool alone. The follower's weight is set to 0, so
  // the constraint is as stiff as solref/solimp say for the tool body (docs/mujoco-plant.md).
  m->body_invweight0[2 * follower] = 0.0;
  m->body_invweight0[2 * follower + 1] = 0.0;
  // the follower's own joints (and those of any body between it and the world) carry it
  for (int b = follower; b > 0; b = m->body_parentid[b])
    for (int j = m->body_jntadr[b]; j >= 0 && j < m->body_jntadr[b] + m->body_jntnum[b]; ++j) {
      if (std::find(jnt_.begin(), jnt_.end(), j) != jnt_.end()) continue;
      if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE)
        configError(opt_, "equality: the follower's joint '" + objName(m, mjOBJ_JOINT, j) +
                              "' is not a hinge or slide joint");
      free_qadr_.push_back(m->jnt_qposadr[j]);
      free_vadr_.push_back(m->jnt_dofadr[j]);
    }
  if (free_vadr_.empty())
    configError(opt_, "equality: the follower body '" + objName(m, mjOBJ_BODY, follower) +
                          "' has no joint of its own to slide on the plane");
}

void MujocoPlant::checkReachable() {
  const mjModel* m = m_.get();
  mjData* d = d_.get();
  mj_resetData(m, d);
  mj_kinematics(m, d);
  reach_ = Reach{};

  // joints from the world to the tool, in MuJoCo's order
  std::vector<int> chain;
  for (int b = tool_body_; b > 0; b = m->body_parentid[b])
    for (int k = m->body_jntnum[b] - 1; k >= 0; --k) chain.push_back(m->body_jntadr[b] + k);
  std::reverse(chain.begin(), chain.end());
  for (int j : chain)
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_BALL) return;  // unbounded
  if (m->geom_bodyid[table_geom_] != 0) return;  // a moving table: not decidable here

  // rotations about each anchor keep every distance from it: the triangle inequality along the
  // anchors bounds how far the tool gets from the first one
  const Eigen::Vector3d p_tool = vec3(d->geom_xpos + 3 * tool_geom_);
  const Eigen::Vector3d base = chain.empty() ? p_tool : vec3(d->xanchor + 3 * chain.front());
  double bound = m->geom_rbound[tool_geom_];
  for (size_t k = 0; k + 1 < chain.size(); ++k)
    bound += (vec3(d->xanchor + 3 * chain[k + 1]) - vec3(d->xanchor + 3 * chain[k])).norm();
  if (!chain.empty()) bound += (p_tool - vec3(d->xanchor + 3 * chain.back())).norm();
  for (int p = 0; p < m->npair; ++p)
    if ((m->pair_geom1[p] == tool_geom_ && m->pair_geom2[p] == table_geom_) ||
        (m->pair_geom2[p] == tool_geom_ && m->pair_geom1[p] == table_geom_))
      bound += std::max(0.0, m->pair_margin[p]);
  bound += std::max(0.0, m->geom_margin[tool_geom_]) + std::max(0.0, m->geom_margin[table_geom_]);

  // distance from the base point to the table geom (a lower bound for shapes other than box/plane)
  const Eigen::Vector3d c = vec3(d->geom_xpos + 3 * table_geom_);
  const Eigen::Matrix3d R = mat3(d->geom_xmat + 9 * table_geom_);
  const Eigen::Vector3d local = R.transpose() * (base - c);
  double dist;
  switch (m->geom_type[table_geom_]) {
    case mjGEOM_BOX: {
      const Eigen::Vector3d half = vec3(m->geom_size + 3 * table_geom_);
      dist = (local - local.cwiseMax(-half).cwiseMin(half)).norm();
      break;
    }
    case mjGEOM_PLANE:
      dist = std::max(0.0, local.z());
      break;
    default:
      dist = std::max(0.0, local.norm() - m->geom_rbound[table_geom_]);
      break;
  }
  reach_.checked = true;
  reach_.distance = dist;
  reach_.bound = bound;
  if (!reach_.reachable()) {
    std::ostringstream os;
    os << "the table geom '" << opt_.table_geom << "' is out of the tool's reach: it is " << dist
       << " m from "
       << (chain.empty() ? std::string("the tool")
                         : "joint '" + objName(m, mjOBJ_JOINT, chain.front()) + "'")
       << " and the tool '" << opt_.tool_geom << "' gets at most " << bound
       << " m from it; no contact is possible (check the table's position or table_shift)";
    configError(opt_, os.str());
  }
}

// ---------------------------------------------------------------- run time

}  // namespace apfc

#include "apfc/mujoco/mujoco_plant.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace apfc {

namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// MuJoCo warnings that end a run: bad numbers (MuJoCo then resets its state) and full buffers
constexpr int kFatalWarnings[6] = {mjWARN_CONTACTFULL, mjWARN_CNSTRFULL, mjWARN_BADQPOS,
                                   mjWARN_BADQVEL,     mjWARN_BADQACC,   mjWARN_BADCTRL};
constexpr const char* kFatalWarningText[6] = {"contact buffer full (raise <size nconmax>)",
                                              "constraint buffer full (raise <size njmax>)",
                                              "bad number in qpos",
                                              "bad number in qvel",
                                              "bad number in qacc (MuJoCo reset its state)",
                                              "bad number in ctrl"};

std::string objName(const mjModel* m, int type, int id) {
  const char* s = mj_id2name(m, type, id);
  return s != nullptr ? std::string(s) : "#" + std::to_string(id);
}

Eigen::Vector3d vec3(const mjtNum* p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

// world = R local, with MuJoCo's row-major 3 x 3 xmat
Eigen::Matrix3d mat3(const mjtNum* p) {
  Eigen::Matrix3d R;
  R << p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8];
  return R;
}

}  // namespace

// ---------------------------------------------------------------- options

std::vector<std::string> MujocoPlantOptions::violations() const {
  std::vector<std::string> v;
  auto bad = [&v](const std::string& key, const std::string& what) {
    v.push_back(key + ": " + what);
  };
  if (model.empty()) bad("model", "expected the path of an MJCF or URDF file");
  if (timestep && !(*timestep > 0.0 && std::isfinite(*timestep)))
    bad("timestep", "expected a number > 0, got " + fmt(*timestep));
  if (solver_tolerance && !(*solver_tolerance > 0.0))
    bad("solver_tolerance", "expected a number > 0, got " + fmt(*solver_tolerance));
  if (solver_iterations && *solver_iterations < 1)
    bad("solver_iterations", "expected an integer >= 1, got " + std::to_string(*solver_iterations));
  if (tool_geom.empty()) bad("tool_geom", "expected a geom name");
  if (equality.empty() && table_geom.empty()) bad("table_geom", "expected a geom name");
  if (!normal.allFinite() || std::abs(normal.norm() - 1.0) > 1e-9)
    bad("normal", "expected a unit vector");
  if (!table_shift.allFinite()) bad("table_shift", "expected finite numbers");
  if (solref) {
    const auto& s = *solref;
    const bool standard = s[0] > 0.0 && s[1] > 0.0;
    const bool direct = s[0] < 0.0 && s[1] <= 0.0;
    if (!(standard || direct))
      bad("solref",
          "expected (timeconst > 0, dampratio > 0) or (-stiffness < 0, -damping <= 0), "
          "got (" +
              fmt(s[0]) + ", " + fmt(s[1]) + ")");
  }
  if (solimp) {
    const auto& s = *solimp;
    if (!(s[0] > 0.0 && s[0] <= s[1] && s[1] < 1.0))
      bad("solimp", "expected 0 < dmin <= dmax < 1, got dmin " + fmt(s[0]) + ", dmax " + fmt(s[1]));
    if (!(s[2] >= 0.0)) bad("solimp", "expected width >= 0, got " + fmt(s[2]));
    if (!(s[3] > 0.0 && s[3] < 1.0)) bad("solimp", "expected 0 < midpoint < 1, got " + fmt(s[3]));
    if (!(s[4] >= 1.0)) bad("solimp", "expected power >= 1, got " + fmt(s[4]));
  }
  if (friction)
    for (double f : *friction)
      if (!(f >= 0.0 && std::isfinite(f))) bad("friction", "expected numbers >= 0, got " + fmt(f));
  if (condim && !(*condim == 1 || *condim == 3 || *condim == 4 || *condim == 6))
    bad("condim", "expected 1, 3, 4 or 6, got " + std::to_string(*condim));
  if (!equality.empty() && (friction || condim))
    bad(friction ? "friction" : "condim",
        "applies to the unilateral contact only (equality is set)");
  if (!(contact_loss_timeout > 0.0))
    bad("contact_loss_timeout", "expected a number > 0 (inf: never)");
  if (!(bilateral_tolerance > 0.0)) bad("bilateral_tolerance", "expected a number > 0");
  for (const auto& s : sensor.violations()) v.push_back(s);
  return v;
}

// ---------------------------------------------------------------- construction

void MujocoPlant::ModelDeleter::operator()(mjModel_* m) const noexcept { mj_deleteModel(m); }
void MujocoPlant::DataDeleter::operator()(mjData_* d) const noexcept { mj_deleteData(d); }

namespace {

[[noreturn]] void configError(const MujocoPlantOptions& o, const std::string& what) {
  throw std::runtime_error("MujocoPlant: " + o.model + ": " + what);
}

MujocoPlantOptions validated(const MujocoPlantOptions& o) {
  const auto v = o.violations();
  if (!v.empty()) {
    std::string msg = "MujocoPlant: invalid options:";
    for (const auto& s : v) msg += "\n  mujoco." + s;
    throw std::runtime_error(msg);
  }
  return o;
}

}  // namespace

MujocoPlant::MujocoPlant(const MujocoPlantOptions& options, const HolonomicConstraint* constraint)
    : opt_(validated(options)), constraint_(constraint), sensor_(1, JointSensorParams{}) {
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
  configureActuation();
  configureConstraint();

  d_.reset(mj_makeData(m));
  if (!d_) configError(opt_, "mj_makeData failed");
  if (bilateral()) {
    jac1_.assign(static_cast<size_t>(3 * m->nv), 0.0);
    jac2_.assign(static_cast<size_t>(3 * m->nv), 0.0);
    jfree_.setZero(3, static_cast<int>(free_vadr_.size()));
  }
  warm_.setZero(m->nv);
  if (!bilateral() && opt_.check_reachable) checkReachable();

  sensor_ = JointSensor(n_, opt_.sensor);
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

Status MujocoPlant::fail(Status s, const char* format, double a, double b) noexcept {
  std::snprintf(error_.data(), error_.size(), format, a, b);
  return s;
}

const char* MujocoPlant::newFatalWarning() noexcept {
  const mjData* d = d_.get();
  const char* what = nullptr;
  for (size_t k = 0; k < warnings_.size(); ++k) {
    const int count = d->warning[kFatalWarnings[k]].number;
    if (count != warnings_[k] && what == nullptr) what = kFatalWarningText[k];
    warnings_[k] = count;
  }
  return what;
}

int MujocoPlant::stepsPerPeriod(double period) const {
  const double ratio = period / m_->opt.timestep;
  const long k = std::lround(ratio);
  if (!(period > 0.0) || k < 1 || std::abs(ratio - static_cast<double>(k)) > 1e-9 * ratio)
    throw std::invalid_argument("MujocoPlant: the control period " + fmt(period) +
                                " s is not a multiple of the MuJoCo timestep " +
                                fmt(m_->opt.timestep) + " s (mujoco.timestep)");
  return static_cast<int>(k);
}

double MujocoPlant::timestep() const { return m_->opt.timestep; }

void MujocoPlant::applyTorque(const VectorCRef& tau) noexcept {
  mjData* d = d_.get();
  for (int i = 0; i < n_; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (act_[k] >= 0)
      d->ctrl[act_[k]] = tau[i] * act_scale_[k];
    else
      d->qfrc_applied[vadr_[k]] = tau[i];
  }
}

void MujocoPlant::readState() noexcept {
  const mjData* d = d_.get();
  for (int i = 0; i < n_; ++i) {
    q_[i] = d->qpos[qadr_[static_cast<size_t>(i)]];
    qd_[i] = d->qvel[vadr_[static_cast<size_t>(i)]];
  }
}

void MujocoPlant::scanContacts() noexcept {
  const mjData* d = d_.get();
  in_contact_ = false;
  penetration_ = 0.0;
  if (bilateral()) return;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool ours = (c.geom1 == tool_geom_ && c.geom2 == table_geom_) ||
                      (c.geom1 == table_geom_ && c.geom2 == tool_geom_);
    if (!ours || c.exclude != 0 || c.efc_address < 0) continue;
    in_contact_ = true;
    penetration_ = std::max(penetration_, -c.dist);
  }
}

double MujocoPlant::normalForce() const noexcept {
  const mjModel* m = m_.get();
  const mjData* d = d_.get();
  if (!bilateral()) {
    // sum of the normal components over the tool-table contacts (contact frame: normal first)
    double f = 0.0;
    mjtNum res[6];
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      const bool ours = (c.geom1 == tool_geom_ && c.geom2 == table_geom_) ||
                        (c.geom1 == table_geom_ && c.geom2 == tool_geom_);
      if (!ours || c.exclude != 0 || c.efc_address < 0) continue;
      mj_contactForce(m, d, i, res);
      f += res[0];
    }
    return f;
  }
  // the connect's three rows (world x, y, z of point1 - point2): force +f on body1, -f on body2
  for (int i = 0; i + 2 < d->nefc; ++i)
    if (d->efc_type[i] == mjCNSTR_EQUALITY && d->efc_id[i] == eq_id_) {
      const Eigen::Vector3d f_tool = eq_sign_ * vec3(d->efc_force + i);
      return -f_tool.dot(opt_.normal);
    }
  return 0.0;
}

Status MujocoPlant::placeFollower() noexcept {
  // Gauss-Newton on the connect residual r = p1 - p2 over the follower's joints, then its
  // velocity so that the connect's rate vanishes: the tool's motion in the plane is followed
  const mjModel* m = m_.get();
  mjData* d = d_.get();
  const mjtNum* data = m->eq_data + mjNEQDATA * eq_id_;
  const int b1 = m->eq_obj1id[eq_id_], b2 = m->eq_obj2id[eq_id_];
  const int nf = static_cast<int>(free_vadr_.size());
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (int it = 0; it < 20; ++it) {
    mj_kinematics(m, d);
    mj_comPos(m, d);
    const Eigen::Vector3d p1 = vec3(d->xpos + 3 * b1) + mat3(d->xmat + 9 * b1) * vec3(data);
    const Eigen::Vector3d p2 = vec3(d->xpos + 3 * b2) + mat3(d->xmat + 9 * b2) * vec3(data + 3);
    r = p1 - p2;
    mj_jac(m, d, jac1_.data(), nullptr, p1.data(), b1);
    mj_jac(m, d, jac2_.data(), nullptr, p2.data(), b2);
    for (int k = 0; k < nf; ++k)
      for (int row = 0; row < 3; ++row)
        jfree_(row, k) =
            jac1_[static_cast<size_t>(row * m->nv + free_vadr_[static_cast<size_t>(k)])] -
            jac2_[static_cast<size_t>(row * m->nv + free_vadr_[static_cast<size_t>(k)])];
    if (it > 0 && (jfree_.transpose() * r).norm() < 1e-15) break;
    Eigen::MatrixXd H = jfree_.transpose() * jfree_;
    H.diagonal().array() += 1e-14;
    const Eigen::VectorXd dx = -H.ldlt().solve(jfree_.transpose() * r);
    for (int k = 0; k < nf; ++k) d->qpos[free_qadr_[static_cast<size_t>(k)]] += dx[k];
  }
  if (!(r.norm() <= opt_.bilateral_tolerance))
    return fail(Status::ProjectionFailed,
                "bilateral: the tool is %.3g m off the plane at reset (tolerance %.3g m): start "
                "on the constraint, or move the plane with table_shift",
                r.norm(), opt_.bilateral_tolerance);
  // connect rate J qvel = 0 with the controlled joints' velocity given
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int row = 0; row < 3; ++row)
    for (int k = 0; k < m->nv; ++k)
      v[row] += (jac1_[static_cast<size_t>(row * m->nv + k)] -
                 jac2_[static_cast<size_t>(row * m->nv + k)]) *
                d->qvel[k];
  Eigen::MatrixXd H = jfree_.transpose() * jfree_;
  H.diagonal().array() += 1e-14;
  const Eigen::VectorXd dv = -H.ldlt().solve(jfree_.transpose() * v);
  for (int k = 0; k < nf; ++k) d->qvel[free_vadr_[static_cast<size_t>(k)]] += dv[k];
  return Status::Ok;
}

Status MujocoPlant::reset(double t0, const Vector& q0, const Vector& qd0) {
  // no exceptions; trouble as a Status with lastError()
  error_[0] = '\0';
  if (q0.size() != n_ || qd0.size() != n_)
    return fail(Status::NonFinite, "reset: expected q0 and qd0 of size %.0f", n_);
  if (!q0.allFinite() || !qd0.allFinite() || !std::isfinite(t0))
    return fail(Status::NonFinite, "reset: non-finite initial state");
  const mjModel* m = m_.get();
  mjData* d = d_.get();
  mj_resetData(m, d);
  d->time = t0;
  for (int i = 0; i < n_; ++i) {
    d->qpos[qadr_[static_cast<size_t>(i)]] = q0[i];
    d->qvel[vadr_[static_cast<size_t>(i)]] = qd0[i];
  }
  Status s = Status::Ok;
  if (bilateral()) s = placeFollower();
  mj_forward(m, d);
  readState();
  scanContacts();
  sensor_.reset(q_, qd_);
  t_ = t0;
  steps_ = 0;
  last_dt_ = -1.0;
  last_nsub_ = 0;
  no_contact_time_ = 0.0;
  losses_ = 0;
  contact_at_reset_ = in_contact_;
  stepped_contact_ = in_contact_;
  first_contact_ = -1.0;
  newFatalWarning();
  return s;
}

void MujocoPlant::noteContactChange(double t) noexcept {
  // against the state of the previous step (multipliers() rescans contacts for logging, so
  // in_contact_ itself is not the previous step's)
  const bool was = stepped_contact_;
  stepped_contact_ = in_contact_;
  if (was == in_contact_) return;
  if (!in_contact_) {
    // contact lost: a new event
    if (losses_ < kMaxContactEvents) events_[static_cast<size_t>(losses_)] = ContactLoss{t, -1.0};
    ++losses_;
  } else if (losses_ > 0) {
    // regained after a loss
    if (losses_ <= kMaxContactEvents) events_[static_cast<size_t>(losses_ - 1)].regained_at = t;
  } else if (first_contact_ < 0.0) {
    // the first contact of a run that started without one
    first_contact_ = t;
  }
}

Status MujocoPlant::advance(double dt, const VectorCRef& tau) {
  // real-time safe: no allocation, no exceptions, no I/O (MuJoCo prints its own warnings)
  error_[0] = '\0';
  if (tau.size() != n_ || !tau.allFinite())
    return fail(Status::NonFinite, "advance: torque of wrong size or not finite");
  const mjModel* m = m_.get();
  mjData* d = d_.get();
  const double h = m->opt.timestep;
  if (dt != last_dt_) {
    const double ratio = dt / h;
    const long k = std::lround(ratio);
    if (!(dt > 0.0) || k < 1 || std::abs(ratio - static_cast<double>(k)) > 1e-9 * ratio)
      return fail(Status::StepTooSmall,
                  "advance: the period %.9g s is not a multiple of the MuJoCo timestep %.9g s", dt,
                  h);
    last_dt_ = dt;
    last_nsub_ = static_cast<int>(k);
  }
  applyTorque(tau);
  for (int k = 0; k < last_nsub_; ++k) {
    mj_step(m, d);
    ++steps_;
    // MuJoCo's bad numbers or full buffers end the run
    if (const char* what = newFatalWarning()) {
      readState();
      std::snprintf(error_.data(), error_.size(), "MuJoCo at t = %.6f s: %s", d->time, what);
      return Status::NonFinite;
    }
    // the contact-loss policy: no tool-table contact for longer than the timeout
    if (!bilateral()) {
      scanContacts();
      noteContactChange(d->time);
      no_contact_time_ = in_contact_ ? 0.0 : no_contact_time_ + h;
      if (no_contact_time_ > opt_.contact_loss_timeout) {
        readState();
        return fail(Status::Diverged,
                    "no contact between the tool and the table for %.3g s (at t = %.6f s): the "
                    "tool left the table or never reached it",
                    no_contact_time_, d->time);
      }
    }
  }
  readState();
  t_ += dt;
  sensor_.sample(q_, qd_, dt);
  return Status::Ok;
}

Status MujocoPlant::multipliers(const VectorCRef& tau, VectorRef lambda) {
  // real-time safe; the forward pass at the current state leaves the trajectory unchanged (the
  // solver's warm start is kept)
  error_[0] = '\0';
  if (tau.size() != n_ || lambda.size() != 1 || !tau.allFinite())
    return fail(Status::NonFinite, "multipliers: wrong sizes or non-finite torque");
  const mjModel* m = m_.get();
  mjData* d = d_.get();
  for (int k = 0; k < m->nv; ++k) warm_[k] = d->qacc_warmstart[k];
  applyTorque(tau);
  mj_forward(m, d);
  for (int k = 0; k < m->nv; ++k) d->qacc_warmstart[k] = warm_[k];
  scanContacts();
  lambda[0] = normalForce();
  if (!std::isfinite(lambda[0])) return fail(Status::NonFinite, "multipliers: non-finite force");
  return Status::Ok;
}

double MujocoPlant::constraintResidual() {
  if (constraint_ == nullptr) return 0.0;
  constraint_->phi(q_, *cdata_, phi_);
  return phi_.cwiseAbs().maxCoeff();
}

}  // namespace apfc

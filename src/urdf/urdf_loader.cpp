#include "apfc/urdf/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace apfc::urdf {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string quoted(const std::string& kind, const std::string& name) {
  return kind + " '" + name + "'";
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& s : names) out += (out.empty() ? "" : ", ") + s;
  return out;
}

rbd::Pose toPose(const ::urdf::Pose& pose) {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
  pose.rotation.getQuaternion(x, y, z, w);
  rbd::Pose out;
  out.R = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  out.p << pose.position.x, pose.position.y, pose.position.z;
  return out;
}

rbd::Pose compose(const rbd::Pose& a, const rbd::Pose& b) {
  rbd::Pose out;
  out.R = a.R * b.R;
  out.p = a.R * b.p + a.p;
  return out;
}

bool isMoving(const ::urdf::Joint& joint) { return joint.type != ::urdf::Joint::FIXED; }

// Builds the chain: the walk from base to tip, the checks and the merging of welded links.
class Builder {
 public:
  Builder(const std::string& file, ::urdf::ModelInterfaceSharedPtr model)
      : file_(file), model_(std::move(model)) {}

  rbd::Chain build(const std::string& base_name, const std::string& tip_name,
                   const rbd::Pose& tip_offset) {
    checkTree();
    ::urdf::LinkConstSharedPtr base = base_name.empty() ? model_->getRoot() : find(base_name);
    if (!base) fail("robot", "no root link");
    ::urdf::LinkConstSharedPtr tip = tip_name.empty() ? singleLeaf(base) : find(tip_name);
    const std::vector<::urdf::LinkConstSharedPtr> path = pathBetween(base, tip);
    for (const auto& link : path) on_path_.insert(link->name);

    // walk outward: fixed joints fold into the running pose, moving joints start a body
    std::vector<rbd::Joint> joints;
    std::vector<rbd::Body> bodies;
    rbd::Pose X_owner_link;  // pose of the current link in the current body (or the base)
    weld(*base, X_owner_link, nullptr);
    for (std::size_t k = 1; k < path.size(); ++k) {
      const ::urdf::Link& link = *path[k];
      const ::urdf::Joint& joint = *link.parent_joint;
      const rbd::Pose X_parent_joint = toPose(joint.parent_to_joint_origin_transform);
      if (!isMoving(joint)) {
        X_owner_link = compose(X_owner_link, X_parent_joint);
        weld(link, X_owner_link, bodies.empty() ? nullptr : &bodies.back());
        continue;
      }
      joints.push_back(makeJoint(joint, compose(X_owner_link, X_parent_joint)));
      rbd::Body body;
      body.name = link.name;
      bodies.push_back(body);
      X_owner_link = rbd::Pose();
      weld(link, X_owner_link, &bodies.back());
    }
    if (joints.empty()) {
      fail(quoted("link", tip->name),
           "no moving joint between base link '" + base->name + "' and this tip link");
    }
    return rbd::Chain(std::move(joints), std::move(bodies), compose(X_owner_link, tip_offset),
                      base->name, tip->name);
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw std::runtime_error(file_ + ": " + where + ": " + what);
  }

  // Every link the child of at most one joint, and no link its own ancestor: the walks below
  // assume a tree (a kinematic loop would make them run forever).
  void checkTree() const {
    std::map<std::string, std::string> parent_joint_of;
    for (const auto& [name, joint] : model_->joints_) {
      const auto [it, fresh] = parent_joint_of.emplace(joint->child_link_name, name);
      if (!fresh) {
        fail(quoted("link", joint->child_link_name),
             "child of two joints ('" + it->second + "' and '" + name +
                 "'): a kinematic loop; expected a tree (each link with at most one parent)");
      }
    }
    for (const auto& [name, link] : model_->links_) {
      std::size_t depth = 0;
      for (auto up = link->getParent(); up; up = up->getParent()) {
        if (++depth > model_->links_.size() || up->name == name) {
          fail(quoted("link", name),
               "is its own ancestor: a kinematic loop; expected a tree of links");
        }
      }
    }
  }

  ::urdf::LinkConstSharedPtr find(const std::string& name) const {
    ::urdf::LinkConstSharedPtr link = model_->getLink(name);
    if (!link) fail(quoted("link", name), "no such link in the file");
    return link;
  }

  bool subtreeMoves(const ::urdf::Link& link) const {
    for (const auto& joint : link.child_joints) {
      if (isMoving(*joint)) return true;
    }
    for (const auto& child : link.child_links) {
      if (subtreeMoves(*child)) return true;
    }
    return false;
  }

  // The tip when none is given: follow the only sub-chain with moving joints, then the only child.
  ::urdf::LinkConstSharedPtr singleLeaf(::urdf::LinkConstSharedPtr link) const {
    while (!link->child_links.empty()) {
      std::vector<std::string> moving;
      ::urdf::LinkConstSharedPtr next;
      for (std::size_t c = 0; c < link->child_links.size(); ++c) {
        const auto& child = link->child_links[c];
        if (isMoving(*child->parent_joint) || subtreeMoves(*child)) {
          moving.push_back(child->name);
          next = child;
        }
      }
      if (moving.size() > 1) {
        fail(quoted("link", link->name),
             "branches into " + std::to_string(moving.size()) + " sub-chains with moving joints (" +
                 joinNames(moving) + "): not a serial chain; give the tip link");
      }
      if (moving.empty()) {
        if (link->child_links.size() > 1) {
          std::vector<std::string> leaves;
          for (const auto& child : link->child_links) leaves.push_back(child->name);
          fail(quoted("link", link->name),
               "several fixed child links (" + joinNames(leaves) + "): give the tip link");
        }
        next = link->child_links.front();
      }
      link = next;
    }
    return link;
  }

  // Links from base to tip, both included.
  std::vector<::urdf::LinkConstSharedPtr> pathBetween(const ::urdf::LinkConstSharedPtr& base,
                                                      const ::urdf::LinkConstSharedPtr& tip) const {
    std::vector<::urdf::LinkConstSharedPtr> reversed;
    ::urdf::LinkConstSharedPtr link = tip;
    while (link && link->name != base->name) {
      reversed.push_back(link);
      link = link->getParent();
    }
    if (!link) fail(quoted("link", tip->name), "not below the base link '" + base->name + "'");
    reversed.push_back(link);
    return {reversed.rbegin(), reversed.rend()};
  }

  rbd::Joint makeJoint(const ::urdf::Joint& joint, const rbd::Pose& placement) const {
    rbd::Joint out;
    out.name = joint.name;
    out.placement = placement;
    switch (joint.type) {
      case ::urdf::Joint::REVOLUTE:
      case ::urdf::Joint::CONTINUOUS:
        out.type = rbd::JointType::Revolute;
        break;
      case ::urdf::Joint::PRISMATIC:
        out.type = rbd::JointType::Prismatic;
        break;
      case ::urdf::Joint::FLOATING:
        fail(quoted("joint", joint.name),
             "unsupported joint type 'floating' (expected revolute, continuous, prismatic or "
             "fixed)");
      case ::urdf::Joint::PLANAR:
        fail(quoted("joint", joint.name),
             "unsupported joint type 'planar' (expected revolute, continuous, prismatic or "
             "fixed)");
      default:
        fail(quoted("joint", joint.name),
             "unknown joint type (expected revolute, continuous, prismatic or fixed)");
    }
    out.axis << joint.axis.x, joint.axis.y, joint.axis.z;
    if (!(out.axis.norm() > 0.0)) fail(quoted("joint", joint.name), "axis must be nonzero");
    if (joint.limits) {
      if (joint.type != ::urdf::Joint::CONTINUOUS) {
        out.lower = joint.limits->lower;
        out.upper = joint.limits->upper;
      }
      out.effort = joint.limits->effort > 0.0 ? joint.limits->effort : kInf;
      out.velocity = joint.limits->velocity > 0.0 ? joint.limits->velocity : kInf;
    }
    if (!(out.lower <= out.upper)) {
      fail(quoted("joint", joint.name), "limit lower must not exceed upper");
    }
    if (joint.dynamics) {
      out.damping = joint.dynamics->damping;
      out.friction = joint.dynamics->friction;
      if (!(out.damping >= 0.0) || !(out.friction >= 0.0)) {
        fail(quoted("joint", joint.name), "dynamics damping and friction must be >= 0");
      }
    }
    return out;
  }

  // The checked body of a link's <inertial> in the link frame (zero body without one).
  rbd::Body linkBody(const ::urdf::Link& link) const {
    rbd::Body body;
    body.name = link.name;
    if (!link.inertial) return body;
    const ::urdf::Inertial& in = *link.inertial;
    const std::string where = quoted("link", link.name);
    if (!(in.mass > 0.0) || !std::isfinite(in.mass)) {
      std::ostringstream os;
      os << "inertial mass must be positive, got " << in.mass;
      fail(where, os.str());
    }
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite()) fail(where, "inertia must be finite");
    const Eigen::Vector3d moments =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
    const double slack = 1e-9 * std::abs(moments.sum());
    std::ostringstream values;
    values << moments(0) << ", " << moments(1) << ", " << moments(2);
    if (!(moments(0) > 0.0)) {
      fail(where, "inertia must be positive definite, got principal moments " + values.str());
    }
    if (moments(2) > moments(0) + moments(1) + slack) {
      fail(where, "principal moments of inertia " + values.str() +
                      " violate the triangle inequality (each at most the sum of the others)");
    }
    const rbd::Pose X_link_com = toPose(in.origin);
    body.mass = in.mass;
    body.com = X_link_com.p;
    body.inertia = X_link_com.R * I * X_link_com.R.transpose();
    return body;
  }

  // Adds link's inertia (at X_owner_link in the owner) to owner (nullptr: the ground), then does
  // the same for the links welded to it through fixed joints off the path.
  void weld(const ::urdf::Link& link, const rbd::Pose& X_owner_link, rbd::Body* owner) const {
    const rbd::Body body = linkBody(link);
    if (owner != nullptr && body.mass > 0.0) {
      *owner = rbd::mergeBodies(*owner, rbd::transformBody(body, X_owner_link));
    }
    for (const auto& child : link.child_links) {
      const ::urdf::Joint& joint = *child->parent_joint;
      if (on_path_.count(child->name) > 0 || isMoving(joint)) continue;
      weld(*child, compose(X_owner_link, toPose(joint.parent_to_joint_origin_transform)), owner);
    }
  }

  std::string file_;
  ::urdf::ModelInterfaceSharedPtr model_;
  std::set<std::string> on_path_;
};

// urdfdom's messages (console_bridge), collected during one parse and folded into one line.
class CollectMessages : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  std::string folded() const {
    std::string out;
    for (char c : text_) {
      const bool space = c == '\n' || c == '\r' || c == '\t';
      if (space && (out.empty() || out.back() == ' ')) continue;
      out += space ? ' ' : c;
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    return out;
  }

 private:
  std::string text_;
};

// The byte offset of the first NUL or malformed UTF-8 sequence, or npos. TinyXML 2.6 trusts a
// UTF-8 lead byte and reads past the end of a text cut inside a sequence (found by fuzz_urdf), so
// such text never reaches it.
std::size_t badText(const std::string& t) {
  std::size_t i = 0;
  while (i < t.size()) {
    const auto c = static_cast<unsigned char>(t[i]);
    std::size_t len = c < 0x80           ? 1
                      : (c >> 5) == 0x6  ? 2
                      : (c >> 4) == 0xE  ? 3
                      : (c >> 3) == 0x1E ? 4
                                         : 0;
    if (c == 0 || len == 0 || i + len > t.size()) return i;
    for (std::size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(t[i + k]) >> 6) != 0x2) return i;
    i += len;
  }
  return std::string::npos;
}

::urdf::ModelInterfaceSharedPtr parseQuietly(const std::string& name, const std::string& text) {
  // console_bridge's handler is process-wide: one parse at a time
  static std::mutex parsing;
  std::lock_guard<std::mutex> lock(parsing);
  CollectMessages messages;
  console_bridge::useOutputHandler(&messages);
  ::urdf::ModelInterfaceSharedPtr model;
  try {
    model = ::urdf::parseURDF(text);
  } catch (const std::exception& e) {
    messages.log(e.what(), console_bridge::CONSOLE_BRIDGE_LOG_ERROR, nullptr, 0);
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    const std::string why = messages.folded();
    throw std::runtime_error(name + ": robot: not a parseable URDF document (urdfdom: " +
                             (why.empty() ? std::string("rejected it") : why) + ")");
  }
  return model;
}

}  // namespace

rbd::Chain loadChainFromUrdfText(const std::string& text, const std::string& name,
                                 const std::string& base, const std::string& tip,
                                 const rbd::Pose& tip_offset) {
  if (text.size() > kMaxUrdfBytes) {
    throw std::runtime_error(name + ": file: larger than the URDF size limit of " +
                             std::to_string(kMaxUrdfBytes) + " bytes");
  }
  if (const std::size_t at = badText(text); at != std::string::npos) {
    throw std::runtime_error(name + ": file: not UTF-8 text (a NUL or malformed sequence at byte " +
                             std::to_string(at) + ")");
  }
  // urdfdom links hold their children by shared_ptr: a link made its own child (a loop in the
  // file) would leak the model; the links' child lists are cleared once the chain is built or
  // refused (found by fuzz_urdf)
  struct BreakCycles {
    ::urdf::ModelInterfaceSharedPtr model;
    ~BreakCycles() {
      for (auto& entry : model->links_) {
        entry.second->child_links.clear();
        entry.second->child_joints.clear();
      }
    }
  } guard{parseQuietly(name, text)};
  return Builder(name, guard.model).build(base, tip, tip_offset);
}

rbd::Chain loadChainFromUrdf(const std::string& file, const std::string& base,
                             const std::string& tip, const rbd::Pose& tip_offset) {
  std::ifstream in(file, std::ios::binary);
  if (!in.good()) throw std::runtime_error(file + ": file: cannot be opened for reading");
  // read at most one byte past the limit: an endless stream (/dev/zero) stops there
  std::string text(kMaxUrdfBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw std::runtime_error(file + ": file: read error");
  return loadChainFromUrdfText(text, file, base, tip, tip_offset);
}

}  // namespace apfc::urdf

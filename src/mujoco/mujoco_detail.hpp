// Helpers shared by the MuJoCo plant's sources (private to src/mujoco).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cmath>
#include <sstream>
#include <string>

namespace apfc::mujoco_detail {

inline std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// MuJoCo warnings that end a run: bad numbers (MuJoCo then resets its state) and full buffers
inline constexpr int kFatalWarnings[6] = {mjWARN_CONTACTFULL, mjWARN_CNSTRFULL, mjWARN_BADQPOS,
                                          mjWARN_BADQVEL,     mjWARN_BADQACC,   mjWARN_BADCTRL};
inline constexpr const char* kFatalWarningText[6] = {"contact buffer full (raise <size nconmax>)",
                                                     "constraint buffer full (raise <size njmax>)",
                                                     "bad number in qpos",
                                                     "bad number in qvel",
                                                     "bad number in qacc (MuJoCo reset its state)",
                                                     "bad number in ctrl"};

inline std::string objName(const mjModel* m, int type, int id) {
  const char* s = mj_id2name(m, type, id);
  return s != nullptr ? std::string(s) : "#" + std::to_string(id);
}

inline Eigen::Vector3d vec3(const mjtNum* p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

// world = R local, with MuJoCo's row-major 3 x 3 xmat
inline Eigen::Matrix3d mat3(const mjtNum* p) {
  Eigen::Matrix3d R;
  R << p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8];
  return R;
}

// One line: MuJoCo's multi-line messages (model load errors) with their newlines as "; ".
inline std::string oneLine(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\n' || c == '\r') {
      while (!out.empty() && out.back() == ' ') out.pop_back();
      if (!out.empty() && out.back() != ';' && out.back() != ':') out += ';';
      if (!out.empty()) out += ' ';
    } else if (!(c == ' ' && !out.empty() && out.back() == ' ')) {
      out += c;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

// MuJoCo steps per period of a plant of step h: the integer k with period = k h (to 1e-9
// relative), or 0 when there is none. The one period check of construction and advance().
inline long stepsIn(double period, double h) noexcept {
  const double ratio = period / h;
  if (!(period > 0.0) || !(h > 0.0) || !(ratio < 1e15)) return 0;
  const long k = std::lround(ratio);
  if (k < 1 || std::abs(ratio - static_cast<double>(k)) > 1e-9 * ratio) return 0;
  return k;
}

}  // namespace apfc::mujoco_detail

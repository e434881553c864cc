// Number and vector formatting shared by the text dump, JSON dump and diff.
#pragma once

#include <cstdio>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspdb::schema::fmt {

// Fixed precision that never prints "-0.000".
inline std::string Fixed(double v, int decimals = 6) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s(buf);
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

template <typename Vec>
std::string Tuple(const Vec& v, int decimals = 6) {
  std::string s = "(";
  for (int i = 0; i < v.size(); ++i) s += (i ? " " : "") + Fixed(double(v[i]), decimals);
  return s + ")";
}

// A rigid pose as translation and rotation vector (axis * angle, degrees):
// short, and equal poses print equally.
inline std::string Pose(const Eigen::Isometry3d& X) {
  const Eigen::AngleAxisd aa(X.linear());
  Eigen::Vector3d axis = aa.axis();
  // At a half turn +axis and -axis are the same rotation, and which one the
  // conversion returns hangs on the last bit: print the one whose first
  // clearly non-zero component is positive.
  if (aa.angle() > M_PI - 1e-6) {
    for (int k = 0; k < 3; ++k) {
      if (std::abs(axis[k]) > 1e-6) {
        if (axis[k] < 0) axis = -axis;
        break;
      }
    }
  }
  const Eigen::Vector3d rot = axis * aa.angle() * 180.0 / M_PI;
  return "t=" + Tuple(X.translation()) + " rot_deg=" + Tuple(rot, 3);
}

// Shortest text that reads back to the same double, for JSON.
inline std::string Exact(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

inline constexpr double kRadToDeg = 180.0 / M_PI;

}  // namespace graspdb::schema::fmt

// Behaviour of the artifact value types: names, keys, derived geometry.
#include "graspdb/schema/types.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "graspdb/schema/enum_names.h"

namespace graspdb {
namespace {

const std::pair<PrimitiveType, const char*> kPrimitiveTypeNames[] = {
    {PrimitiveType::kPlane, "plane"},
    {PrimitiveType::kCylinder, "cylinder"},
    {PrimitiveType::kSphere, "sphere"},
};
const std::pair<SymmetryKind, const char*> kSymmetryKindNames[] = {
    {SymmetryKind::kContinuousRotation, "continuous"},
    {SymmetryKind::kDiscreteRotation, "discrete"},
};
const std::pair<GraspKind, const char*> kGraspKindNames[] = {
    {GraspKind::kCylinderSide, "cylinder_side"},
    {GraspKind::kCylinderEnd, "cylinder_end"},
    {GraspKind::kSphere, "sphere"},
    {GraspKind::kPlanePair, "plane_pair"},
};

// Fixed-precision number that never prints "-0".
std::string Fixed(double v, int decimals, bool sign) {
  char buf[64];
  std::snprintf(buf, sizeof buf, sign ? "%+.*f" : "%.*f", decimals, v);
  std::string s(buf);
  const bool all_zero = s.find_first_not_of("+-0.") == std::string::npos;
  if (all_zero) {
    if (s[0] == '-') s[0] = '+';
    if (!sign && s[0] == '+') s.erase(0, 1);
  }
  return s;
}

constexpr double kRadToDeg = 180.0 / M_PI;

}  // namespace

const char* PrimitiveTypeToString(PrimitiveType type) { return EnumName(kPrimitiveTypeNames, type); }
const char* SymmetryKindToString(SymmetryKind kind) { return EnumName(kSymmetryKindNames, kind); }
const char* GraspKindToString(GraspKind kind) { return EnumName(kGraspKindNames, kind); }

Eigen::Isometry3d Symmetry::Transform(double theta) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(theta, axis.normalized()).toRotationMatrix();
  X.translation() = point - X.linear() * point;
  return X;
}

std::size_t DiscreteSymmetricPoses(const std::vector<Symmetry>& symmetries) {
  std::size_t poses = 1;
  for (const Symmetry& s : symmetries) poses += s.kind == SymmetryKind::kDiscreteRotation;
  return poses;
}

std::string Grasp::Key() const {
  // Parameters are rounded to 0.1 mm / 0.1 degree: a key names the sample on
  // the primitive, so a refit that moves a grasp by a micrometre keeps its key.
  std::string key = std::string(GraspKindToString(kind)) + "/p" + std::to_string(primitive);
  if (secondary != kNoPrimitive) key += "+p" + std::to_string(secondary);
  switch (kind) {
    case GraspKind::kCylinderSide:
      key += "/t=" + Fixed(parameters.x(), 4, true) + "/phi=" + Fixed(parameters.y() * kRadToDeg, 1, false);
      // Format 1.1's tilted side grasps; an untilted key is as in 1.0.
      if (parameters.z() != 0) key += "/tilt=" + Fixed(parameters.z() * kRadToDeg, 1, true);
      break;
    case GraspKind::kCylinderEnd:
      key += "/end=" + Fixed(parameters.x(), 0, true) + "/roll=" + Fixed(parameters.y() * kRadToDeg, 1, false);
      // Format 1.2's tilted end grasps; an untilted key is as in 1.1.
      if (parameters.z() != 0) key += "/tilt=" + Fixed(parameters.z() * kRadToDeg, 1, true);
      break;
    case GraspKind::kSphere:
      key += "/az=" + Fixed(parameters.x() * kRadToDeg, 1, false) +
             "/el=" + Fixed(parameters.y() * kRadToDeg, 1, true) +
             "/roll=" + Fixed(parameters.z() * kRadToDeg, 1, false);
      break;
    case GraspKind::kPlanePair:
      key += "/u=" + Fixed(parameters.x(), 4, true) + "/v=" + Fixed(parameters.y(), 4, true) +
             "/dir=" + Fixed(parameters.z() * kRadToDeg, 1, false);
      break;
  }
  return key;
}

std::vector<GripperBox> Gripper::CollisionBoxes(double opening) const {
  const double finger_len = finger_size.z();
  std::vector<GripperBox> boxes(3);
  boxes[0].half_extents = palm_size / 2;
  boxes[0].center_G = Eigen::Vector3d(0, 0, -finger_len - palm_size.z() / 2);
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? -1.0 : 1.0;
    GripperBox& f = boxes[1 + side];
    f.half_extents = finger_size / 2;
    f.center_G = Eigen::Vector3d(0, sign * (opening / 2 + finger_size.y() / 2), -finger_len / 2);
  }
  return boxes;
}

float DistanceGridView::Value(int i, int j, int k) const {
  const size_t index = (size_t(k) * dims.y() + size_t(j)) * dims.x() + size_t(i);
  float v;
  std::memcpy(&v, values + 4 * index, 4);
  return v;
}

double DistanceGridView::SignedDistance(const Eigen::Vector3d& p_O) const {
  // A missing scan return (NaN) is nowhere: never inside the object.
  if (!p_O.allFinite()) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d g = (p_O - origin) / voxel;
  Eigen::Vector3d clamped;
  Eigen::Vector3i i0;
  Eigen::Vector3d f;
  for (int a = 0; a < 3; ++a) {
    clamped[a] = std::clamp(g[a], 0.0, double(dims[a] - 1));
    i0[a] = std::min(int(std::floor(clamped[a])), dims[a] - 2);
    f[a] = clamped[a] - i0[a];
  }
  double d = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
    const double w = (dx ? f.x() : 1 - f.x()) * (dy ? f.y() : 1 - f.y()) * (dz ? f.z() : 1 - f.z());
    d += w * Value(i0.x() + dx, i0.y() + dy, i0.z() + dz);
  }
  return d + (g - clamped).norm() * voxel;
}

DistanceGridView DistanceGrid::View() const {
  DistanceGridView v;
  v.origin = origin;
  v.voxel = voxel;
  v.dims = dims;
  v.values = reinterpret_cast<const unsigned char*>(values.data());
  return v;
}

SurfaceSample SurfaceSamplesView::operator[](std::size_t i) const {
  float f[6];
  std::memcpy(f, data + 24 * i, sizeof f);
  SurfaceSample s;
  s.position = Eigen::Vector3f(f[0], f[1], f[2]);
  s.normal = Eigen::Vector3f(f[3], f[4], f[5]);
  return s;
}

std::string FindMeta(const MetaEntries& meta, std::string_view key) {
  for (const auto& [k, v] : meta)
    if (k == key) return v;
  return {};
}

std::string ArtifactRecords::Meta(std::string_view key) const { return FindMeta(meta, key); }

}  // namespace graspdb

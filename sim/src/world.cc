// The transport box as a mesh, and the camera set-up.
#include "graspdb/sim/world.h"

#include <cmath>

namespace graspdb::sim {
namespace {

// Appends an axis-aligned box [lo, hi] as 12 outward triangles.
void AddBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, compiler::TriangleMesh* m) {
  const int base = int(m->vertices.size());
  for (int i = 0; i < 8; ++i)
    m->vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) m->faces.emplace_back(base + t[0], base + t[1], base + t[2]);
}

}  // namespace

compiler::TriangleMesh BoxMesh(const primitives::TransportBox& box) {
  compiler::TriangleMesh m;
  const double hx = box.inner_size.x() / 2, hy = box.inner_size.y() / 2, t = box.wall_thickness, h = box.wall_height,
               f = box.floor_thickness;
  AddBox({-hx - t, -hy - t, -f}, {hx + t, hy + t, 0.0}, &m);  // floor
  AddBox({-hx - t, -hy - t, 0.0}, {-hx, hy + t, h}, &m);      // -x wall
  AddBox({hx, -hy - t, 0.0}, {hx + t, hy + t, h}, &m);        // +x wall
  AddBox({-hx, -hy - t, 0.0}, {hx, -hy, h}, &m);              // -y wall
  AddBox({-hx, hy, 0.0}, {hx, hy + t, h}, &m);                // +y wall
  AddBox({-1.5, -1.5, -f - 0.05}, {1.5, 1.5, -f}, &m);        // the table
  return m;
}

PlacedCamera PlacedCamera::KinectLookingDown(double height) {
  PlacedCamera c;
  c.X_WC = Eigen::Isometry3d::Identity();
  c.X_WC.linear() << 1, 0, 0,  //
      0, -1, 0,                //
      0, 0, -1;
  c.X_WC.translation() = Eigen::Vector3d(0, 0, height);
  return c;
}

bool PlacedCamera::IsValid(std::string* error) const {
  if (!camera.IsValid(error)) return false;
  const Eigen::Matrix3d R = X_WC.linear();
  if (!X_WC.matrix().allFinite() || (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      R.determinant() < 0) {
    *error = "camera: X_WC is not a rigid transform";
    return false;
  }
  return true;
}

}  // namespace graspdb::sim

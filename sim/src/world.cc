// Transport box geometry and camera set-up.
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

compiler::TriangleMesh TransportBox::Mesh() const {
  compiler::TriangleMesh m;
  const double hx = inner_size.x() / 2, hy = inner_size.y() / 2, t = wall_thickness, h = wall_height;
  AddBox({-hx - t, -hy - t, -floor_thickness}, {hx + t, hy + t, 0.0}, &m);          // floor
  AddBox({-hx - t, -hy - t, 0.0}, {-hx, hy + t, h}, &m);                            // -x wall
  AddBox({hx, -hy - t, 0.0}, {hx + t, hy + t, h}, &m);                              // +x wall
  AddBox({-hx, -hy - t, 0.0}, {hx, -hy, h}, &m);                                    // -y wall
  AddBox({-hx, hy, 0.0}, {hx, hy + t, h}, &m);                                      // +y wall
  AddBox({-1.5, -1.5, -floor_thickness - 0.05}, {1.5, 1.5, -floor_thickness}, &m);  // the table
  return m;
}

bool TransportBox::Contains(const Eigen::Vector3d& p, double margin) const {
  return std::abs(p.x()) <= inner_size.x() / 2 + margin && std::abs(p.y()) <= inner_size.y() / 2 + margin &&
         p.z() >= -margin;
}

bool TransportBox::IsValid(std::string* error) const {
  if (!(inner_size.x() > 0.05 && inner_size.y() > 0.05 && inner_size.maxCoeff() < 5 && wall_height > 0.01 &&
        wall_height < 2 && wall_thickness > 0 && floor_thickness > 0)) {
    *error = "transport box: inner size must be in (0.05, 5) m, walls in (0.01, 2) m high, thicknesses > 0";
    return false;
  }
  return true;
}

Camera Camera::KinectLookingDown(double height) {
  Camera c;
  c.X_WC = Eigen::Isometry3d::Identity();
  c.X_WC.linear() << 1, 0, 0,  //
      0, -1, 0,                //
      0, 0, -1;
  c.X_WC.translation() = Eigen::Vector3d(0, 0, height);
  return c;
}

bool Camera::IsValid(std::string* error) const {
  if (width < 8 || height < 8 || width > 8192 || height > 8192 || !(fx > 0 && fy > 0) || !std::isfinite(cx) ||
      !std::isfinite(cy)) {
    *error = "camera: image size must be in [8, 8192] px and focal lengths positive";
    return false;
  }
  const Eigen::Matrix3d R = X_WC.linear();
  if (!X_WC.matrix().allFinite() || (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      R.determinant() < 0) {
    *error = "camera: X_WC is not a rigid transform";
    return false;
  }
  return true;
}

}  // namespace graspdb::sim

// Scan clouds in memory: valid points and intrinsics from an organized cloud.
#include "graspdb/recognition/scan_cloud.h"

#include <Eigen/Dense>

namespace graspdb::recognition {

std::size_t ScanCloud::CountValid() const {
  std::size_t n = 0;
  for (const auto& p : points_C) n += p.allFinite();
  return n;
}

bool EstimateIntrinsics(const ScanCloud& scan, primitives::Camera* K) {
  if (!scan.organized()) return false;
  // Two independent 2-parameter fits: u z = fx x + cx z, v z = fy y + cy z.
  Eigen::Matrix2d Au = Eigen::Matrix2d::Zero(), Av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = Eigen::Vector2d::Zero();
  size_t n = 0;
  for (int v = 0; v < scan.height; v += 3)
    for (int u = 0; u < scan.width; u += 3) {
      const Eigen::Vector3f& p = scan.points_C[size_t(v) * size_t(scan.width) + size_t(u)];
      if (!p.allFinite() || p.z() <= 0) continue;
      const Eigen::Vector2d ru(p.x(), p.z()), rv(p.y(), p.z());
      Au += ru * ru.transpose();
      bu += ru * (u * p.z());
      Av += rv * rv.transpose();
      bv += rv * (v * p.z());
      ++n;
    }
  if (n < 100) return false;
  const Eigen::Vector2d su = Au.ldlt().solve(bu), sv = Av.ldlt().solve(bv);
  if (!su.allFinite() || !sv.allFinite() || !(su.x() > 10 && sv.x() > 10)) return false;
  K->width = scan.width;
  K->height = scan.height;
  K->fx = su.x();
  K->cx = su.y();
  K->fy = sv.x();
  K->cy = sv.y();
  return true;
}

}  // namespace graspdb::recognition

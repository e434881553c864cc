// The pinhole camera.
#include "graspdb/primitives/camera.h"

#include <cmath>

namespace graspdb::primitives {

bool Camera::Project(const Eigen::Vector3d& p, int* u, int* v) const {
  if (!(p.z() > 1e-6)) return false;
  const double fu = fx * p.x() / p.z() + cx, fv = fy * p.y() / p.z() + cy;
  const long ru = std::lround(fu), rv = std::lround(fv);
  if (ru < 0 || rv < 0 || ru >= width || rv >= height) return false;
  *u = int(ru);
  *v = int(rv);
  return true;
}

Eigen::Vector3d Camera::Unproject(double u, double v, double z) const {
  return Eigen::Vector3d((u - cx) * z / fx, (v - cy) * z / fy, z);
}

bool Camera::IsValid(std::string* error) const {
  if (width < 8 || height < 8 || width > 8192 || height > 8192 || !(fx > 0 && fy > 0) || !std::isfinite(fx) ||
      !std::isfinite(fy) || !std::isfinite(cx) || !std::isfinite(cy)) {
    *error = "camera: image size must be in [8, 8192] px and focal lengths positive";
    return false;
  }
  return true;
}

}  // namespace graspdb::primitives

// CPU z-buffer with perspective-correct depth.
#include "graspdb/sim/depth_render.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspdb::sim {
namespace {

// Nothing in a transport-box scene comes closer to the sensor than this;
// triangles reaching nearer are skipped rather than clipped.
constexpr double kNearPlane = 0.05;

}  // namespace

void RenderDepth(const PlacedCamera& placed, const std::vector<RenderInstance>& instances, DepthImage* image) {
  const primitives::Camera& camera = placed.camera;
  const int W = camera.width, H = camera.height;
  image->width = W;
  image->height = H;
  const size_t n = size_t(W) * size_t(H);
  image->depth.assign(n, std::numeric_limits<float>::quiet_NaN());
  image->label.assign(n, kNoLabel);
  image->incidence.assign(n, 0.0f);
  std::vector<double> zbuf(n, std::numeric_limits<double>::infinity());
  const Eigen::Isometry3d X_CW = placed.X_WC.inverse();
  std::vector<Eigen::Vector3d> p_C;
  std::vector<Eigen::Vector2d> px;

  for (const RenderInstance& inst : instances) {
    const compiler::TriangleMesh& mesh = *inst.mesh;
    const Eigen::Isometry3d X_CO = X_CW * inst.X_WO;
    p_C.resize(mesh.vertices.size());
    px.resize(mesh.vertices.size());
    for (size_t i = 0; i < mesh.vertices.size(); ++i) {
      p_C[i] = X_CO * mesh.vertices[i];
      px[i] = Eigen::Vector2d(camera.fx * p_C[i].x() / p_C[i].z() + camera.cx,
                              camera.fy * p_C[i].y() / p_C[i].z() + camera.cy);
    }
    for (const Eigen::Vector3i& f : mesh.faces) {
      const size_t a = size_t(f[0]), b = size_t(f[1]), c = size_t(f[2]);
      if (p_C[a].z() < kNearPlane || p_C[b].z() < kNearPlane || p_C[c].z() < kNearPlane) continue;
      const Eigen::Vector2d &A = px[a], &B = px[b], &C = px[c];
      const double area = (B - A).x() * (C - A).y() - (B - A).y() * (C - A).x();
      if (std::abs(area) < 1e-12) continue;  // edge-on
      const int u0 = std::max(0, int(std::ceil(std::min({A.x(), B.x(), C.x()}))));
      const int u1 = std::min(W - 1, int(std::floor(std::max({A.x(), B.x(), C.x()}))));
      const int v0 = std::max(0, int(std::ceil(std::min({A.y(), B.y(), C.y()}))));
      const int v1 = std::min(H - 1, int(std::floor(std::max({A.y(), B.y(), C.y()}))));
      if (u0 > u1 || v0 > v1) continue;
      const Eigen::Vector3d normal_C = (p_C[b] - p_C[a]).cross(p_C[c] - p_C[a]).normalized();
      const double inv_za = 1.0 / p_C[a].z(), inv_zb = 1.0 / p_C[b].z(), inv_zc = 1.0 / p_C[c].z();
      const double inv_area = 1.0 / area;
      for (int v = v0; v <= v1; ++v) {
        for (int u = u0; u <= u1; ++u) {
          // Barycentric coordinates of the pixel centre in the image plane.
          const double la = ((B.x() - u) * (C.y() - v) - (B.y() - v) * (C.x() - u)) * inv_area;
          const double lb = ((C.x() - u) * (A.y() - v) - (C.y() - v) * (A.x() - u)) * inv_area;
          const double lc = 1.0 - la - lb;
          if (la < 0 || lb < 0 || lc < 0) continue;  // inclusive edges: no cracks between triangles
          // 1/z is affine in the image plane: exact depth for planar faces.
          const double z = 1.0 / (la * inv_za + lb * inv_zb + lc * inv_zc);
          const size_t i = size_t(v) * size_t(W) + size_t(u);
          if (z >= zbuf[i]) continue;
          zbuf[i] = z;
          image->depth[i] = float(z);
          image->label[i] = inst.label;
          const Eigen::Vector3d ray((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
          image->incidence[i] = float(std::abs(normal_C.dot(ray.normalized())));
        }
      }
    }
  }
}

}  // namespace graspdb::sim

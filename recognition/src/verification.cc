// Verification of placed models against the depth image.
#include "verification.h"

#include <algorithm>
#include <array>
#include <map>
#include <cmath>
#include <limits>

#include "icp_refinement.h"

namespace graspdb::recognition::detail {
namespace {

using primitives::OrientedPoints;

// Kinect axial noise, the scale of every depth tolerance here.
double Sigma(double z) { return primitives::KinectAxialSigma(z); }

// True when every valid pixel within `slack` px of (u, v) measures beyond `depth`.
bool SeenThroughAround(const DepthView& view, int u, int v, double depth, int slack) {
  for (int dv = -slack; dv <= slack; ++dv)
    for (int du = -slack; du <= slack; ++du) {
      const int x = u + du, y = v + dv;
      if (x < 0 || y < 0 || x >= view.K.width || y >= view.K.height) continue;
      const float m = view.At(x, y);
      if (std::isfinite(m) && m <= depth) return false;
    }
  return true;
}

// Calls visit(p_C, u, v, measured) for each of the placed model's surface
// samples that faces the sensor (not grazing) and projects into the image;
// `measured` is the scan's depth at that pixel (NaN: no return).
template <class Visit>
void ForEachFacingSample(const schema::ArtifactView& model, const Eigen::Isometry3d& X_CO, const DepthView& view,
                         double facing_cosine, Visit&& visit, size_t stride = 1) {
  for (size_t i = 0; i < model.surface.size(); i += stride) {
    const SurfaceSample s = model.surface[i];
    const Eigen::Vector3d p = X_CO * s.position.cast<double>();
    const Eigen::Vector3d n = X_CO.linear() * s.normal.cast<double>();
    if (n.dot(-p) <= facing_cosine * p.norm()) continue;  // faces away (or grazing): no evidence either way
    int u, v;
    if (!view.K.Project(p, &u, &v)) continue;
    visit(p, u, v, double(view.At(u, v)));
  }
}

// Outward surface normal of the model at p_O: the distance grid's gradient.
Eigen::Vector3d GridNormal(const DistanceGridView& grid, const Eigen::Vector3d& p_O) {
  const double h = grid.voxel;
  Eigen::Vector3d g;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(a) * h;
    g[a] = grid.SignedDistance(p_O + e) - grid.SignedDistance(p_O - e);
  }
  return g.normalized();
}

}  // namespace

void BuildDepthView(const ScanCloud& scan, DepthView* view) {
  std::vector<float>& depth = *view->depth;
  depth.assign(size_t(view->K.width) * size_t(view->K.height), std::numeric_limits<float>::quiet_NaN());
  if (scan.organized() && scan.width == view->K.width && scan.height == view->K.height) {
    view->organized = true;
    for (size_t i = 0; i < scan.points_C.size(); ++i)
      if (scan.points_C[i].allFinite()) depth[i] = scan.points_C[i].z();
    return;
  }
  // An unorganized cloud: a z-buffer of its points.
  view->pixel_to_point.assign(depth.size(), -1);
  for (size_t i = 0; i < scan.points_C.size(); ++i) {
    const Eigen::Vector3f& p = scan.points_C[i];
    int u, v;
    if (!p.allFinite() || !view->K.Project(p.cast<double>(), &u, &v)) continue;
    const size_t k = size_t(v) * size_t(view->K.width) + size_t(u);
    if (!(depth[k] <= p.z())) {
      depth[k] = p.z();
      view->pixel_to_point[k] = int(i);
    }
  }
}

Verification Verify(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_CW,
                    const DepthView& view, const RecognitionOptions& o, int stride) {
  Verification r;
  ForEachFacingSample(model, X_CW * X_WO, view, o.facing_cosine,
                      [&](const Eigen::Vector3d& p, int u, int v, double measured) {
                        if (!std::isfinite(measured)) {
                          ++r.unknown;
                          return;
                        }
                        const double tau = o.tau_sigmas * Sigma(p.z()) + o.tau_extra;
                        if (measured > p.z() + tau) {
                          // The sensor saw through where the model is solid, unless a pixel
                          // nearby did not: Kinect's lateral noise moves silhouettes by a pixel
                          // or so, and a model's rim samples then land on the background.
                          if (SeenThroughAround(view, u, v, p.z() + tau, o.silhouette_slack_px))
                            ++r.violated;
                          else
                            ++r.unknown;
                        } else if (measured < p.z() - tau) {
                          ++r.occluded;  // something in front: no evidence against the pose
                        } else {
                          ++r.supported;
                          r.pixels.push_back(v * view.K.width + u);
                        }
                      }, size_t(std::max(1, stride)));
  const int seen = r.supported + r.violated;
  r.overlap = seen ? double(r.supported) / double(seen) : 0.0;
  r.free_space = seen ? double(r.violated) / double(seen) : 1.0;
  return r;
}

double DepthResidual(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_CW,
                     const DepthView& view, const RecognitionOptions& o) {
  const double cap = o.residual_cap_sigmas;
  double cost = 0;
  size_t n = 0;
  ForEachFacingSample(model, X_CW * X_WO, view, o.facing_cosine,
                      [&](const Eigen::Vector3d& p, int, int, double measured) {
                        const double r = std::isfinite(measured) ? (measured - p.z()) / Sigma(p.z()) : cap;
                        if (r < -cap) return;  // occluded
                        cost += std::min(r * r, cap * cap);
                        ++n;
                      });
  return n ? cost / double(n) : cap * cap;
}

double InsideShare(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, const OrientedPoints& points,
                   const std::vector<int>& indices, double tau) {
  if (indices.empty()) return 0.0;
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  size_t inside = 0;
  for (int i : indices)
    inside += model.distance_grid.SignedDistance(X_OW * points.positions[size_t(i)].cast<double>()) < -tau;
  return double(inside) / double(indices.size());
}

Eigen::Isometry3d RefineIcp(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO,
                            const OrientedPoints& scene, double radius, const RecognitionOptions& o) {
  OrientedPoints samples, target;
  for (size_t i = 0; i < model.surface.size(); ++i) {
    const SurfaceSample s = model.surface[i];
    samples.positions.push_back((X_WO * s.position.cast<double>()).cast<float>());
    samples.normals.push_back((X_WO.linear() * s.normal.cast<double>()).cast<float>());
  }
  const Eigen::Vector3d centre = X_WO.translation();
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  for (size_t i = 0; i < scene.size(); ++i) {
    const Eigen::Vector3d p = scene.positions[i].cast<double>();
    if ((p - centre).norm() > radius) continue;
    const Eigen::Vector3d p_O = X_OW * p;
    if (std::abs(model.distance_grid.SignedDistance(p_O)) > o.icp_gate_factor * o.icp_max_distance) continue;
    // Facing the other way: the back of a thin wall, or a neighbour's side.
    if ((X_WO.linear() * GridNormal(model.distance_grid, p_O)).dot(scene.normals[i].cast<double>()) < 0) continue;
    target.positions.push_back(scene.positions[i]);
    target.normals.push_back(scene.normals[i]);
  }
  detail::IcpOptions icp;
  icp.iterations = o.icp_iterations;
  icp.max_distance = o.icp_max_distance;
  return detail::RefineWithIcp(samples, target, X_WO, icp);
}

double PenetratesAccepted(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, double radius,
                          const std::vector<RecognizedObject>& accepted, const std::vector<const Database*>& databases,
                          const std::vector<double>& bounding_radii, double depth) {
  if (model.surface.size() == 0) return 0.0;
  size_t inside = 0;
  for (size_t k = 0; k < accepted.size(); ++k) {
    const RecognizedObject& other = accepted[k];
    if ((other.X_WO.translation() - X_WO.translation()).norm() > radius + bounding_radii[other.database]) continue;
    const schema::ArtifactView& a = databases[other.database]->artifact();
    const Eigen::Isometry3d X_AO = other.X_WO.inverse() * X_WO;
    for (size_t i = 0; i < model.surface.size(); ++i)
      inside += a.distance_grid.SignedDistance(X_AO * model.surface[i].position.cast<double>()) < -depth;
  }
  return double(inside) / double(model.surface.size());
}

SampleCells GroupSamples(const schema::ArtifactView& model, double cell) {
  std::map<std::array<long, 3>, std::vector<uint32_t>> by_cell;  // ordered: the same cells every time
  for (size_t i = 0; i < model.surface.size(); ++i) {
    const Eigen::Vector3d p = model.surface[i].position.cast<double>();
    by_cell[{std::lround(std::floor(p.x() / cell)), std::lround(std::floor(p.y() / cell)),
             std::lround(std::floor(p.z() / cell))}]
        .push_back(uint32_t(i));
  }
  SampleCells cells;
  for (auto& [key, members] : by_cell) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (uint32_t i : members) centre += model.surface[i].position.cast<double>();
    centre /= double(members.size());
    double radius = 0;
    for (uint32_t i : members) radius = std::max(radius, (model.surface[i].position.cast<double>() - centre).norm());
    cells.centre_O.push_back(centre);
    cells.radius.push_back(radius + 1e-9);  // rounding in the transforms cannot put a sample outside it
    cells.members.push_back(std::move(members));
  }
  return cells;
}

double OutsideWorkspace(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO,
                        const Eigen::AlignedBox3d& box, double slack, const SampleCells& cells) {
  if (model.surface.size() == 0) return 0.0;
  const Eigen::Vector3d lo = box.min() - Eigen::Vector3d::Constant(slack), hi = box.max() + Eigen::Vector3d::Constant(slack);
  auto out = [&](const Eigen::Vector3d& p) {
    return p.x() < lo.x() || p.x() > hi.x() || p.y() < lo.y() || p.y() > hi.y() || p.z() < lo.z();
  };
  size_t outside = 0;
  for (size_t k = 0; k < cells.members.size(); ++k) {
    const Eigen::Vector3d c = X_WO * cells.centre_O[k];
    const double r = cells.radius[k];
    const bool all_in = c.x() - r >= lo.x() && c.x() + r <= hi.x() && c.y() - r >= lo.y() && c.y() + r <= hi.y() &&
                        c.z() - r >= lo.z();
    if (all_in) continue;
    const bool all_out = c.x() + r < lo.x() || c.x() - r > hi.x() || c.y() + r < lo.y() || c.y() - r > hi.y() ||
                         c.z() + r < lo.z();
    if (all_out) {
      outside += cells.members[k].size();
      continue;
    }
    for (uint32_t i : cells.members[k]) outside += out(X_WO * model.surface[i].position.cast<double>());
  }
  return double(outside) / double(model.surface.size());
}

}  // namespace graspdb::recognition::detail

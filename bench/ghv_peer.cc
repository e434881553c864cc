#include "ghv_peer.h"

#include <chrono>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/recognition/hv/hv_go.h>

namespace graspdb::bench {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

pcl::PointXYZ ToPcl(const Eigen::Vector3f& p) { return {p.x(), p.y(), p.z()}; }

// The scan's valid points inside the workspace, in the camera frame.
Cloud::Ptr SceneCloud(const recognition::ScanCloud& scan, const Eigen::AlignedBox3d& workspace_W) {
  Cloud::Ptr cloud(new Cloud);
  for (const Eigen::Vector3f& p : scan.points_C)
    if (p.allFinite() && workspace_W.contains(scan.X_WC * p.cast<double>())) cloud->push_back(ToPcl(p));
  return cloud;
}

// The model's surface samples placed at X_CO, all of them (`complete`) and
// those the camera could see: facing it, and not behind the scan by more
// than occlusion_threshold. PCL's own occlusion reasoning
// (addModels(..., true)) left many models without a point on these scans,
// so the visible part is found here, with the scan's intrinsics.
void PlaceModel(const schema::ArtifactView& model, const Eigen::Isometry3d& X_CO, const recognition::ScanCloud& scan,
                const primitives::Camera& K, float occlusion_threshold, Cloud::Ptr complete, Cloud::Ptr visible) {
  // The scan is an image only when organized at the camera's size.
  const bool organized_as_K = scan.organized() && scan.width == K.width && scan.height == K.height;
  for (size_t i = 0; i < model.surface.size(); ++i) {
    const Eigen::Vector3d p = X_CO * model.surface[i].position.cast<double>();
    const Eigen::Vector3d n = X_CO.linear() * model.surface[i].normal.cast<double>();
    complete->push_back(ToPcl(p.cast<float>()));
    int u, v;
    if (n.dot(p) >= 0 || !K.Project(p, &u, &v)) continue;
    if (!organized_as_K) {  // no image to be hidden behind
      visible->push_back(ToPcl(p.cast<float>()));
      continue;
    }
    const Eigen::Vector3f& q = scan.points_C[size_t(v) * size_t(scan.width) + size_t(u)];
    if (!q.allFinite() || p.z() <= q.z() + occlusion_threshold) visible->push_back(ToPcl(p.cast<float>()));
  }
}

}  // namespace

std::vector<Detection> DecideWithPclGhv(const recognition::ScanCloud& scan, const Eigen::AlignedBox3d& workspace_W,
                                        const std::vector<const recognition::Database*>& databases,
                                        const std::vector<recognition::RecognizedObject>& candidates,
                                        const GhvParams& params, double* ms) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Detection> kept;
  if (candidates.empty()) {
    *ms = 0;
    return kept;
  }
  const Eigen::Isometry3d X_CW = scan.X_WC.inverse();
  primitives::Camera K;
  (void)recognition::EstimateIntrinsics(scan, &K);  // else Kinect v1's
  std::vector<Cloud::ConstPtr> complete, visible;
  for (const recognition::RecognizedObject& c : candidates) {
    Cloud::Ptr all(new Cloud), seen(new Cloud);
    PlaceModel(databases[c.database]->artifact(), X_CW * c.X_WO, scan, K, params.occlusion_threshold, all, seen);
    complete.push_back(all);
    visible.push_back(seen);
  }
  pcl::GlobalHypothesesVerification<pcl::PointXYZ, pcl::PointXYZ> ghv;
  ghv.setResolution(params.resolution);
  ghv.setInlierThreshold(params.inlier_threshold);
  ghv.setOcclusionThreshold(params.occlusion_threshold);
  ghv.setRegularizer(params.regularizer);
  ghv.setRadiusClutter(params.clutter_radius);
  ghv.setClutterRegularizer(params.clutter_regularizer);
  ghv.setDetectClutter(params.detect_clutter);
  ghv.setRadiusNormals(params.normal_radius);
  ghv.setSceneCloud(SceneCloud(scan, workspace_W));
  ghv.addModels(visible, false);
  ghv.addCompleteModels(complete);
  ghv.verify();
  std::vector<bool> mask;
  ghv.getMask(mask);
  for (size_t i = 0; i < candidates.size() && i < mask.size(); ++i)
    if (mask[i]) kept.push_back({candidates[i].model, candidates[i].X_WO});
  *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return kept;
}

}  // namespace graspdb::bench

// PCL's ICP on graspdb's own point type (pcl_points.h: instantiated here,
// without OpenMP).
#include "icp_refinement.h"

#include <pcl/point_cloud.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_point_to_plane.h>

#include "graspdb/detail/pcl_points.h"
#include "graspdb/detail/pcl_quiet.h"

namespace graspdb::recognition::detail {

using graspdb::detail::PointWithNormal;
using graspdb::detail::ScopedPclQuiet;
using primitives::OrientedPoints;

namespace {

using Cloud = pcl::PointCloud<PointWithNormal>;

Cloud::Ptr ToCloud(const OrientedPoints& points) {
  Cloud::Ptr out(new Cloud);
  out->reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) out->push_back(PointWithNormal(points.positions[i], points.normals[i]));
  return out;
}

}  // namespace

Eigen::Isometry3d RefineWithIcp(const OrientedPoints& model_samples_W, const OrientedPoints& scan_points_W,
                                const Eigen::Isometry3d& X_WO, const IcpOptions& options) {
  // PCL would run one iteration even when asked for none. A few dozen scan
  // points cannot fix six degrees of freedom against noise, and with fewer
  // than three correspondences PCL stops with an error on stderr.
  if (options.iterations <= 0 || model_samples_W.size() < 30 || scan_points_W.size() < 30) return X_WO;
  pcl::IterativeClosestPointWithNormals<PointWithNormal, PointWithNormal> icp;
  icp.setInputSource(ToCloud(scan_points_W));
  icp.setInputTarget(ToCloud(model_samples_W));
  // Levenberg-Marquardt, not PCL's default linear least squares: along a
  // cylinder's axis or across a face the point-to-plane system is nearly
  // singular, and its undamped solution there is noise, amplified (a lying
  // can slid 6 mm per refinement in a noisy scan).
  icp.setTransformationEstimation(
      pcl::make_shared<pcl::registration::TransformationEstimationPointToPlane<PointWithNormal, PointWithNormal>>());
  icp.setMaximumIterations(options.iterations);
  icp.setMaxCorrespondenceDistance(options.max_distance);
  // Stop on the iteration count, not on PCL's relative criteria, which end
  // a slow slide along a cylinder too early.
  icp.setTransformationEpsilon(1e-10);
  icp.setEuclideanFitnessEpsilon(1e-10);
  Cloud aligned;
  {
    // A wrong hypothesis can slide off the scan ("not enough
    // correspondences"): the unrefined pose is kept and verification judges it.
    const ScopedPclQuiet quiet;
    icp.align(aligned);
  }
  if (!icp.hasConverged()) return X_WO;
  // T moves the scan onto the model; the model moves by its inverse.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = icp.getFinalTransformation().cast<double>();
  Eigen::Isometry3d X = T.inverse() * X_WO;
  // The increment was computed in float: re-orthonormalise.
  X.linear() = Eigen::Quaterniond(X.linear()).normalized().toRotationMatrix();
  return X;
}

}  // namespace graspdb::recognition::detail

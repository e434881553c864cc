// PCL's ICP on graspdb's own point type (pcl_points.h: instantiated here,
// without OpenMP).
#include "icp_refinement.h"

#include <pcl/point_cloud.h>
#include <pcl/registration/icp.h>

#include "pcl_points.h"

namespace graspdb::runtime::detail {
namespace {

using Cloud = pcl::PointCloud<PointWithNormal>;

void ToCloud(const OrientedPoints& points, Cloud* out) {
  out->clear();
  out->reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) out->push_back(PointWithNormal(points.positions[i], points.normals[i]));
}

template <typename Icp>
void Run(Icp* icp, const Cloud::Ptr& source, const Cloud::Ptr& target, int iterations, double max_distance,
         Eigen::Isometry3d* X_WO) {
  icp->setInputSource(source);
  icp->setInputTarget(target);
  icp->setMaximumIterations(iterations);
  icp->setMaxCorrespondenceDistance(max_distance);
  // Stop on the iteration count, not on PCL's relative criteria, which end
  // a slow slide along a cylinder too early.
  icp->setTransformationEpsilon(1e-10);
  icp->setEuclideanFitnessEpsilon(1e-10);
  Cloud aligned;
  icp->align(aligned);
  if (!icp->hasConverged()) return;
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.matrix() = icp->getFinalTransformation().template cast<double>();
  *X_WO = D * *X_WO;
  // The increment was computed in float: re-orthonormalise.
  X_WO->linear() = Eigen::Quaterniond(X_WO->linear()).normalized().toRotationMatrix();
}

}  // namespace

Eigen::Isometry3d RefineWithIcp(const VisibleSamples& visible_samples, const OrientedPoints& target_W,
                                const Eigen::Isometry3d& X_WO, const IcpOptions& options) {
  Cloud::Ptr source(new Cloud), target(new Cloud);
  ToCloud(target_W, target.get());
  OrientedPoints samples;
  visible_samples(X_WO, &samples);
  if (samples.size() < 10 || target->size() < 10) return X_WO;
  ToCloud(samples, source.get());
  Eigen::Isometry3d X = X_WO;
  pcl::IterativeClosestPointWithNormals<PointWithNormal, PointWithNormal> point_to_plane;
  Run(&point_to_plane, source, target, options.iterations, options.max_distance, &X);

  visible_samples(X, &samples);
  if (samples.size() < 10) return X;
  ToCloud(samples, source.get());
  // Tighter: by now the surfaces are close, and boundary points of a
  // neighbour within 8 mm would pull sideways.
  pcl::IterativeClosestPoint<PointWithNormal, PointWithNormal> point_to_point;
  Run(&point_to_point, source, target, options.iterations, 0.75 * options.max_distance, &X);
  return X;
}

}  // namespace graspdb::runtime::detail

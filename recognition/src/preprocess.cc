// Scan preprocessing with PCL, on graspdb's own point type where a k-d
// tree is searched (pcl_points.h).
#include "graspdb/recognition/preprocess.h"

#include <cmath>
#include <map>
#include <tuple>

#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/search/kdtree.h>

#include "graspdb/detail/pcl_points.h"

namespace graspdb::recognition {
namespace {

using Cloud = pcl::PointCloud<detail::Point>;

void ToPcl(const ScanCloud& scan, Cloud* cloud) {
  cloud->width = uint32_t(scan.width);
  cloud->height = uint32_t(scan.height);
  cloud->is_dense = false;
  cloud->resize(scan.points_C.size());
  for (size_t i = 0; i < scan.points_C.size(); ++i) {
    (*cloud)[i] = detail::Point(scan.points_C[i]);
  }
}

// Normals at `keep_indices` (one per index, in order): unit, towards the
// sensor at the camera origin, or NaN.
pcl::PointCloud<pcl::Normal> Normals(const ScanCloud& scan, const Cloud::Ptr& cloud, const PreprocessOptions& o,
                                     const std::vector<int>& keep_indices,
                                     pcl::IntegralImageNormalEstimation<detail::Point, pcl::Normal>& ne) {
  pcl::PointCloud<pcl::Normal> normals;
  if (scan.organized()) {
    ne.setNormalEstimationMethod(ne.AVERAGE_3D_GRADIENT);
    ne.setMaxDepthChangeFactor(float(o.normal_depth_change));
    ne.setNormalSmoothingSize(float(o.normal_smoothing));
    ne.setInputCloud(cloud);
    // The integral images cover the whole image; normals only where needed.
    pcl::IndicesPtr keep(new std::vector<int>(keep_indices));
    ne.setIndices(keep);
    ne.compute(normals);  // one normal per kept index, in that order
  } else {
    pcl::NormalEstimation<detail::Point, pcl::Normal> ne;
    pcl::search::KdTree<detail::Point>::Ptr tree(new pcl::search::KdTree<detail::Point>);
    ne.setSearchMethod(tree);
    ne.setKSearch(o.normal_neighbours);
    ne.setViewPoint(0, 0, 0);
    ne.setInputCloud(cloud);
    pcl::IndicesPtr keep(new std::vector<int>(keep_indices));
    ne.setIndices(keep);
    ne.compute(normals);  // one normal per kept index, in that order
  }
  return normals;
}

}  // namespace

struct PreprocessWorkspace::Impl {
  Cloud::Ptr cloud{new Cloud};
  // Keeps its integral images between calls (std::vector resizes to the
  // same size reuse their memory).
  pcl::IntegralImageNormalEstimation<detail::Point, pcl::Normal> integral_normals;
};

PreprocessWorkspace::PreprocessWorkspace() : impl_(std::make_unique<Impl>()) {}
PreprocessWorkspace::~PreprocessWorkspace() = default;

bool PreprocessOptions::IsValid(std::string* error) const {
  if (stride < 1 || stride > 16 || !(voxel > 0 && voxel < 0.1) || !(normal_smoothing >= 1) || normal_neighbours < 3 ||
      outlier_neighbours < 0 || !(outlier_stddev > 0) || (crop && workspace_W.isEmpty())) {
    *error =
        "preprocess: stride in [1, 16], voxel in (0, 0.1) m, smoothing >= 1 px, >= 3 normal neighbours and a non-empty "
        "workspace";
    return false;
  }
  return true;
}

PreparedCloud Preprocess(const ScanCloud& scan, const PreprocessOptions& o, PreprocessWorkspace* workspace) {
  PreparedCloud out;
  PreprocessWorkspace local;
  PreprocessWorkspace::Impl& ws = (workspace ? workspace : &local)->impl();
  const Cloud::Ptr& cloud = ws.cloud;
  ToPcl(scan, cloud.get());
  const Eigen::Matrix3f R = scan.X_WC.linear().cast<float>();
  const Eigen::Vector3f t = scan.X_WC.translation().cast<float>();
  auto in_workspace = [&](const Eigen::Vector3f& p_C) {
    if (!p_C.allFinite()) return false;
    return !o.crop || o.workspace_W.contains((R * p_C + t).cast<double>());
  };

  // Which points to keep before normals: all of an organized cloud (integral
  // images want the whole image), the cropped and voxel-thinned ones of an
  // unorganized cloud.
  std::vector<int> candidates;
  if (scan.organized()) {
    for (int v = 0; v < scan.height; v += o.stride)
      for (int u = 0; u < scan.width; u += o.stride) {
        const int i = v * scan.width + u;
        if (in_workspace(scan.points_C[size_t(i)])) candidates.push_back(i);
      }
  } else {
    std::map<std::tuple<long, long, long>, int> voxels;
    for (size_t i = 0; i < scan.points_C.size(); ++i) {
      const Eigen::Vector3f& p = scan.points_C[i];
      if (!in_workspace(p)) continue;
      const Eigen::Vector3d q = (R * p + t).cast<double>() / o.voxel;
      voxels.emplace(std::make_tuple(long(std::floor(q.x())), long(std::floor(q.y())), long(std::floor(q.z()))),
                     int(i));
    }
    for (const auto& [key, i] : voxels) candidates.push_back(i);
    std::sort(candidates.begin(), candidates.end());
  }
  if (candidates.empty()) return out;
  const pcl::PointCloud<pcl::Normal> normals = Normals(scan, cloud, o, candidates, ws.integral_normals);

  std::vector<int> with_normal;
  for (size_t k = 0; k < candidates.size(); ++k) {
    const pcl::Normal& n = normals[k];
    const Eigen::Vector3f nv(n.normal_x, n.normal_y, n.normal_z);
    if (!nv.allFinite() || nv.norm() < 0.5f) continue;
    with_normal.push_back(int(k));
  }
  // Statistical outlier removal on what is left (flying pixels at edges).
  std::vector<int> kept;
  if (o.outlier_neighbours > 0 && with_normal.size() > size_t(o.outlier_neighbours) + 1) {
    Cloud::Ptr sub(new Cloud);
    for (int k : with_normal) sub->push_back((*cloud)[size_t(candidates[size_t(k)])]);
    pcl::StatisticalOutlierRemoval<detail::Point> sor;
    sor.setInputCloud(sub);
    sor.setMeanK(o.outlier_neighbours);
    sor.setStddevMulThresh(o.outlier_stddev);
    std::vector<int> inliers;
    sor.filter(inliers);
    std::sort(inliers.begin(), inliers.end());
    for (int j : inliers) kept.push_back(with_normal[size_t(j)]);
  } else {
    kept = with_normal;
  }
  out.points_W.positions.reserve(kept.size());
  out.points_W.normals.reserve(kept.size());
  out.source.reserve(kept.size());
  for (int k : kept) {
    const int i = candidates[size_t(k)];
    const pcl::Normal& n = normals[size_t(k)];
    Eigen::Vector3f nv(n.normal_x, n.normal_y, n.normal_z);
    const Eigen::Vector3f& p = scan.points_C[size_t(i)];
    if (nv.dot(-p) < 0) nv = -nv;  // towards the sensor
    out.points_W.positions.push_back(R * p + t);
    out.points_W.normals.push_back((R * nv).normalized());
    out.source.push_back(i);
  }
  return out;
}

}  // namespace graspdb::recognition

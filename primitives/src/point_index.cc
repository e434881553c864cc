// PCL's k-d tree behind PointIndex, on graspdb's own point type (see
// pcl_points.h for why). Kept out of headers: PCL is a private dependency
// of graspdb::runtime.
#include "point_index.h"

#include <cmath>
#include <limits>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>

#include "graspdb/detail/pcl_points.h"

namespace graspdb::primitives::detail {

using graspdb::detail::Point;

struct PointIndex::Impl {
  pcl::PointCloud<Point>::Ptr cloud{new pcl::PointCloud<Point>};
  std::vector<int> original;  // cloud index -> index into the caller's array
  pcl::KdTreeFLANN<Point> tree{/*sorted=*/true};
};

PointIndex::PointIndex(const std::vector<Eigen::Vector3f>& points, const std::vector<int>* indices)
    : impl_(std::make_unique<Impl>()) {
  const size_t n = indices ? indices->size() : points.size();
  impl_->cloud->resize(n);
  impl_->original.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const int k = indices ? (*indices)[i] : int(i);
    const Eigen::Vector3f& p = points[size_t(k)];
    (*impl_->cloud)[i] = Point(p);
    impl_->original[i] = k;
  }
  if (n > 0) impl_->tree.setInputCloud(impl_->cloud);
}

PointIndex::~PointIndex() = default;

bool PointIndex::empty() const { return impl_->cloud->empty(); }

double PointIndex::NearestDistance(const Eigen::Vector3f& q) const {
  if (empty()) return std::numeric_limits<double>::infinity();
  std::vector<int> idx(1);
  std::vector<float> d2(1);
  if (impl_->tree.nearestKSearch(Point(q), 1, idx, d2) < 1) return std::numeric_limits<double>::infinity();
  return std::sqrt(double(d2[0]));
}

double PointIndex::MinDistance(const std::vector<Eigen::Vector3f>& points, const std::vector<int>& others) const {
  double best = std::numeric_limits<double>::infinity();
  for (int k : others) best = std::min(best, NearestDistance(points[size_t(k)]));
  return best;
}

void PointIndex::RadiusSearch(const Eigen::Vector3f& q, double radius, std::vector<int>* found) const {
  found->clear();
  if (empty()) return;
  std::vector<int> idx;
  std::vector<float> d2;
  impl_->tree.radiusSearch(Point(q), radius, idx, d2);
  for (int i : idx) found->push_back(impl_->original[size_t(i)]);
}

}  // namespace graspdb::primitives::detail

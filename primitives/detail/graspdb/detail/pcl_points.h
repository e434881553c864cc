// graspdb's own PCL point types, for every PCL algorithm that searches a
// k-d tree (nearest neighbours, ICP, outlier removal).
//
// Why not pcl::PointXYZ: Debian builds PCL and FLANN with OpenMP, and
// FLANN wraps even a single-point query in an OpenMP parallel region (two
// futex calls per query on this VM). For a 3000-point tree that is 2.3 us
// of a 2.7 us query. With point types of our own, the templates are
// instantiated here, in translation units built without OpenMP, and the
// same query takes 0.37 us. The files that include this header are
// compiled with PCL_NO_PRECOMPILE (runtime/CMakeLists.txt), which makes
// PCL's headers carry the template implementations.
#pragma once

#ifndef PCL_NO_PRECOMPILE
#error "compile this file with PCL_NO_PRECOMPILE (see runtime/CMakeLists.txt)"
#endif

#include <pcl/point_types.h>
#include <pcl/register_point_struct.h>
#include <Eigen/Core>

namespace graspdb::detail {

struct EIGEN_ALIGN16 Point {
  PCL_ADD_POINT4D;
  Point() : data{0, 0, 0, 1} {}
  explicit Point(const Eigen::Vector3f& p) : data{p.x(), p.y(), p.z(), 1} {}
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

struct EIGEN_ALIGN16 PointWithNormal {
  PCL_ADD_POINT4D;
  PCL_ADD_NORMAL4D;
  PointWithNormal() : data{0, 0, 0, 1}, data_n{0, 0, 0, 0} {}
  PointWithNormal(const Eigen::Vector3f& p, const Eigen::Vector3f& n)
      : data{p.x(), p.y(), p.z(), 1}, data_n{n.x(), n.y(), n.z(), 0} {}
  PCL_MAKE_ALIGNED_OPERATOR_NEW
};

}  // namespace graspdb::detail

POINT_CLOUD_REGISTER_POINT_STRUCT(graspdb::detail::Point, (float, x, x)(float, y, y)(float, z, z))
POINT_CLOUD_REGISTER_POINT_STRUCT(graspdb::detail::PointWithNormal,
                                  (float, x, x)(float, y, y)(float, z, z)(float, normal_x, normal_x)(
                                      float, normal_y, normal_y)(float, normal_z, normal_z))

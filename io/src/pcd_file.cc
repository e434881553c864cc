// PCD files through PCL's io (a private dependency of graspdb::io).
#include "graspdb/io/pcd_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Dense>

#include "graspdb/detail/pcl_quiet.h"
#include "graspdb/schema/file_io.h"

namespace graspdb::io {

using recognition::ScanCloud;

using recognition::ScanCloud;

ScanLoadResult LoadScanPcd(const std::string& path, ScanCloud* scan, const ScanLoadOptions& options) {
  ScanLoadResult r;
  auto fail = [&](ScanStatus s, const std::string& m) {
    r.status = s;
    r.message = path + ": " + m;
    return r;
  };
  if (::access(path.c_str(), R_OK) != 0)
    return fail(ScanStatus::kCannotRead, std::string("cannot open: ") + std::strerror(errno));
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  // PCL's own complaints go to stderr; ours say the same in one line.
  const detail::ScopedPclQuiet quiet;
  if (reader.readHeader(path, header, origin, orientation, version, data_type, data_idx) != 0)
    return fail(ScanStatus::kCannotRead, "not a readable PCD file");
  const uint64_t points = uint64_t(header.width) * header.height;
  if (points == 0) return fail(ScanStatus::kEmpty, "the cloud has no points");
  if (points > options.max_points)
    return fail(ScanStatus::kTooLarge, std::to_string(points) + " points, more than the limit of " +
                                           std::to_string(options.max_points) + " (a scan has ~300 000)");
  bool has_xyz[3] = {false, false, false};
  for (const auto& f : header.fields)
    for (int k = 0; k < 3; ++k) has_xyz[k] = has_xyz[k] || f.name == std::string(1, char('x' + k));
  if (!has_xyz[0] || !has_xyz[1] || !has_xyz[2]) return fail(ScanStatus::kCannotRead, "the cloud has no x y z fields");
  if (data_type == 1) {  // binary: the size is known from the header
    struct stat st {};
    const uint64_t need = uint64_t(data_idx) + points * header.point_step;
    if (::stat(path.c_str(), &st) == 0 && uint64_t(st.st_size) < need)
      return fail(ScanStatus::kCannotRead, "truncated: the header announces " + std::to_string(points) + " points (" +
                                               std::to_string(need) + " bytes), the file has " +
                                               std::to_string(st.st_size) + " bytes");
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  if (reader.read(path, cloud) != 0 || cloud.size() != points)
    return fail(ScanStatus::kCannotRead, "PCL could not read the points (corrupt or truncated data)");
  scan->width = int(cloud.width);
  scan->height = int(cloud.height);
  scan->points_C.resize(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    Eigen::Vector3f q(p.x, p.y, p.z);
    // Infinities and absurd coordinates are no measurement.
    if (!q.allFinite() || q.cwiseAbs().maxCoeff() > 1e4f)
      q = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    scan->points_C[i] = q;
  }
  if (scan->CountValid() == 0) return fail(ScanStatus::kNoValidPoints, "every point is NaN");
  // PCD's default VIEWPOINT (0 0 0 1 0 0 0) is indistinguishable from a real
  // identity pose, so look at the header text for the field itself.
  std::ifstream in(path, std::ios::binary);
  std::string line;
  bool viewpoint = false;
  for (int k = 0; k < 20 && std::getline(in, line); ++k)
    if (line.rfind("VIEWPOINT", 0) == 0) viewpoint = true;
  scan->has_viewpoint = viewpoint;
  scan->X_WC = Eigen::Isometry3d::Identity();
  if (viewpoint) {
    scan->X_WC.translation() = origin.head<3>().cast<double>();
    scan->X_WC.linear() = orientation.cast<double>().normalized().toRotationMatrix();
  } else {
    r.warning =
        path + ": no VIEWPOINT in the header: the camera pose is assumed to be the identity (world = camera frame)";
  }
  return r;
}

bool ScanPcdBytes(const ScanCloud& scan, const std::vector<int>* indices, std::string* bytes, std::string* error) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  auto point = [](const Eigen::Vector3f& p) { return pcl::PointXYZ(p.x(), p.y(), p.z()); };
  if (indices) {
    cloud.reserve(indices->size());
    for (int i : *indices) cloud.push_back(point(scan.points_C[size_t(i)]));
    cloud.width = uint32_t(cloud.size());
    cloud.height = 1;
  } else {
    for (const Eigen::Vector3f& p : scan.points_C) cloud.push_back(point(p));
    cloud.width = uint32_t(scan.width);
    cloud.height = uint32_t(scan.height);
    cloud.is_dense = false;
  }
  cloud.sensor_origin_ << scan.X_WC.translation().cast<float>(), 0.0f;
  cloud.sensor_orientation_ = Eigen::Quaternionf(Eigen::Quaterniond(scan.X_WC.linear()).normalized().cast<float>());
  // PCL writes binary PCD only to a path: a private temporary, read back
  // into memory so that callers can land several files together.
  char temp[] = "/tmp/graspdb_points_XXXXXX";
  const int fd = ::mkstemp(temp);
  if (fd < 0) {
    *error = std::string("cannot create a temporary file: ") + std::strerror(errno);
    return false;
  }
  ::close(fd);
  if (cloud.empty() ? pcl::io::savePCDFileASCII(temp, cloud) != 0 : pcl::io::savePCDFileBinary(temp, cloud) != 0) {
    ::unlink(temp);
    *error = "PCL could not write the points";
    return false;
  }
  std::ifstream in(temp, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  ::unlink(temp);
  *bytes = out.str();
  return true;
}

bool WritePointsPcd(const std::string& path, const ScanCloud& scan, const std::vector<int>& indices,
                    std::string* error) {
  std::string bytes;
  if (!ScanPcdBytes(scan, &indices, &bytes, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return schema::WriteFileAtomically(path, bytes, error);
}

}  // namespace graspdb::io

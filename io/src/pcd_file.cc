// Scan clouds: PCD input/output (PCL io, a private dependency) and intrinsics.
#include "graspdb/runtime/scan.h"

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

#include "graspdb/schema/file_io.h"
#include "pcl_quiet.h"

namespace graspdb::runtime {

std::size_t ScanCloud::CountValid() const {
  std::size_t n = 0;
  for (const auto& p : points_C) n += p.allFinite();
  return n;
}

bool CameraIntrinsics::Project(const Eigen::Vector3d& p, int* u, int* v) const {
  if (!(p.z() > 1e-6)) return false;
  const double fu = fx * p.x() / p.z() + cx, fv = fy * p.y() / p.z() + cy;
  const long ru = std::lround(fu), rv = std::lround(fv);
  if (ru < 0 || rv < 0 || ru >= width || rv >= height) return false;
  *u = int(ru);
  *v = int(rv);
  return true;
}

bool EstimateIntrinsics(const ScanCloud& scan, CameraIntrinsics* K) {
  if (!scan.organized()) return false;
  // Two independent 2-parameter fits: u z = fx x + cx z, v z = fy y + cy z.
  Eigen::Matrix2d Au = Eigen::Matrix2d::Zero(), Av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = Eigen::Vector2d::Zero();
  size_t n = 0;
  for (int v = 0; v < scan.height; v += 3)
    for (int u = 0; u < scan.width; u += 3) {
      const Eigen::Vector3f& p = scan.points_C[size_t(v) * size_t(scan.width) + size_t(u)];
      if (!p.allFinite() || p.z() <= 0) continue;
      const Eigen::Vector2d ru(p.x(), p.z()), rv(p.y(), p.z());
      Au += ru * ru.transpose();
      bu += ru * (u * p.z());
      Av += rv * rv.transpose();
      bv += rv * (v * p.z());
      ++n;
    }
  if (n < 100) return false;
  const Eigen::Vector2d su = Au.ldlt().solve(bu), sv = Av.ldlt().solve(bv);
  if (!su.allFinite() || !sv.allFinite() || !(su.x() > 10 && sv.x() > 10)) return false;
  K->width = scan.width;
  K->height = scan.height;
  K->fx = su.x();
  K->cx = su.y();
  K->fy = sv.x();
  K->cy = sv.y();
  return true;
}

const char* ScanStatusToString(ScanStatus s) {
  switch (s) {
    case ScanStatus::kOk:
      return "ok";
    case ScanStatus::kCannotRead:
      return "cannot read";
    case ScanStatus::kEmpty:
      return "empty cloud";
    case ScanStatus::kNoValidPoints:
      return "no valid points";
    case ScanStatus::kTooLarge:
      return "too large";
    case ScanStatus::kBadValues:
      return "bad values";
  }
  return "unknown";
}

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

bool WritePointsPcd(const std::string& path, const ScanCloud& scan, const std::vector<int>& indices,
                    std::string* error) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.reserve(indices.size());
  for (int i : indices) {
    const Eigen::Vector3f& p = scan.points_C[size_t(i)];
    cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  cloud.width = uint32_t(cloud.size());
  cloud.height = 1;
  cloud.sensor_origin_ << scan.X_WC.translation().cast<float>(), 0.0f;
  cloud.sensor_orientation_ = Eigen::Quaternionf(Eigen::Quaterniond(scan.X_WC.linear()).cast<float>());
  std::ostringstream bytes;
  // PCL writes binary PCD only to a path: stage it in /tmp, then land it atomically.
  char temp[] = "/tmp/graspdb_points_XXXXXX";
  const int fd = ::mkstemp(temp);
  if (fd < 0) {
    *error = path + ": cannot create a temporary file";
    return false;
  }
  ::close(fd);
  if (cloud.empty() ? pcl::io::savePCDFileASCII(temp, cloud) != 0 : pcl::io::savePCDFileBinary(temp, cloud) != 0) {
    ::unlink(temp);
    *error = path + ": PCL could not write the points";
    return false;
  }
  std::ifstream in(temp, std::ios::binary);
  bytes << in.rdbuf();
  ::unlink(temp);
  return schema::WriteFileAtomically(path, bytes.str(), error);
}

}  // namespace graspdb::runtime

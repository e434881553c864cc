// Scan files: PCD through PCL, PNG through libpng, JSON through nlohmann.
#include "graspdb/sim/scan_io.h"

#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <nlohmann/json.hpp>

#include "graspdb/schema/file_io.h"

namespace graspdb::sim {
namespace {

nlohmann::json Matrix4(const Eigen::Isometry3d& X) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 4; ++c) row.push_back(X.matrix()(r, c));
    rows.push_back(row);
  }
  return rows;
}

std::string EncodePng(int width, int height, const std::vector<unsigned char>& rgb) {
  std::string out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (!png || !info) throw SimError("libpng: out of memory");
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw SimError("libpng: encoding failed");
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
      },
      nullptr);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int v = 0; v < height; ++v)
    png_write_row(png, const_cast<png_bytep>(rgb.data() + size_t(v) * size_t(width) * 3));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

// Turbo-like colour ramp, t in [0, 1] (near = red ... far = blue).
void Ramp(double t, unsigned char* rgb) {
  t = std::clamp(t, 0.0, 1.0);
  const double r = std::clamp(1.5 - std::abs(4 * t - 1), 0.0, 1.0);
  const double g = std::clamp(1.5 - std::abs(4 * t - 2), 0.0, 1.0);
  const double b = std::clamp(1.5 - std::abs(4 * t - 3), 0.0, 1.0);
  rgb[0] = static_cast<unsigned char>(255 * r);
  rgb[1] = static_cast<unsigned char>(255 * g);
  rgb[2] = static_cast<unsigned char>(255 * b);
}

std::string PcdBytes(const Scan& scan) {
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const Camera& c = scan.camera;
  cloud.width = uint32_t(c.width);
  cloud.height = uint32_t(c.height);
  cloud.is_dense = false;
  cloud.points.resize(size_t(c.width) * size_t(c.height));
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const size_t i = size_t(v) * size_t(c.width) + size_t(u);
      const float z = scan.depth[i];
      pcl::PointXYZ& p = cloud.points[i];
      if (!std::isfinite(z)) {
        p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      p.x = float((u - c.cx) * z / c.fx);
      p.y = float((v - c.cy) * z / c.fy);
      p.z = z;
    }
  cloud.sensor_origin_ = Eigen::Vector4f(float(c.X_WC.translation().x()), float(c.X_WC.translation().y()),
                                         float(c.X_WC.translation().z()), 0.0f);
  cloud.sensor_orientation_ = Eigen::Quaternionf(Eigen::Quaterniond(c.X_WC.linear()).normalized().cast<float>());
  // PCL writes to a path: a private temporary, read back into memory so the
  // scan files can land together.
  char temp[] = "/tmp/graspdb_scan_XXXXXX";
  const int fd = ::mkstemp(temp);
  if (fd < 0) throw SimError(std::string("cannot create a temporary file: ") + std::strerror(errno));
  ::close(fd);
  if (pcl::io::savePCDFileBinary(temp, cloud) != 0) {
    ::unlink(temp);
    throw SimError("PCL could not write the scan");
  }
  std::ifstream in(temp, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  ::unlink(temp);
  return bytes.str();
}

}  // namespace

std::string TruthJson(const Scan& scan) {
  const Camera& c = scan.camera;
  nlohmann::json j;
  j["camera"] = {{"width", c.width}, {"height", c.height},     {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx},
                 {"cy", c.cy},       {"X_WC", Matrix4(c.X_WC)}};
  nlohmann::json objects = nlohmann::json::array();
  for (const Scan::Truth& t : scan.truth)
    objects.push_back({{"model", t.model},
                       {"X_WO", Matrix4(t.X_WO)},
                       {"visible_fraction", t.visible_fraction},
                       {"visible_points", t.visible_points}});
  j["objects"] = objects;
  return j.dump(2) + "\n";
}

std::string DepthPng(const Scan& scan) {
  const int W = scan.camera.width, H = scan.camera.height;
  float lo = INFINITY, hi = -INFINITY;
  for (float z : scan.depth)
    if (std::isfinite(z)) {
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  std::vector<unsigned char> rgb(size_t(W) * size_t(H) * 3, 0);
  for (size_t i = 0; i < scan.depth.size(); ++i)
    if (std::isfinite(scan.depth[i])) Ramp((scan.depth[i] - lo) / std::max(hi - lo, 1e-6f), &rgb[3 * i]);
  return EncodePng(W, H, rgb);
}

std::string LabelPng(const Scan& scan) {
  const int W = scan.camera.width, H = scan.camera.height;
  std::vector<unsigned char> rgb(size_t(W) * size_t(H) * 3, 0);
  for (size_t i = 0; i < scan.depth.size(); ++i) {
    const uint16_t l = scan.clean.label[i];
    if (l == kNoLabel || !std::isfinite(scan.depth[i])) continue;
    if (l == 0) {
      rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = 110;
      continue;
    }
    Ramp(std::fmod(l * 0.618033988749895, 1.0), &rgb[3 * i]);  // golden-ratio hues: neighbours differ
  }
  return EncodePng(W, H, rgb);
}

void WriteScanPcd(const std::string& path, const Scan& scan) {
  std::string error;
  if (!schema::WriteFileAtomically(path, PcdBytes(scan), &error)) throw SimError(error);
}

void PrepareOutputDirectory(const std::string& directory) {
  if (::mkdir(directory.c_str(), 0755) != 0 && errno != EEXIST)
    throw SimError(directory + ": cannot create the output directory: " + std::strerror(errno));
  struct stat st {};
  if (::stat(directory.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw SimError(directory + ": not a directory");
  const std::string probe = directory + "/.graspsim_probe_XXXXXX";
  std::vector<char> name(probe.begin(), probe.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw SimError(directory + ": cannot write files there: " + std::strerror(errno));
  ::close(fd);
  ::unlink(name.data());
}

void WriteScanFiles(const std::string& directory, const Scan& scan) {
  PrepareOutputDirectory(directory);
  std::string error;
  if (!schema::WriteFilesAtomically({{directory + "/scan.pcd", PcdBytes(scan)},
                                     {directory + "/truth.json", TruthJson(scan)},
                                     {directory + "/depth.png", DepthPng(scan)},
                                     {directory + "/labels.png", LabelPng(scan)}},
                                    &error))
    throw SimError(error);
}

}  // namespace graspdb::sim

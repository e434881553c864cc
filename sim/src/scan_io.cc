// Scan files: PCD and PNG through graspdb::io, JSON through nlohmann.
#include "graspdb/sim/scan_io.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "graspdb/detail/json_pose.h"
#include "graspdb/io/json_output.h"
#include "graspdb/io/pcd_file.h"
#include "graspdb/io/png_file.h"
#include "graspdb/schema/file_io.h"

namespace graspdb::sim {
namespace {

using json = graspdb::detail::OrderedJson;
constexpr auto Matrix4 = graspdb::detail::JsonMatrix4;

std::string EncodePng(int width, int height, const std::vector<unsigned char>& rgb) {
  std::string png, error;
  if (!io::EncodePngRgb(width, height, rgb, &png, &error)) throw SimError(error);
  return png;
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
  std::string bytes, error;
  if (!io::ScanPcdBytes(ToScanCloud(scan), nullptr, &bytes, &error)) throw SimError(error);
  return bytes;
}

}  // namespace

std::string TruthJson(const Scan& scan) {
  const primitives::Camera& c = scan.camera.camera;
  json j = graspdb::detail::JsonHeader(kTruthFormat, {"W", "C", "O"});
  const json camera = {{"width", c.width},
                       {"height", c.height},
                       {"fx", c.fx},
                       {"fy", c.fy},
                       {"cx", c.cx},
                       {"cy", c.cy},
                       {"X_WC", Matrix4(scan.camera.X_WC)}};
  j["camera"] = camera;
  json objects = json::array();
  for (const Scan::Truth& t : scan.truth) {
    const json object = {{"model", t.model},
                         {"X_WO", Matrix4(t.X_WO)},
                         {"visible_fraction", t.visible_fraction},
                         {"visible_points", t.visible_points}};
    objects.push_back(object);
  }
  j["objects"] = objects;
  return j.dump(2) + "\n";
}

std::string DepthPng(const Scan& scan) {
  const int W = scan.camera.camera.width, H = scan.camera.camera.height;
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
  const int W = scan.camera.camera.width, H = scan.camera.camera.height;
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

// A depth scan as the runtime takes it: points in the camera frame C
// (+z forward, +x right, +y down) and the camera's pose in the world W.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspdb::runtime {

struct ScanCloud {
  int width = 0;                          // points per row
  int height = 0;                         // rows; 1 for an unorganized cloud
  std::vector<Eigen::Vector3f> points_C;  // row-major; NaN where the sensor saw nothing
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  bool has_viewpoint = false;  // false: X_WC was not given and is assumed identity

  std::size_t size() const { return points_C.size(); }
  bool organized() const { return height > 1; }
  std::size_t CountValid() const;
};

// Pinhole intrinsics (pixel (u, v) centred at image coordinates (u, v)).
struct CameraIntrinsics {
  int width = 640, height = 480;
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;

  // Pixel of a point in C, or false if it is behind the camera or off the image.
  bool Project(const Eigen::Vector3d& p_C, int* u, int* v) const;
};

// Intrinsics of an organized cloud from its own points: least squares of
// u z = fx x + cx z and v z = fy y + cy z over the valid pixels. False if
// there are too few points or they do not fit a pinhole camera.
bool EstimateIntrinsics(const ScanCloud& scan, CameraIntrinsics* intrinsics);

// Kinect v1 axial depth noise, sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 m
// (Nguyen, Izadi, Lovell 2012): the scale of recognition's depth tolerances,
// and what the simulator's sensor adds.
inline double KinectAxialSigma(double z) { return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4); }

enum class ScanStatus { kOk, kCannotRead, kEmpty, kNoValidPoints, kTooLarge, kBadValues };
const char* ScanStatusToString(ScanStatus status);

struct [[nodiscard]] ScanLoadResult {
  ScanStatus status = ScanStatus::kOk;
  std::string message;  // one line naming the file and the problem
  std::string warning;  // e.g. no VIEWPOINT: identity assumed
  explicit operator bool() const { return status == ScanStatus::kOk; }
};

struct ScanLoadOptions {
  std::size_t max_points = 4000000;  // larger clouds are refused, not processed
};

// Reads a PCD file (x y z fields; organized or not; VIEWPOINT as X_WC).
// PCL's reader does the parsing; graspdb validates what it returns.
ScanLoadResult LoadScanPcd(const std::string& path, ScanCloud* scan, const ScanLoadOptions& options = {});

// Writes points (in C) as an unorganized binary PCD with the scan's
// VIEWPOINT, atomically. False with `error` on failure.
bool WritePointsPcd(const std::string& path, const ScanCloud& scan, const std::vector<int>& indices,
                    std::string* error);

}  // namespace graspdb::runtime

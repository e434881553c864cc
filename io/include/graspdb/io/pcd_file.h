// Point Cloud Data files (PCL's io, which pulls in VTK: kept out of the
// runtime): scans in, scans (as bytes, for callers that land several files together)
// and background clouds out. A PCD's VIEWPOINT is
// the camera pose X_WC (translation, then quaternion w x y z).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "graspdb/recognition/scan_cloud.h"

namespace graspdb::io {

enum class ScanStatus { kOk, kCannotRead, kEmpty, kNoValidPoints, kTooLarge, kNotMetres };

struct [[nodiscard]] ScanLoadResult {
  ScanStatus status = ScanStatus::kOk;
  std::string message;  // one line naming the file and the problem
  std::string warning;  // e.g. no VIEWPOINT: identity assumed
  explicit operator bool() const { return status == ScanStatus::kOk; }
};

struct ScanLoadOptions {
  std::size_t max_points = 4000000;  // larger clouds are refused, not processed
  // Bytes of decoded point data (points x bytes per point, from the header)
  // that a file may announce; checked before PCL allocates. Default 256 MiB:
  // a 640 x 480 scan with x y z rgb takes 4.9 MB, 4 million such points 64 MB.
  std::size_t max_point_bytes = std::size_t(256) << 20;
  // Median distance of the valid points from the camera above which the
  // cloud is taken to be in millimetres and refused (m). Default 20: a
  // depth camera over a box sees 0.5-5 m; the same scan in mm is ~1000.
  double max_median_range = 20.0;
};

// Reads a PCD file (x y z fields; organized or not; VIEWPOINT as X_WC).
// PCL's reader does the parsing. graspdb first checks that the data the
// header announces fits the file, for every encoding (ascii, binary,
// binary_compressed: its block's stored sizes), so that PCL never allocates
// or decodes past what is there; then it validates what PCL returns.
ScanLoadResult LoadScanPcd(const std::string& path, recognition::ScanCloud* scan, const ScanLoadOptions& options = {});

// The bytes of a binary PCD of the scan: organized as it is, or, with
// `indices`, those points as an unorganized cloud (ASCII when there are
// none: PCL writes no empty binary cloud). False with `error` on failure.
[[nodiscard]] bool ScanPcdBytes(const recognition::ScanCloud& scan, const std::vector<int>* indices, std::string* bytes,
                                std::string* error);

// ScanPcdBytes of the points `indices` (e.g. the background that supports
// no object), written atomically.
[[nodiscard]] bool WritePointsPcd(const std::string& path, const recognition::ScanCloud& scan,
                                  const std::vector<int>& indices, std::string* error);

}  // namespace graspdb::io

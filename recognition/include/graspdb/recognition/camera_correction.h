// The camera's pose checked against the transport box in every scan
// (issue 18, item 5): the box's floor, walls, rim and the table around it
// are known solids in the world frame W, so the scan points on them tell
// where the camera really is. A calibration a few millimetres or a fraction
// of a degree off puts every recognised pose and every grasp off by as
// much; this finds it and corrects X_WC, or refuses the scan when the
// camera is further off than a correction should ever be.
#pragma once

#include <chrono>
#include <string>

#include <Eigen/Geometry>

#include "graspdb/primitives/transport_box.h"
#include "graspdb/recognition/scan_cloud.h"
#include "graspdb/schema/enum_names.h"

namespace graspdb::recognition {

struct CameraCorrectionOptions {
  // Every stride-th point of every stride-th row takes part (an organized
  // cloud; every stride^2-th point of an unorganized one): 19 200 points of
  // a 640 x 480 frame at 4, enough for a 0.1 mm estimate.
  int stride = 4;
  // Gauss-Newton iterations of the point-to-plane fit; it stops earlier
  // once a step moves the camera by less than 1 um and 1 urad.
  int iterations = 20;
  // Scan points this close to a box surface take part (m): at first wide
  // enough for the largest correction allowed (a point 1.2 m away moves by
  // max_translation + 1.2 max_rotation), then shrinking by half each
  // iteration down to final_gate, where the objects' points stay out.
  double initial_gate = 0.05;
  double final_gate = 0.008;
  // Robust weights: residuals beyond this (m, ~2 sigma of Kinect v1 at 1 m)
  // count linearly (Huber), so objects touching the floor and walls pull
  // little.
  double huber = 0.004;
  // The fit must see the box from enough sides to fix all six degrees of
  // freedom: every direction of the normal equations (rotations scaled by
  // 0.3 m) carries at least this many points' worth of unit constraint, so
  // that 2 mm of depth noise leaves it known to 2 mm / sqrt(50) = 0.3 mm.
  // A pile in the shipped 0.6 x 0.4 m box seen from 1 m gives about 320.
  double min_information = 50.0;
  // A correction beyond these is refused (kBeyondBound): the camera moved or
  // the cell file is wrong, and picking through it would be guessing.
  double max_translation = 0.015;          // m
  double max_rotation = 1.5 * M_PI / 180;  // rad
  // A correction that moves no corner of the box's inner volume (floor and
  // rim) by more than this is not applied (kWithinTolerance): the scan's
  // pose is kept as given. The fit itself is off by up to 0.4 mm and 0.06
  // degrees on simulated Kinect v1 piles (mostly about the vertical, which
  // moves the corners least), and a grasp does not notice a millimetre.
  double min_displacement = 0.001;  // m
  // Gross errors (an organized scan; its intrinsics from its own points):
  // each wall's inner face, each rim (where it is at least 4 pixels wide)
  // and the floor, sampled 1-2 cm apart, are projected into the scan at the
  // pose to be returned (corrected or kept). Where a pixel's point lies
  // more than see_through_depth (m) behind the surface, along its normal,
  // the scan sees through where the box should stand; in front of it,
  // something stands before it. A surface seen through at more than
  // max_see_through of at least min_wall_samples such pixels refuses the
  // scan (kBoxNotFound): 10 cm off, the walls' own points lie outside the
  // fit's gate and the floor alone once "corrected" a few millimetres and
  // kept the rest; 4 cm low, the floor's points fell inside the table's
  // solid and the fit moved the wrong way.
  double see_through_depth = 0.02;
  double max_see_through = 0.5;
  int min_wall_samples = 20;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

enum class CameraCorrectionStatus {
  kCorrected,        // X_WC moved onto the box the scan sees
  kWithinTolerance,  // the box is where the cell says: X_WC kept
  kTooFewBoxPoints,  // the scan does not see enough of the box: X_WC kept
  kUnobservable,     // the box points leave a direction free (e.g. only the floor): X_WC kept
  kBeyondBound,      // the camera is further off than max_translation / max_rotation: refuse the scan
  kTimeout,          // the deadline passed during the fit: X_WC kept, and the caller is late too
  kBadRequest,       // invalid options, box or scan
  kBoxNotFound,      // the scan sees through the box where the pose puts it (see max_see_through): refuse
};
inline constexpr const char* kCameraCorrectionStatusNames[] = {
    "corrected", "within tolerance", "too few box points", "unobservable", "beyond bound", "timeout", "bad request",
    "box not found"};
inline const char* CameraCorrectionStatusToString(CameraCorrectionStatus s) {
  return EnumName(kCameraCorrectionStatusNames, s);
}

struct [[nodiscard]] CameraCorrectionResult {
  CameraCorrectionStatus status = CameraCorrectionStatus::kBadRequest;
  std::string message;  // one line: what was found and what was done
  // The camera pose to use: the corrected one, or the given one where the
  // status says it was kept (kBeyondBound: the given one, not to be used).
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  // The correction the scan asks for, X_WC(corrected) = X_WW' X_WC(given),
  // whether applied or not; its size at the camera's origin.
  Eigen::Isometry3d X_WWp = Eigen::Isometry3d::Identity();
  double translation = 0;          // m, of the camera's origin
  double rotation = 0;             // rad
  double box_displacement = 0;     // m: the most it moves a corner of the box's inner volume
  int box_points = 0;              // scan points within final_gate of a box surface, at the end
  double rms_before = 0;           // m: their point-to-plane residual with the given X_WC ...
  double rms_after = 0;            // ... and with the corrected one
  double weakest_information = 0;  // the normal equations' smallest eigenvalue (see min_information)
  // The box surface (a wall's inner face, a rim, the floor) the scan sees
  // through most, at the pose to be returned: its share of seen-through
  // samples among those in view and not hidden (-1 and no name: not
  // checked, an unorganized scan or no surface in view).
  double worst_see_through = -1;
  std::string worst_surface;
  int worst_surface_samples = 0;
  // The scan may be used with X_WC (kCorrected, kWithinTolerance,
  // kTooFewBoxPoints, kUnobservable; kTimeout: as given, though the caller's
  // own deadline has passed too).
  explicit operator bool() const {
    return status != CameraCorrectionStatus::kBeyondBound && status != CameraCorrectionStatus::kBadRequest &&
           status != CameraCorrectionStatus::kBoxNotFound;
  }
};

// Fits the scan's points on the box's solids (box.Solids(): floor, walls,
// table; W as the box defines it) by a robust point-to-plane Gauss-Newton
// over the camera's pose, starting at scan.X_WC. 17-29 ms on a 640 x 480
// frame; past `deadline` it stops between iterations (kTimeout).
CameraCorrectionResult CorrectCameraPose(
    const ScanCloud& scan, const primitives::TransportBox& box, const CameraCorrectionOptions& options = {},
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max());

}  // namespace graspdb::recognition

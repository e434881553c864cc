// Verification of a placed model against the scan (DESIGN.md §1 step 6):
// model surface samples against the depth measured along their rays
// (overlap and free-space violation), scan points inside the model, models
// inside each other or through the box. Internal to graspdb::recognition.
#pragma once

#include <vector>

#include <Eigen/Geometry>

#include "graspdb/primitives/camera.h"
#include "graspdb/recognition/database.h"
#include "graspdb/recognition/recognition.h"
#include "graspdb/recognition/scan_cloud.h"

namespace graspdb::recognition::detail {

// The scan as a depth image in C, and for each pixel the scan point there.
struct DepthView {
  primitives::Camera K;
  std::vector<float>* depth = nullptr;
  std::vector<int> pixel_to_point;  // -1 where none (unorganized clouds only)
  bool organized = false;
  float At(int u, int v) const { return (*depth)[size_t(v) * size_t(K.width) + size_t(u)]; }
};

// Fills view->depth (the caller's buffer) from the scan: the cloud itself
// when it is organized with the camera's size, else a z-buffer of its points.
void BuildDepthView(const ScanCloud& scan, DepthView* view);

struct Verification {
  int supported = 0, violated = 0, occluded = 0, unknown = 0;
  double overlap = 0.0, free_space = 0.0, inside = 0.0;
  std::vector<int> pixels;  // pixels of the supported samples
  double Score() const { return overlap * (1.0 - free_space); }
};

// Places the model's surface samples with X_WO and compares each sample
// that faces the sensor with the depth measured along its ray; with
// `stride` k only every k-th sample (a coarse look: counts about 1/k).
Verification Verify(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_CW,
                    const DepthView& view, const RecognitionOptions& options, int stride = 1);

// How well the placed model's sensor-facing samples agree with the
// measured depth: the mean of min(r^2, cap^2) over samples, r the depth
// difference in units of the sensor noise, samples behind something else
// left out. Finer than Verify's in-or-out count: it tells two nearly right
// poses apart (one slid by 2 mm along a can, one turned by 2 degrees).
double DepthResidual(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_CW,
                     const DepthView& view, const RecognitionOptions& options);

// The share of points[indices] more than `tau` inside the placed model.
double InsideShare(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO,
                   const primitives::OrientedPoints& points, const std::vector<int>& indices, double tau);

// The share of the placed model's surface samples that lie more than
// `depth` inside an accepted object (its distance grid). `radius` is the
// model's bounding radius, bounding_radii those of the databases.
double PenetratesAccepted(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO, double radius,
                          const std::vector<RecognizedObject>& accepted, const std::vector<const Database*>& databases,
                          const std::vector<double>& bounding_radii, double depth);

// A model's surface samples grouped by cells of a grid in O, each cell with
// a sphere about its samples: a test that a whole cell passes or fails
// decides for all its samples at once.
struct SampleCells {
  std::vector<Eigen::Vector3d> centre_O;
  std::vector<double> radius;
  std::vector<std::vector<uint32_t>> members;  // sample indices
};
SampleCells GroupSamples(const schema::ArtifactView& model, double cell);
inline constexpr double kSampleCell = 0.02;  // m: Database's cells (a few per primitive, most wholly in or out)

// Share of the model's surface samples that a pose puts through the box's
// floor or walls (more than `slack` outside the workspace's sides and floor).
// Counted by `cells` (GroupSamples of the same model), exactly: each sample
// is tested only in cells that straddle a side.
double OutsideWorkspace(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO,
                        const Eigen::AlignedBox3d& box, double slack, const SampleCells& cells);

// ICP (icp_refinement.h) of the scan points within `radius` of the placed
// model onto its samples. Only scan points near the surface and facing as
// it does take part: a neighbour in contact would drag the model towards it.
Eigen::Isometry3d RefineIcp(const schema::ArtifactView& model, const Eigen::Isometry3d& X_WO,
                            const primitives::OrientedPoints& scene, double radius, const RecognitionOptions& options);

}  // namespace graspdb::recognition::detail

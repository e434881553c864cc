// Value types of a grasp database artifact: what the compiler produces, what
// the writer serializes and what the runtime reads back. Every pose and point
// is in the object frame O (the mesh's own frame after the compiler's scale)
// unless its name says otherwise; units are metres and radians.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspdb {

enum class PrimitiveType : uint32_t { kPlane = 1, kCylinder = 2, kSphere = 3 };
const char* PrimitiveTypeToString(PrimitiveType type);

// One shape primitive with exact parameters and its extent on the object.
struct Primitive {
  PrimitiveType type = PrimitiveType::kPlane;
  // plane: centroid of the extent polygon; cylinder: midpoint of the axis
  // segment covered by the surface; sphere: centre.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  // plane: unit outward normal; cylinder: unit axis (sign canonical, see
  // FORMAT.md); sphere: zero.
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  // plane: in-plane u axis of the polygon frame; cylinder: unit radial
  // direction where the grasp angle phi is zero; sphere: zero.
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
  double radius = 0.0;       // cylinder, sphere
  double half_length = 0.0;  // cylinder: half the covered axis interval
  double area = 0.0;         // surface area the primitive supports (m^2)
  double fit_rms = 0.0;      // RMS point distance of the least-squares fit (m)
  // plane: convex extent polygon in (u, v) = (reference, direction x
  // reference) coordinates around `position`, counter-clockwise seen from
  // outside. Empty for other types.
  std::vector<Eigen::Vector2d> polygon;

  // The in-plane v axis of a plane's polygon frame.
  Eigen::Vector3d PlaneV() const { return direction.cross(reference); }
};

// Pose-invariant attributes of a pair of neighbouring primitives. The pair is
// ordered so that type(a) <= type(b) (and a < b for equal types); FORMAT.md
// defines each attribute per type pair.
struct PrimitiveEdge {
  uint32_t a = 0;
  uint32_t b = 0;
  double angle = 0.0;       // between directions (rad)
  double distance = 0.0;    // between axes / centres / planes (m)
  double position_a = 0.0;  // along a's axis, from a's midpoint (m)
  double position_b = 0.0;  // along b's axis, from b's midpoint (m)
  double gap = 0.0;         // closest distance between the two surfaces' samples (m)
};

enum class SymmetryKind : uint32_t { kContinuousRotation = 1, kDiscreteRotation = 2 };
const char* SymmetryKindToString(SymmetryKind kind);

// A rotation of the object onto itself about the line through `point` along
// `axis`: by any angle (continuous) or by `angle` (discrete).
struct Symmetry {
  SymmetryKind kind = SymmetryKind::kDiscreteRotation;
  uint32_t order = 0;  // discrete: smallest n with n * angle = 2 pi; 0 continuous
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double angle = 0.0;     // discrete rotation angle (rad); 0 for continuous
  double residual = 0.0;  // RMS surface distance of the confirmed transform (m)

  // X_OO': maps the object onto itself (for continuous symmetries, by `theta`).
  Eigen::Isometry3d Transform(double theta) const;
  Eigen::Isometry3d Transform() const { return Transform(angle); }
};

// Limits on the work one artifact can cause at run time (FORMAT.md
// "Limits"): Pick tries every grasp in every symmetric pose of its object.
// The reader refuses an artifact beyond them, and the writer (so graspc)
// validates with the reader, so it never writes one.
inline constexpr uint32_t kMaxSymmetryOrder = 60;        // the largest finite rotation group of a body: 60
inline constexpr size_t kMaxDiscreteSymmetries = 59;     // its non-identity elements, each listed once
inline constexpr size_t kMaxContinuousSymmetries = 3;    // a lone sphere lists three axes
inline constexpr uint64_t kMaxGraspCopies = 100000;      // grasps x discrete symmetric poses

// The object's discrete symmetric poses: the identity and each listed
// discrete symmetry (FORMAT.md: every non-identity element is listed).
std::size_t DiscreteSymmetricPoses(const std::vector<Symmetry>& symmetries);

enum class GraspKind : uint32_t {
  kCylinderSide = 1,  // approach perpendicular to the axis (or tilted along it, 1.1), close across it
  kCylinderEnd = 2,   // approach along the axis onto an end (or tilted from it, 1.2), close across it
  kSphere = 3,        // approach towards the centre
  kPlanePair = 4,     // close across two opposing parallel planes
};
const char* GraspKindToString(GraspKind kind);

inline constexpr uint32_t kNoPrimitive = 0xFFFFFFFFu;

// One grasp of the parallel-jaw gripper on the object. Gripper frame G: +z is
// the approach direction, +y the closing direction, origin between the
// fingertips.
struct Grasp {
  GraspKind kind = GraspKind::kCylinderSide;
  uint32_t primitive = 0;             // source primitive
  uint32_t secondary = kNoPrimitive;  // the opposing plane of a plane pair
  // Sampling parameters on the source primitive (FORMAT.md, per kind): with
  // kind and primitive they form the grasp's stable key.
  Eigen::Vector3d parameters = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();    // grasp pose
  Eigen::Isometry3d X_OPre = Eigen::Isometry3d::Identity();  // pre-grasp pose
  double width = 0.0;                                        // object width between the jaws at closure (m)
  double score = 0.0;                                        // preference in [0, 1], higher first

  // Stable, human-readable key, e.g. "cylinder_side/p0/t=+0.0200/phi=090.0".
  std::string Key() const;
  // A cylinder grasp whose approach is tilted about its closing axis
  // (parameters.z(), rad): a side grasp leaning along the axis (format 1.1)
  // or an end grasp leaning away from it (format 1.2).
  bool Tilted() const {
    return (kind == GraspKind::kCylinderSide || kind == GraspKind::kCylinderEnd) && parameters.z() != 0;
  }
};

// An axis-aligned box of the gripper's collision geometry in the G frame.
struct GripperBox {
  Eigen::Vector3d center_G = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

// A parallel-jaw gripper: a palm box and two finger boxes that slide along y.
struct Gripper {
  std::string name;
  double max_opening = 0.0;                                // largest jaw distance (m)
  double clearance = 0.0;                                  // approach opening = width + clearance (m)
  double pre_grasp_standoff = 0.0;                         // pre-grasp distance back along -z (m)
  Eigen::Vector3d finger_size = Eigen::Vector3d::Zero();   // x width, y thickness, z length
  double pad_length = 0.0;                                 // contact pad length from the fingertip along -z (m)
  Eigen::Vector3d palm_size = Eigen::Vector3d::Zero();     // x, y, z; behind the fingers
  Eigen::Isometry3d X_FG = Eigen::Isometry3d::Identity();  // TCP in the robot flange frame

  // The jaws' opening on the approach to a grasp of `width`: width plus the
  // clearance. The compiler keeps only grasps where this fits max_opening.
  double ApproachOpening(double width) const { return width + clearance; }
  // Collision boxes with the jaws `opening` apart: palm, left finger (-y), right finger (+y).
  std::vector<GripperBox> CollisionBoxes(double opening) const;
};

// A point on the object's surface with its outward unit normal.
struct SurfaceSample {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
};

// Read-only view of a signed-distance grid whose values may live in a loaded
// file (not necessarily 4-byte aligned, so values are read with memcpy).
// Cell (i, j, k) is centred at origin + voxel * (i, j, k); x varies fastest;
// negative inside the object.
struct DistanceGridView {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double voxel = 0.0;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  const unsigned char* values = nullptr;  // dims.prod() little-endian float32

  float Value(int i, int j, int k) const;
  // Trilinear interpolation; outside the grid, the nearest border value plus
  // the distance to the grid's box (keeps the sign and stays a lower bound).
  // A non-finite point gives +infinity.
  double SignedDistance(const Eigen::Vector3d& p_O) const;
};

// The owning form of a signed-distance grid.
struct DistanceGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double voxel = 0.0;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  std::vector<float> values;

  DistanceGridView View() const;
};

// Read-only view of surface samples stored in a loaded file.
struct SurfaceSamplesView {
  const unsigned char* data = nullptr;  // count records of 6 little-endian float32
  std::size_t count = 0;

  std::size_t size() const { return count; }
  SurfaceSample operator[](std::size_t i) const;
};

// Free-form facts about how the artifact was made, sorted by key.
using MetaEntries = std::vector<std::pair<std::string, std::string>>;

// The value of `key` in `meta`, or empty.
std::string FindMeta(const MetaEntries& meta, std::string_view key);

// The records an artifact holds as values, whether owned (Artifact) or read
// from loaded bytes (schema::ArtifactView, which decodes these and leaves the
// large arrays in place).
struct ArtifactRecords {
  MetaEntries meta;
  Gripper gripper;
  std::vector<Primitive> primitives;
  std::vector<PrimitiveEdge> edges;
  std::vector<Symmetry> symmetries;
  std::vector<Grasp> grasps;

  // The value of a meta key, or empty.
  std::string Meta(std::string_view key) const;
};

// Everything an artifact holds, as owning values.
struct Artifact : ArtifactRecords {
  std::vector<SurfaceSample> surface;
  DistanceGrid distance_grid;
};

}  // namespace graspdb

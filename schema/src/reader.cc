// Validation and decoding of format 1.x. Nothing is read before the bytes it
// lies in are known to be inside the file; see FORMAT.md "Validation".
#include "graspdb/schema/reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "codec.h"
#include "graspdb/schema/checksum.h"
#include "graspdb/schema/enum_names.h"
#include "graspdb/schema/writer.h"
#include "layout.h"

namespace graspdb::schema {
namespace {

using namespace layout;

LoadResult Fail(LoadStatus status, std::string message) { return LoadResult{status, std::move(message)}; }

std::string TagName(uint32_t tag) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = char((tag >> (8 * i)) & 0xFF);
    s += (c >= 0x20 && c < 0x7F) ? c : '?';
  }
  return s;
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// A value that must be positive stays so as the writer stores it (FORMAT.md
// "Canonical values"): what the reader accepts, the writer can write again.
bool StoredPositive(double v) { return std::isfinite(v) && CanonicalF64(v) > 0; }
bool IsUnit(const Eigen::Vector3d& v, double tol = 1e-6) { return v.allFinite() && std::abs(v.norm() - 1.0) <= tol; }

// A proper rigid transform: finite, orthonormal rotation with det +1.
bool IsRigid(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  if (!R.allFinite() || !X.translation().allFinite()) return false;
  if ((R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6) return false;
  return R.determinant() > 0;
}

struct SectionRef {
  const unsigned char* data = nullptr;
  uint64_t size = 0;
  uint32_t record_size = 0;
  uint32_t record_count = 0;
};

// Checks a fixed-record section: record size at least the 1.0 size, a
// multiple of 8 (or exactly 4 for scalar arrays) and size == count * size.
LoadResult CheckRecords(const char* name, const SectionRef& s, uint32_t min_record_size) {
  const bool size_ok = s.record_size >= min_record_size && (s.record_size % 8 == 0 || s.record_size == min_record_size);
  if (!size_ok)
    return Fail(LoadStatus::kBadSection, std::string("section ") + name + ": record size " +
                                             std::to_string(s.record_size) + ", expected at least " +
                                             std::to_string(min_record_size));
  if (uint64_t(s.record_size) * s.record_count != s.size)
    return Fail(LoadStatus::kBadSection, std::string("section ") + name + ": " + std::to_string(s.size) +
                                             " bytes for " + std::to_string(s.record_count) + " records of " +
                                             std::to_string(s.record_size) + " bytes");
  return {};
}

LoadResult BadValue(const char* what, size_t index, const std::string& detail) {
  return Fail(LoadStatus::kBadValue, std::string(what) + " " + std::to_string(index) + ": " + detail);
}

// Checks a fixed-record section, then decodes each record with
// `decode(Decoder*, T*, index)`, which returns an error or {}.
template <typename T, typename DecodeFn>
LoadResult DecodeEach(const char* name, const SectionRef& s, uint32_t min_record_size, std::vector<T>* out,
                      DecodeFn decode) {
  if (LoadResult r = CheckRecords(name, s, min_record_size); !r) return r;
  out->assign(s.record_count, T{});
  for (uint32_t i = 0; i < s.record_count; ++i) {
    codec::Decoder d(s.data + uint64_t(i) * s.record_size);
    if (LoadResult r = decode(&d, &(*out)[i], i); !r) return r;
  }
  return {};
}

// Well-formed UTF-8 (shortest forms, no surrogates, at most U+10FFFF).
bool IsUtf8(const std::string& s) {
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const size_t n = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xE ? 2 : (c >> 3) == 0x1E ? 3 : 4;
    if (n == 4 || i + n >= s.size()) return false;  // not a lead byte, or cut short
    uint32_t cp = n == 0 ? c : n == 1 ? (c & 0x1F) : n == 2 ? (c & 0x0F) : (c & 0x07);
    for (size_t k = 1; k <= n; ++k) {
      const unsigned char cc = static_cast<unsigned char>(s[i + k]);
      if ((cc >> 6) != 0x2) return false;
      cp = (cp << 6) | (cc & 0x3F);
    }
    const uint32_t min_cp[] = {0, 0x80, 0x800, 0x10000};
    if (cp < min_cp[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += n + 1;
  }
  return true;
}

LoadResult DecodeMeta(const SectionRef& s, MetaEntries* meta) {
  if (s.record_size != 0)
    return Fail(LoadStatus::kBadSection,
                "section META: record size " + std::to_string(s.record_size) + ", expected 0 (variable-size entries)");
  uint64_t pos = 0;
  meta->clear();
  for (uint32_t i = 0; i < s.record_count; ++i) {
    if (s.size - pos < 8)
      return Fail(LoadStatus::kBadSection, "section META: entry " + std::to_string(i) + " runs past the section");
    const uint32_t key_len = Load<uint32_t>(s.data + pos);
    const uint32_t value_len = Load<uint32_t>(s.data + pos + 4);
    const uint64_t end = pos + 8 + uint64_t(key_len) + value_len;
    if (key_len == 0 || key_len > 128 || value_len > 65536 || end > s.size)
      return Fail(LoadStatus::kBadSection, "section META: entry " + std::to_string(i) + " has key length " +
                                               std::to_string(key_len) + " and value length " +
                                               std::to_string(value_len) +
                                               " (keys 1..128, values up to 65536 bytes, within the section)");
    std::string key(reinterpret_cast<const char*>(s.data + pos + 8), key_len);
    std::string value(reinterpret_cast<const char*>(s.data + pos + 8 + key_len), value_len);
    for (char c : key)
      if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-'))
        return BadValue("meta entry", i, "key has a character outside [a-z0-9._-]");
    for (unsigned char c : value)
      if (c < 0x20 || c == 0x7F) return BadValue("meta entry", i, "value of '" + key + "' has a control character");
    if (!IsUtf8(value)) return BadValue("meta entry", i, "value of '" + key + "' is not UTF-8");
    if (!meta->empty() && !(meta->back().first < key))
      return BadValue("meta entry", i, "key '" + key + "' is not in strictly ascending order");
    const uint64_t padded = AlignUp8(end);
    if (padded > s.size)
      return Fail(LoadStatus::kBadSection,
                  "section META: padding of entry " + std::to_string(i) + " runs past the section");
    for (uint64_t p = end; p < padded; ++p)
      if (s.data[p] != 0)
        return Fail(LoadStatus::kBadSection, "section META: non-zero padding after entry " + std::to_string(i));
    meta->emplace_back(std::move(key), std::move(value));
    pos = padded;
  }
  if (pos != s.size)
    return Fail(LoadStatus::kBadSection,
                "section META: " + std::to_string(s.size - pos) + " bytes after the last entry");
  const auto name = std::find_if(meta->begin(), meta->end(), [](const auto& kv) { return kv.first == "name"; });
  if (name == meta->end() || name->second.empty())
    return Fail(LoadStatus::kBadValue, "meta: the 'name' entry is missing or empty");
  return {};
}

LoadResult DecodeGripper(const SectionRef& s, Gripper* g) {
  if (LoadResult r = CheckRecords("GRIP", s, kGripperRecordSize); !r) return r;
  if (s.record_count != 1)
    return Fail(LoadStatus::kBadSection, "section GRIP: " + std::to_string(s.record_count) + " records, expected 1");
  codec::Decoder d(s.data);
  g->max_opening = d.F64();
  g->clearance = d.F64();
  g->pre_grasp_standoff = d.F64();
  g->finger_size = d.Vec3();
  g->pad_length = d.F64();
  g->palm_size = d.Vec3();
  g->X_FG = d.Pose();
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (!in(g->max_opening, 1e-4, 1.0)) return BadValue("gripper", 0, "max_opening must be in [0.0001, 1] m");
  if (!in(g->clearance, 0, 0.5) || !in(g->pre_grasp_standoff, 0, 1.0))
    return BadValue("gripper", 0, "clearance or standoff out of range");
  for (int i = 0; i < 3; ++i)
    if (!in(g->finger_size[i], 1e-4, 1.0) || !in(g->palm_size[i], 1e-4, 2.0))
      return BadValue("gripper", 0, "finger sizes must be in [0.0001, 1] m, palm sizes in [0.0001, 2] m");
  if (!in(g->pad_length, 0, g->finger_size.z()))
    return BadValue("gripper", 0, "pad_length must not exceed the finger length");
  if (!IsRigid(g->X_FG)) return BadValue("gripper", 0, "X_FG is not a rigid transform");
  return {};
}

LoadResult DecodePrimitives(const SectionRef& s, const SectionRef& poly, std::vector<Primitive>* out) {
  if (LoadResult r = CheckRecords("PRIM", s, kPrimitiveRecordSize); !r) return r;
  if (LoadResult r = CheckRecords("PPLY", poly, kPolygonVertexRecordSize); !r) return r;
  out->assign(s.record_count, Primitive{});
  uint64_t next_vertex = 0;
  for (uint32_t i = 0; i < s.record_count; ++i) {
    codec::Decoder d(s.data + uint64_t(i) * s.record_size);
    Primitive& p = (*out)[i];
    const uint32_t type = d.U32();
    const uint32_t polygon_count = d.U32();
    const uint32_t polygon_first = d.U32();
    const uint32_t reserved = d.U32();
    if (type < 1 || type > 3)
      return BadValue("primitive", i,
                      "type " + std::to_string(type) + ", expected 1 (plane), 2 (cylinder) or 3 (sphere)");
    if (reserved != 0) return BadValue("primitive", i, "reserved field is not zero");
    p.type = static_cast<PrimitiveType>(type);
    p.position = d.Vec3();
    p.direction = d.Vec3();
    p.reference = d.Vec3();
    p.radius = d.F64();
    p.half_length = d.F64();
    p.area = d.F64();
    p.fit_rms = d.F64();
    if (!Finite(p.position) || p.position.norm() > 1e3)
      return BadValue("primitive", i, "position is not finite or further than 1 km");
    if (!(std::isfinite(p.area) && p.area >= 0) || !(std::isfinite(p.fit_rms) && p.fit_rms >= 0))
      return BadValue("primitive", i, "area and fit_rms must be finite and >= 0");
    const bool round = p.type != PrimitiveType::kPlane;
    if (round && !(StoredPositive(p.radius) && p.radius < 1e3))
      return BadValue("primitive", i, "radius must be in (0, 1000) m");
    if (!round && p.radius != 0) return BadValue("primitive", i, "a plane has radius 0");
    if (p.type == PrimitiveType::kSphere) {
      if (p.direction != Eigen::Vector3d::Zero() || p.reference != Eigen::Vector3d::Zero() || p.half_length != 0)
        return BadValue("primitive", i, "a sphere has zero direction, reference and half_length");
    } else {
      if (!IsUnit(p.direction) || !IsUnit(p.reference) || std::abs(p.direction.dot(p.reference)) > 1e-6)
        return BadValue("primitive", i, "direction and reference must be orthogonal unit vectors");
    }
    if (p.type == PrimitiveType::kCylinder && !(StoredPositive(p.half_length) && p.half_length < 1e3))
      return BadValue("primitive", i, "cylinder half_length must be in (0, 1000) m");
    if (p.type != PrimitiveType::kCylinder && p.half_length != 0)
      return BadValue("primitive", i, "only cylinders have a half_length");
    const bool plane = p.type == PrimitiveType::kPlane;
    if (plane ? polygon_count < 3 : polygon_count != 0)
      return BadValue("primitive", i,
                      std::to_string(polygon_count) + " polygon vertices (a plane needs at least 3, others none)");
    if (polygon_count > 0) {
      if (polygon_first != next_vertex || uint64_t(polygon_first) + polygon_count > poly.record_count)
        return BadValue("primitive", i,
                        "polygon vertices [" + std::to_string(polygon_first) + ", +" + std::to_string(polygon_count) +
                            ") are not the next ones of " + std::to_string(poly.record_count) + " in PPLY");
      p.polygon.resize(polygon_count);
      for (uint32_t v = 0; v < polygon_count; ++v) {
        codec::Decoder dv(poly.data + (uint64_t(polygon_first) + v) * poly.record_size);
        const double u = dv.F64(), w = dv.F64();
        if (!std::isfinite(u) || !std::isfinite(w)) return BadValue("primitive", i, "polygon vertex is not finite");
        p.polygon[v] = Eigen::Vector2d(u, w);
      }
      // Convex and counter-clockwise seen from outside (collinear vertices allowed).
      double twice_area = 0.0;
      for (uint32_t v = 0; v < polygon_count; ++v) {
        const Eigen::Vector2d& a = p.polygon[v];
        const Eigen::Vector2d& b = p.polygon[(v + 1) % polygon_count];
        const Eigen::Vector2d& c = p.polygon[(v + 2) % polygon_count];
        const Eigen::Vector2d e1 = b - a, e2 = c - b;
        if (e1.x() * e2.y() - e1.y() * e2.x() < -1e-9 * e1.norm() * e2.norm())
          return BadValue("primitive", i, "polygon is not convex and counter-clockwise");
        twice_area += a.x() * b.y() - b.x() * a.y();
      }
      if (!(twice_area > 0)) return BadValue("primitive", i, "polygon has no area or runs clockwise");
      next_vertex += polygon_count;
    } else if (polygon_first != 0) {
      return BadValue("primitive", i, "polygon_first must be 0 without a polygon");
    }
  }
  if (next_vertex != poly.record_count)
    return Fail(LoadStatus::kBadSection,
                "section PPLY: " + std::to_string(poly.record_count - next_vertex) + " vertices belong to no plane");
  return {};
}

LoadResult DecodeEdges(const SectionRef& s, const std::vector<Primitive>& primitives, std::vector<PrimitiveEdge>* out) {
  const size_t primitive_count = primitives.size();
  const PrimitiveEdge* previous = nullptr;
  return DecodeEach(
      "EDGE", s, kEdgeRecordSize, out, [&](codec::Decoder* d, PrimitiveEdge* e, uint32_t i) -> LoadResult {
        e->a = d->U32();
        e->b = d->U32();
        e->angle = d->F64();
        e->distance = d->F64();
        e->position_a = d->F64();
        e->position_b = d->F64();
        e->gap = d->F64();
        if (e->a == e->b || e->a >= primitive_count || e->b >= primitive_count)
          return BadValue("edge", i,
                          "joins p" + std::to_string(e->a) + " and p" + std::to_string(e->b) + " of " +
                              std::to_string(primitive_count) + " primitives");
        if (primitives[e->a].type > primitives[e->b].type)
          return BadValue("edge", i, "type of a must not exceed type of b");
        if (previous && std::make_pair(previous->a, previous->b) >= std::make_pair(e->a, e->b))
          return BadValue("edge", i, "edges are not sorted and unique by (a, b)");
        previous = e;
        if (!(e->angle >= 0 && e->angle <= M_PI + 1e-9) || !std::isfinite(e->distance) ||
            !std::isfinite(e->position_a) || !std::isfinite(e->position_b) || !(std::isfinite(e->gap) && e->gap >= 0))
          return BadValue("edge", i, "angle must be in [0, pi], gap >= 0, all finite");
        return {};
      });
}

LoadResult DecodeSymmetries(const SectionRef& s, std::vector<Symmetry>* out) {
  return DecodeEach("SYMM", s, kSymmetryRecordSize, out, [](codec::Decoder* d, Symmetry* y, uint32_t i) -> LoadResult {
    const uint32_t kind = d->U32();
    y->order = d->U32();
    y->point = d->Vec3();
    y->axis = d->Vec3();
    y->angle = d->F64();
    y->residual = d->F64();
    if (kind < 1 || kind > 2)
      return BadValue("symmetry", i, "kind " + std::to_string(kind) + ", expected 1 (continuous) or 2 (discrete)");
    y->kind = static_cast<SymmetryKind>(kind);
    if (!Finite(y->point) || !IsUnit(y->axis) || !(std::isfinite(y->residual) && y->residual >= 0))
      return BadValue("symmetry", i, "point must be finite, axis a unit vector, residual >= 0");
    if (y->kind == SymmetryKind::kContinuousRotation && (y->order != 0 || y->angle != 0))
      return BadValue("symmetry", i, "a continuous symmetry has order 0 and angle 0");
    if (y->kind == SymmetryKind::kDiscreteRotation) {
      if (y->order < 2 || y->order > kMaxSymmetryOrder || !(StoredPositive(y->angle) && y->angle < 2 * M_PI))
        return BadValue("symmetry", i,
                        "a discrete symmetry has order in [2, " + std::to_string(kMaxSymmetryOrder) +
                            "] and angle in (0, 2 pi); found order " + std::to_string(y->order));
      const double turns = y->order * y->angle / (2 * M_PI);  // a whole number for a rotation of that order
      if (std::abs(turns - std::round(turns)) > 1e-6 || std::round(turns) < 1)
        return BadValue("symmetry", i, "order " + std::to_string(y->order) + " times its angle is not a whole turn");
    }
    return {};
  });
}

// The limits of types.h "Limits on the work": what Pick would build from
// this artifact, bounded before anyone builds it.
LoadResult CheckWorkLimits(const std::vector<Symmetry>& symmetries, size_t grasps) {
  const size_t poses = DiscreteSymmetricPoses(symmetries);
  const size_t continuous = symmetries.size() - (poses - 1);
  if (poses - 1 > kMaxDiscreteSymmetries || continuous > kMaxContinuousSymmetries)
    return Fail(LoadStatus::kBadValue, "section SYMM: " + std::to_string(poses - 1) + " discrete and " +
                                           std::to_string(continuous) + " continuous symmetries, at most " +
                                           std::to_string(kMaxDiscreteSymmetries) + " and " +
                                           std::to_string(kMaxContinuousSymmetries));
  if (uint64_t(grasps) * poses > kMaxGraspCopies)
    return Fail(LoadStatus::kBadValue, "sections GRSP and SYMM: " + std::to_string(grasps) + " grasps in " +
                                           std::to_string(poses) + " symmetric poses make " +
                                           std::to_string(uint64_t(grasps) * poses) + " grasp copies, at most " +
                                           std::to_string(kMaxGraspCopies));
  return {};
}

LoadResult DecodeGrasps(const SectionRef& s, uint16_t minor, const std::vector<Primitive>& primitives,
                        const Gripper& gripper, std::vector<Grasp>* out) {
  const size_t primitive_count = primitives.size();
  const double max_opening = gripper.max_opening;
  return DecodeEach("GRSP", s, kGraspRecordSize, out, [&](codec::Decoder* d, Grasp* g, uint32_t i) -> LoadResult {
    const uint32_t kind = d->U32();
    g->primitive = d->U32();
    g->secondary = d->U32();
    const uint32_t reserved = d->U32();
    g->parameters = d->Vec3();
    g->X_OG = d->Pose();
    g->X_OPre = d->Pose();
    g->width = d->F64();
    g->score = d->F64();
    if (kind < 1 || kind > 4) return BadValue("grasp", i, "kind " + std::to_string(kind) + ", expected 1..4");
    g->kind = static_cast<GraspKind>(kind);
    if (reserved != 0) return BadValue("grasp", i, "reserved field is not zero");
    if (g->primitive >= primitive_count)
      return BadValue("grasp", i,
                      "source primitive " + std::to_string(g->primitive) + " of " + std::to_string(primitive_count));
    const bool pair = g->kind == GraspKind::kPlanePair;
    if (pair ? g->secondary >= primitive_count : g->secondary != kNoPrimitive)
      return BadValue("grasp", i,
                      "secondary primitive must name the opposing plane of a plane pair and be absent otherwise");
    if (!Finite(g->parameters)) return BadValue("grasp", i, "parameters are not finite");
    // A cylinder grasp's third parameter is its tilt: a side grasp's since
    // format 1.1, an end grasp's since 1.2; earlier files have none.
    if (g->kind == GraspKind::kCylinderEnd && std::abs(g->parameters.x()) != 1)
      return BadValue("grasp", i, "a cylinder end grasp's end must be +1 or -1");
    if (g->kind == GraspKind::kCylinderSide || g->kind == GraspKind::kCylinderEnd) {
      const bool side = g->kind == GraspKind::kCylinderSide;
      const std::string family = side ? "side" : "end";
      if (!(std::abs(g->parameters.z()) < M_PI / 2))
        return BadValue("grasp", i, "a cylinder " + family + " grasp's tilt must be in (-90, 90) degrees");
      const uint16_t since = side ? 1 : 2;
      if (minor < since && g->parameters.z() != 0)
        return BadValue("grasp", i,
                        "a tilted cylinder " + family + " grasp in a format 1." + std::to_string(minor) + " file (" +
                            family + " grasp tilts came with 1." + std::to_string(since) + ")");
    }
    if (!IsRigid(g->X_OG) || !IsRigid(g->X_OPre))
      return BadValue("grasp", i, "X_OG and X_OPre must be rigid transforms");
    // Each kind samples one primitive type (a plane pair: two distinct planes).
    const PrimitiveType source = primitives[g->primitive].type;
    const bool type_ok = pair ? source == PrimitiveType::kPlane && g->secondary != g->primitive &&
                                    primitives[g->secondary].type == PrimitiveType::kPlane
                         : g->kind == GraspKind::kSphere ? source == PrimitiveType::kSphere
                                                         : source == PrimitiveType::kCylinder;
    if (!type_ok)
      return BadValue("grasp", i,
                      std::string(GraspKindToString(g->kind)) + " grasp on a " + PrimitiveTypeToString(source));
    const Eigen::Isometry3d pre = g->X_OG * Eigen::Translation3d(0, 0, -gripper.pre_grasp_standoff);
    if ((pre.translation() - g->X_OPre.translation()).norm() > 1e-6 ||
        (pre.linear() - g->X_OPre.linear()).cwiseAbs().maxCoeff() > 1e-6)
      return BadValue("grasp", i, "X_OPre is not X_OG moved back by the gripper's pre_grasp_standoff along -z");
    if (!(StoredPositive(g->width) && g->width <= max_opening))
      return BadValue("grasp", i, "width must be in (0, max_opening]");
    if (!(g->score >= 0 && g->score <= 1)) return BadValue("grasp", i, "score must be in [0, 1]");
    return {};
  });
}

LoadResult DecodeSurface(const SectionRef& s, SurfaceSamplesView* out) {
  if (LoadResult r = CheckRecords("SURF", s, kSurfaceRecordSize); !r) return r;
  if (s.record_size != kSurfaceRecordSize)  // the view reads packed records
    return Fail(LoadStatus::kBadSection,
                "section SURF: record size " + std::to_string(s.record_size) + ", expected 24");
  out->data = s.data;
  out->count = s.record_count;
  for (size_t i = 0; i < out->count; ++i) {
    const SurfaceSample x = (*out)[i];
    if (!x.position.allFinite() || !x.normal.allFinite() || std::abs(x.normal.norm() - 1.0f) > 1e-3f)
      return BadValue("surface sample", i, "position must be finite and normal a unit vector");
  }
  return {};
}

LoadResult DecodeGrid(const SectionRef& h, const SectionRef& v, DistanceGridView* out) {
  if (LoadResult r = CheckRecords("SDFH", h, kGridHeaderRecordSize); !r) return r;
  if (h.record_count != 1)
    return Fail(LoadStatus::kBadSection, "section SDFH: " + std::to_string(h.record_count) + " records, expected 1");
  if (LoadResult r = CheckRecords("SDFV", v, kGridValueRecordSize); !r) return r;
  if (v.record_size != kGridValueRecordSize)
    return Fail(LoadStatus::kBadSection, "section SDFV: record size " + std::to_string(v.record_size) + ", expected 4");
  codec::Decoder d(h.data);
  out->origin = d.Vec3();
  out->voxel = d.F64();
  uint64_t cells = 1;
  for (int i = 0; i < 3; ++i) {
    const uint32_t n = d.U32();
    if (n < 2 || n > 1024) return BadValue("distance grid", 0, "dimension " + std::to_string(n) + ", expected 2..1024");
    out->dims[i] = int(n);
    cells *= n;
  }
  if (d.U32() != 0) return BadValue("distance grid", 0, "reserved field is not zero");
  if (!Finite(out->origin) || !(StoredPositive(out->voxel) && out->voxel < 10))
    return BadValue("distance grid", 0, "origin must be finite and voxel in (0, 10) m");
  if (cells != v.record_count)
    return Fail(LoadStatus::kBadSection, "section SDFV: " + std::to_string(v.record_count) + " values for a " +
                                             std::to_string(out->dims.x()) + "x" + std::to_string(out->dims.y()) + "x" +
                                             std::to_string(out->dims.z()) + " grid");
  out->values = v.data;
  for (uint64_t i = 0; i < cells; ++i)
    if (!std::isfinite(Load<float>(v.data + 4 * i))) return BadValue("distance grid value", i, "not finite");
  return {};
}

}  // namespace

std::string LoadResult::AsString() const {
  if (status == LoadStatus::kOk) return "ok";
  return message;
}

LoadResult ParseArtifact(const unsigned char* data, std::size_t size, const ReadOptions& options, ArtifactView* view) {
  *view = ArtifactView{};
  if (size == 0)
    return Fail(LoadStatus::kTruncated, "truncated: the file is empty (an artifact has at least 64 bytes)");
  const size_t magic_bytes = std::min<size_t>(size, sizeof kMagic);
  if (std::memcmp(data, kMagic, magic_bytes) != 0)
    return Fail(LoadStatus::kBadMagic,
                "bad magic: not a graspdb artifact (expected the bytes 89 47 52 41 53 50 44 42)");
  if (size < kHeaderSize)
    return Fail(LoadStatus::kTruncated,
                "truncated: " + std::to_string(size) + " bytes, shorter than the 64-byte header");
  const uint16_t major = Load<uint16_t>(data + kHdrMajor);
  const uint16_t minor = Load<uint16_t>(data + kHdrMinor);
  if (major != kMajorVersion)
    return Fail(LoadStatus::kUnsupportedVersion, "unsupported version: format " + std::to_string(major) + "." +
                                                     std::to_string(minor) + ", this reader reads " +
                                                     std::to_string(kMajorVersion) + ".x");
  if (options.verify_checksums && Crc32c(data, kHdrHeaderCrc) != Load<uint32_t>(data + kHdrHeaderCrc))
    return Fail(LoadStatus::kChecksumMismatch, "checksum mismatch: header");
  if (Load<uint32_t>(data + kHdrHeaderSize) != kHeaderSize)
    return Fail(LoadStatus::kBadHeader,
                "bad header: header size " + std::to_string(Load<uint32_t>(data + kHdrHeaderSize)) + ", expected 64");
  for (size_t i = kHdrHeaderCrc + 4; i < kHeaderSize; ++i)
    if (data[i] != 0) return Fail(LoadStatus::kBadHeader, "bad header: reserved bytes are not zero");
  const uint64_t file_size = Load<uint64_t>(data + kHdrFileSize);
  if (file_size > size)
    return Fail(LoadStatus::kTruncated, "truncated: the header says " + std::to_string(file_size) +
                                            " bytes, the file has " + std::to_string(size));
  if (file_size < size)
    return Fail(LoadStatus::kBadHeader, "bad header: the header says " + std::to_string(file_size) +
                                            " bytes, the file has " + std::to_string(size) + " (trailing bytes)");
  const uint64_t dir_offset = Load<uint64_t>(data + kHdrDirectoryOffset);
  const uint32_t count = Load<uint32_t>(data + kHdrSectionCount);
  if (dir_offset != kHeaderSize)
    return Fail(LoadStatus::kBadHeader, "bad header: directory offset " + std::to_string(dir_offset) + ", expected 64");
  if (count == 0 || count > kMaxSections)
    return Fail(LoadStatus::kBadHeader,
                "bad header: " + std::to_string(count) + " sections, expected 1.." + std::to_string(kMaxSections));
  const uint64_t dir_end = dir_offset + uint64_t(count) * kDirectoryEntrySize;
  if (dir_end > file_size)
    return Fail(LoadStatus::kTruncated, "truncated: the section directory ends past the end of the file");
  if (options.verify_checksums &&
      Crc32c(data + dir_offset, dir_end - dir_offset) != Load<uint32_t>(data + kHdrDirectoryCrc))
    return Fail(LoadStatus::kChecksumMismatch, "checksum mismatch: section directory");

  std::map<uint32_t, SectionRef> sections;
  std::vector<uint32_t> order;  // tags in directory order
  uint64_t expected_offset = AlignUp8(dir_end);
  for (size_t p = dir_end; p < expected_offset; ++p)
    if (data[p] != 0)
      return Fail(LoadStatus::kBadDirectory, "bad section directory: non-zero padding after the directory");
  for (uint32_t i = 0; i < count; ++i) {
    const unsigned char* e = data + dir_offset + uint64_t(i) * kDirectoryEntrySize;
    const uint32_t tag = Load<uint32_t>(e + kDirTag);
    SectionRef s;
    const uint64_t offset = Load<uint64_t>(e + kDirOffset);
    s.size = Load<uint64_t>(e + kDirSize);
    s.record_size = Load<uint32_t>(e + kDirRecordSize);
    s.record_count = Load<uint32_t>(e + kDirRecordCount);
    const std::string name = TagName(tag);
    if (offset != expected_offset)
      return Fail(LoadStatus::kBadDirectory,
                  "bad section directory: section " + name + " at offset " + std::to_string(offset) + ", expected " +
                      std::to_string(expected_offset) + " (sections follow each other at 8-byte boundaries)");
    if (s.size > file_size - offset)
      return Fail(LoadStatus::kTruncated, "truncated: section " + name + " ends at byte " +
                                              std::to_string(offset + s.size) + ", past the end of the file (" +
                                              std::to_string(file_size) + ")");
    if (sections.count(tag))
      return Fail(LoadStatus::kBadDirectory, "bad section directory: section " + name + " appears twice");
    s.data = data + offset;
    expected_offset = AlignUp8(offset + s.size);
    if (expected_offset > file_size)
      return Fail(LoadStatus::kTruncated, "truncated: padding of section " + name + " runs past the end of the file");
    for (uint64_t p = offset + s.size; p < expected_offset; ++p)
      if (data[p] != 0)
        return Fail(LoadStatus::kBadDirectory, "bad section directory: non-zero padding after section " + name);
    if (options.verify_checksums && Crc32c(s.data, s.size) != Load<uint32_t>(e + kDirCrc))
      return Fail(LoadStatus::kChecksumMismatch, "checksum mismatch: section " + name);
    sections[tag] = s;
    order.push_back(tag);
  }
  if (expected_offset != file_size)
    return Fail(LoadStatus::kBadDirectory, "bad section directory: " + std::to_string(file_size - expected_offset) +
                                               " bytes after the last section");

  const uint32_t required[] = {kTagMeta,       kTagGripper, kTagPrimitives, kTagPolygons,   kTagEdges,
                               kTagSymmetries, kTagGrasps,  kTagSurface,    kTagGridHeader, kTagGridValues};
  for (uint32_t tag : required)
    if (!sections.count(tag))
      return Fail(LoadStatus::kMissingSection, "missing section: " + TagName(tag) + " (required by format 1.0)");
  // The 1.0 sections come first, in their order; later minor versions append.
  for (size_t i = 0; i < std::size(required); ++i)
    if (order[i] != required[i])
      return Fail(LoadStatus::kBadDirectory, "bad section directory: section " + TagName(order[i]) + " at position " +
                                                 std::to_string(i) + ", expected " + TagName(required[i]));
  // Unknown sections are what later minor versions append; in a file that
  // claims to be this version they are corruption.
  if (minor <= kMinorVersion && order.size() != std::size(required))
    return Fail(LoadStatus::kBadDirectory, "bad section directory: unknown section " +
                                               TagName(order[std::size(required)]) + " in a format 1." +
                                               std::to_string(minor) + " file");

  view->major_version = major;
  view->minor_version = minor;
  LoadResult r;
  if (!(r = DecodeMeta(sections[kTagMeta], &view->meta))) return r;
  if (!(r = DecodeGripper(sections[kTagGripper], &view->gripper))) return r;
  if (!(r = DecodePrimitives(sections[kTagPrimitives], sections[kTagPolygons], &view->primitives))) return r;
  if (!(r = DecodeEdges(sections[kTagEdges], view->primitives, &view->edges))) return r;
  if (!(r = DecodeSymmetries(sections[kTagSymmetries], &view->symmetries))) return r;
  if (!(r = DecodeGrasps(sections[kTagGrasps], minor, view->primitives, view->gripper, &view->grasps))) return r;
  if (!(r = CheckWorkLimits(view->symmetries, view->grasps.size()))) return r;
  if (!(r = DecodeSurface(sections[kTagSurface], &view->surface))) return r;
  if (!(r = DecodeGrid(sections[kTagGridHeader], sections[kTagGridValues], &view->distance_grid))) return r;
  return {};
}

Artifact ArtifactView::ToArtifact() const {
  Artifact a;
  static_cast<ArtifactRecords&>(a) = *this;
  a.gripper.name = Meta("gripper.name");
  a.surface.resize(surface.size());
  for (size_t i = 0; i < surface.size(); ++i) a.surface[i] = surface[i];
  a.distance_grid.origin = distance_grid.origin;
  a.distance_grid.voxel = distance_grid.voxel;
  a.distance_grid.dims = distance_grid.dims;
  a.distance_grid.values.resize(size_t(distance_grid.dims.prod()));
  if (!a.distance_grid.values.empty())
    std::memcpy(a.distance_grid.values.data(), distance_grid.values, 4 * a.distance_grid.values.size());
  return a;
}

LoadResult LoadedArtifact::Open(const std::string& path, const ReadOptions& options,
                                std::shared_ptr<const LoadedArtifact>* artifact) {
  auto loaded = std::shared_ptr<LoadedArtifact>(new LoadedArtifact());
  loaded->path_ = path;
  std::string error;
  if (!loaded->file_.Open(path, &error)) return Fail(LoadStatus::kCannotOpen, error);
  LoadResult r = ParseArtifact(loaded->file_.data(), loaded->file_.size(), options, &loaded->view_);
  if (!r) {
    r.message = path + ": " + r.message;
    return r;
  }
  loaded->view_.gripper.name = loaded->view_.Meta("gripper.name");
  *artifact = std::move(loaded);
  return r;
}

std::string ArtifactFormatVersion() { return std::to_string(kMajorVersion) + "." + std::to_string(kMinorVersion); }

LoadResult ReadArtifactFile(const std::string& path, Artifact* artifact, const ReadOptions& options) {
  std::shared_ptr<const LoadedArtifact> loaded;
  LoadResult r = LoadedArtifact::Open(path, options, &loaded);
  if (r) *artifact = loaded->view().ToArtifact();
  return r;
}

}  // namespace graspdb::schema

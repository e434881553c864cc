// Encoding of the value types into format 1.0 records and back (the record
// tables of schema/FORMAT.md). Internal to graspdb::schema.
#pragma once

#include <string>
#include <vector>

#include "graspdb/schema/types.h"
#include "layout.h"

namespace graspdb::schema::codec {

// Appends little-endian fields to a growing buffer.
class Encoder {
 public:
  explicit Encoder(std::vector<unsigned char>* out) : out_(out) {}
  void U32(uint32_t v) { Put(&v, 4); }
  // Floating-point fields are stored canonical (CanonicalF32, CanonicalF64).
  void F32(float v);
  void F64(double v);
  void Vec3(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) F64(v[i]);
  }
  void Pose(const Eigen::Isometry3d& X);  // top three rows of the 4x4 matrix
  // A record's fields in order, each by its type (u32, f64, vec3, pose).
  template <typename... Fields>
  void Record(const Fields&... fields) {
    (Field(fields), ...);
  }
  void Bytes(const void* p, size_t n) { Put(p, n); }
  void PadTo8() {
    while (out_->size() % 8) out_->push_back(0);
  }

 private:
  void Field(uint32_t v) { U32(v); }
  void Field(double v) { F64(v); }
  void Field(const Eigen::Vector3d& v) { Vec3(v); }
  void Field(const Eigen::Isometry3d& X) { Pose(X); }
  void Put(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    out_->insert(out_->end(), b, b + n);
  }
  std::vector<unsigned char>* out_;
};

// Reads little-endian fields from a record whose bounds were checked.
class Decoder {
 public:
  explicit Decoder(const unsigned char* p) : p_(p) {}
  uint32_t U32() { return Take<uint32_t>(); }
  double F64() { return Take<double>(); }
  Eigen::Vector3d Vec3() {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = F64();
    return v;
  }
  // A pose as stored; the caller validates that its rotation is proper.
  Eigen::Isometry3d Pose();

 private:
  template <typename T>
  T Take() {
    T v = layout::Load<T>(p_);
    p_ += sizeof(T);
    return v;
  }
  const unsigned char* p_;
};

void EncodeGripper(const Gripper& g, Encoder* e);
void EncodePrimitive(const Primitive& p, uint32_t polygon_first, Encoder* e);
void EncodeEdge(const PrimitiveEdge& edge, Encoder* e);
void EncodeSymmetry(const Symmetry& s, Encoder* e);
void EncodeGrasp(const Grasp& g, Encoder* e);

}  // namespace graspdb::schema::codec

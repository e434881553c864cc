// Record encoders shared by the writer; decoders live beside the validation
// in reader.cc because every decoded field is checked there.
#include "codec.h"

#include "graspdb/schema/writer.h"

namespace graspdb::schema::codec {

void Encoder::F32(float v) {
  const float c = CanonicalF32(v);
  Put(&c, 4);
}

void Encoder::F64(double v) {
  const double c = CanonicalF64(v);
  Put(&c, 8);
}

void Encoder::Pose(const Eigen::Isometry3d& X) {
  // The top three rows of the 4x4 matrix, row-major: exact in both
  // directions, so decoding and re-encoding gives the same bytes.
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) F64(X.linear()(r, c));
    F64(X.translation()[r]);
  }
}

Eigen::Isometry3d Decoder::Pose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F64();
    X.translation()[r] = F64();
  }
  return X;
}

void EncodeGripper(const Gripper& g, Encoder* e) {
  e->F64(g.max_opening);
  e->F64(g.clearance);
  e->F64(g.pre_grasp_standoff);
  e->Vec3(g.finger_size);
  e->F64(g.pad_length);
  e->Vec3(g.palm_size);
  e->Pose(g.X_FG);
}

void EncodePrimitive(const Primitive& p, uint32_t polygon_first, Encoder* e) {
  e->U32(static_cast<uint32_t>(p.type));
  e->U32(static_cast<uint32_t>(p.polygon.size()));
  e->U32(p.polygon.empty() ? 0u : polygon_first);
  e->U32(0);
  e->Vec3(p.position);
  e->Vec3(p.direction);
  e->Vec3(p.reference);
  e->F64(p.radius);
  e->F64(p.half_length);
  e->F64(p.area);
  e->F64(p.fit_rms);
}

void EncodeEdge(const PrimitiveEdge& edge, Encoder* e) {
  e->U32(edge.a);
  e->U32(edge.b);
  e->F64(edge.angle);
  e->F64(edge.distance);
  e->F64(edge.position_a);
  e->F64(edge.position_b);
  e->F64(edge.gap);
}

void EncodeSymmetry(const Symmetry& s, Encoder* e) {
  e->U32(static_cast<uint32_t>(s.kind));
  e->U32(s.order);
  e->Vec3(s.point);
  e->Vec3(s.axis);
  e->F64(s.angle);
  e->F64(s.residual);
}

void EncodeGrasp(const Grasp& g, Encoder* e) {
  e->U32(static_cast<uint32_t>(g.kind));
  e->U32(g.primitive);
  e->U32(g.secondary);
  e->U32(0);
  e->Vec3(g.parameters);
  e->Pose(g.X_OG);
  e->Pose(g.X_OPre);
  e->F64(g.width);
  e->F64(g.score);
}

}  // namespace graspdb::schema::codec

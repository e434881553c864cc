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
  e->Record(g.max_opening, g.clearance, g.pre_grasp_standoff, g.finger_size, g.pad_length, g.palm_size, g.X_FG);
}

void EncodePrimitive(const Primitive& p, uint32_t polygon_first, Encoder* e) {
  e->Record(static_cast<uint32_t>(p.type), static_cast<uint32_t>(p.polygon.size()),
            p.polygon.empty() ? 0u : polygon_first, 0u, p.position, p.direction, p.reference, p.radius,
            p.half_length, p.area, p.fit_rms);
}

void EncodeEdge(const PrimitiveEdge& edge, Encoder* e) {
  e->Record(edge.a, edge.b, edge.angle, edge.distance, edge.position_a, edge.position_b, edge.gap);
}

void EncodeSymmetry(const Symmetry& s, Encoder* e) {
  e->Record(static_cast<uint32_t>(s.kind), s.order, s.point, s.axis, s.angle, s.residual);
}

void EncodeGrasp(const Grasp& g, Encoder* e) {
  e->Record(static_cast<uint32_t>(g.kind), g.primitive, g.secondary, 0u, g.parameters, g.X_OG, g.X_OPre, g.width,
            g.score);
}

}  // namespace graspdb::schema::codec

// Assembles the header, the section directory and the sections of format 1.0.
#include "graspdb/schema/writer.h"

#include <algorithm>
#include <cmath>

#include "codec.h"
#include "graspdb/schema/checksum.h"
#include "graspdb/schema/file_io.h"
#include "graspdb/schema/reader.h"
#include "layout.h"

namespace graspdb::schema {
namespace {

struct Section {
  uint32_t tag = 0;
  uint32_t record_size = 0;
  uint32_t record_count = 0;
  std::vector<unsigned char> bytes;
};

template <typename T, typename EncodeFn>
Section FixedSection(uint32_t tag, uint32_t record_size, const std::vector<T>& items, EncodeFn encode) {
  Section s{tag, record_size, static_cast<uint32_t>(items.size()), {}};
  s.bytes.reserve(size_t(record_size) * items.size());
  codec::Encoder e(&s.bytes);
  for (const T& item : items) encode(item, &e);
  return s;
}

}  // namespace

double CanonicalF64(double value) {
  // Below 1e5, value * 1e10 < 2^53: the product, its rounding to a whole
  // number and the division are exact IEEE operations, the same on every
  // machine, and applying them twice changes nothing.
  constexpr double kScale = 1e10;
  if (std::isfinite(value) && std::abs(value) < 1e5) value = std::round(value * kScale) / kScale;
  return value == 0.0 ? 0.0 : value;
}

float CanonicalF32(float value) { return value == 0.0f ? 0.0f : value; }

bool SerializeArtifact(const Artifact& artifact, std::vector<unsigned char>* bytes, std::string* error) {
  using namespace layout;
  std::vector<Section> sections;

  {
    MetaEntries meta = artifact.meta;
    std::sort(meta.begin(), meta.end());
    Section s{kTagMeta, 0, static_cast<uint32_t>(meta.size()), {}};
    codec::Encoder e(&s.bytes);
    for (const auto& [key, value] : meta) {
      e.U32(static_cast<uint32_t>(key.size()));
      e.U32(static_cast<uint32_t>(value.size()));
      e.Bytes(key.data(), key.size());
      e.Bytes(value.data(), value.size());
      e.PadTo8();
    }
    sections.push_back(std::move(s));
  }
  sections.push_back(
      FixedSection(kTagGripper, kGripperRecordSize, std::vector<Gripper>{artifact.gripper}, codec::EncodeGripper));
  {
    Section prim{kTagPrimitives, kPrimitiveRecordSize, static_cast<uint32_t>(artifact.primitives.size()), {}};
    Section poly{kTagPolygons, kPolygonVertexRecordSize, 0, {}};
    codec::Encoder ep(&prim.bytes), ev(&poly.bytes);
    for (const Primitive& p : artifact.primitives) {
      codec::EncodePrimitive(p, poly.record_count, &ep);
      for (const Eigen::Vector2d& uv : p.polygon) {
        ev.F64(uv.x());
        ev.F64(uv.y());
      }
      poly.record_count += static_cast<uint32_t>(p.polygon.size());
    }
    sections.push_back(std::move(prim));
    sections.push_back(std::move(poly));
  }
  sections.push_back(FixedSection(kTagEdges, kEdgeRecordSize, artifact.edges, codec::EncodeEdge));
  sections.push_back(FixedSection(kTagSymmetries, kSymmetryRecordSize, artifact.symmetries, codec::EncodeSymmetry));
  sections.push_back(FixedSection(kTagGrasps, kGraspRecordSize, artifact.grasps, codec::EncodeGrasp));
  sections.push_back(
      FixedSection(kTagSurface, kSurfaceRecordSize, artifact.surface, [](const SurfaceSample& s, codec::Encoder* e) {
        for (int i = 0; i < 3; ++i) e->F32(s.position[i]);
        for (int i = 0; i < 3; ++i) e->F32(s.normal[i]);
      }));
  {
    const DistanceGrid& g = artifact.distance_grid;
    Section h{kTagGridHeader, kGridHeaderRecordSize, 1, {}};
    codec::Encoder e(&h.bytes);
    e.Vec3(g.origin);
    e.F64(g.voxel);
    for (int i = 0; i < 3; ++i) e.U32(static_cast<uint32_t>(std::max(0, g.dims[i])));
    e.U32(0);
    sections.push_back(std::move(h));
    sections.push_back(FixedSection(kTagGridValues, kGridValueRecordSize, g.values,
                                    [](float v, codec::Encoder* enc) { enc->F32(v); }));
  }

  // Canonical layout: header, directory, then each section at the next
  // 8-byte boundary; padding is zero.
  const uint64_t directory_size = uint64_t(kDirectoryEntrySize) * sections.size();
  uint64_t offset = AlignUp8(kHeaderSize + directory_size);
  std::vector<uint64_t> offsets;
  for (const Section& s : sections) {
    offsets.push_back(offset);
    offset = AlignUp8(offset + s.bytes.size());
  }
  const uint64_t file_size = offset;
  std::vector<unsigned char>& out = *bytes;
  out.assign(file_size, 0);

  unsigned char* dir = out.data() + kHeaderSize;
  for (size_t i = 0; i < sections.size(); ++i) {
    const Section& s = sections[i];
    unsigned char* entry = dir + i * kDirectoryEntrySize;
    Store<uint32_t>(entry + kDirTag, s.tag);
    Store<uint32_t>(entry + kDirCrc, Crc32c(s.bytes.data(), s.bytes.size()));
    Store<uint64_t>(entry + kDirOffset, offsets[i]);
    Store<uint64_t>(entry + kDirSize, s.bytes.size());
    Store<uint32_t>(entry + kDirRecordSize, s.record_size);
    Store<uint32_t>(entry + kDirRecordCount, s.record_count);
    if (!s.bytes.empty()) std::copy(s.bytes.begin(), s.bytes.end(), out.begin() + offsets[i]);
  }

  unsigned char* h = out.data();
  std::copy(std::begin(kMagic), std::end(kMagic), h + kHdrMagic);
  Store<uint16_t>(h + kHdrMajor, kMajorVersion);
  Store<uint16_t>(h + kHdrMinor, kMinorVersion);
  Store<uint32_t>(h + kHdrHeaderSize, kHeaderSize);
  Store<uint64_t>(h + kHdrFileSize, file_size);
  Store<uint64_t>(h + kHdrDirectoryOffset, kHeaderSize);
  Store<uint32_t>(h + kHdrSectionCount, static_cast<uint32_t>(sections.size()));
  Store<uint32_t>(h + kHdrDirectoryCrc, Crc32c(dir, directory_size));
  Store<uint32_t>(h + kHdrHeaderCrc, Crc32c(h, kHdrHeaderCrc));

  // Never hand out bytes the reader would refuse.
  ArtifactView check;
  const LoadResult result = ParseArtifact(out.data(), out.size(), ReadOptions{}, &check);
  if (!result) {
    *error = "refusing to write an invalid artifact: " + result.message;
    out.clear();
    return false;
  }
  return true;
}

bool WriteArtifactFile(const std::string& path, const Artifact& artifact, std::string* error) {
  std::vector<unsigned char> bytes;
  if (!SerializeArtifact(artifact, &bytes, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return WriteFileAtomically(path, bytes.data(), bytes.size(), error);
}

}  // namespace graspdb::schema

// Byte layout of artifact format 1.x (schema/FORMAT.md is normative; this
// header mirrors its tables). Internal to graspdb::schema.
#pragma once

#include <cstdint>
#include <cstring>

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "graspdb's artifact IO assumes a little-endian host (FORMAT.md: little-endian)"
#endif

namespace graspdb::schema::layout {

inline constexpr unsigned char kMagic[8] = {0x89, 'G', 'R', 'A', 'S', 'P', 'D', 'B'};
inline constexpr uint16_t kMajorVersion = 1;
inline constexpr uint16_t kMinorVersion = 2;  // 1.1: tilted cylinder side grasps; 1.2: tilted end grasps

inline constexpr uint32_t kHeaderSize = 64;
inline constexpr uint32_t kDirectoryEntrySize = 32;
inline constexpr uint32_t kMaxSections = 64;

// Header field offsets.
inline constexpr size_t kHdrMagic = 0;
inline constexpr size_t kHdrMajor = 8;
inline constexpr size_t kHdrMinor = 10;
inline constexpr size_t kHdrHeaderSize = 12;
inline constexpr size_t kHdrFileSize = 16;
inline constexpr size_t kHdrDirectoryOffset = 24;
inline constexpr size_t kHdrSectionCount = 32;
inline constexpr size_t kHdrDirectoryCrc = 36;
inline constexpr size_t kHdrHeaderCrc = 40;

// Directory entry field offsets.
inline constexpr size_t kDirTag = 0;
inline constexpr size_t kDirCrc = 4;
inline constexpr size_t kDirOffset = 8;
inline constexpr size_t kDirSize = 16;
inline constexpr size_t kDirRecordSize = 24;
inline constexpr size_t kDirRecordCount = 28;

constexpr uint32_t Tag(const char (&s)[5]) {
  return uint32_t(uint8_t(s[0])) | uint32_t(uint8_t(s[1])) << 8 | uint32_t(uint8_t(s[2])) << 16 |
         uint32_t(uint8_t(s[3])) << 24;
}

// Sections of format 1.0, in the order they appear in the file.
inline constexpr uint32_t kTagMeta = Tag("META");
inline constexpr uint32_t kTagGripper = Tag("GRIP");
inline constexpr uint32_t kTagPrimitives = Tag("PRIM");
inline constexpr uint32_t kTagPolygons = Tag("PPLY");
inline constexpr uint32_t kTagEdges = Tag("EDGE");
inline constexpr uint32_t kTagSymmetries = Tag("SYMM");
inline constexpr uint32_t kTagGrasps = Tag("GRSP");
inline constexpr uint32_t kTagSurface = Tag("SURF");
inline constexpr uint32_t kTagGridHeader = Tag("SDFH");
inline constexpr uint32_t kTagGridValues = Tag("SDFV");

// Record sizes of format 1.0. A later minor version may grow a record (readers
// use the 1.0 prefix) but never shrink it.
inline constexpr uint32_t kGripperRecordSize = 176;
inline constexpr uint32_t kPrimitiveRecordSize = 120;
inline constexpr uint32_t kPolygonVertexRecordSize = 16;
inline constexpr uint32_t kEdgeRecordSize = 48;
inline constexpr uint32_t kSymmetryRecordSize = 72;
inline constexpr uint32_t kGraspRecordSize = 248;
inline constexpr uint32_t kSurfaceRecordSize = 24;
inline constexpr uint32_t kGridHeaderRecordSize = 48;
inline constexpr uint32_t kGridValueRecordSize = 4;

inline constexpr uint64_t AlignUp8(uint64_t n) { return (n + 7u) & ~uint64_t(7u); }

template <typename T>
inline T Load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

template <typename T>
inline void Store(unsigned char* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

}  // namespace graspdb::schema::layout

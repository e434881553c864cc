// The artifact format: round trips, determinism, and every kind of damage a
// file can suffer on its way to the robot.
#include <dirent.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <random>

#include "common/files.h"
#include "graspdb/schema/file_io.h"
#include "graspdb/schema/reader.h"
#include "graspdb/schema/writer.h"
#include "test_artifacts.h"

namespace graspdb::schema {
namespace {

using testing::Find;
using testing::MakeMinimalArtifact;
using testing::Reseal;
using testing::Serialize;

LoadResult Parse(const std::vector<unsigned char>& bytes, ReadOptions options = {}) {
  ArtifactView view;
  return ParseArtifact(bytes.data(), bytes.size(), options, &view);
}

TEST(FormatTest, RoundTripGivesIdenticalBytes) {
  const std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  ArtifactView view;
  ASSERT_TRUE(ParseArtifact(bytes.data(), bytes.size(), {}, &view)) << Parse(bytes).message;
  EXPECT_EQ(Serialize(view.ToArtifact()), bytes);
}

TEST(FormatTest, DecodedValuesEqualTheOriginal) {
  const Artifact a = MakeMinimalArtifact();
  const std::vector<unsigned char> bytes = Serialize(a);
  ArtifactView view;
  ASSERT_TRUE(ParseArtifact(bytes.data(), bytes.size(), {}, &view));
  const Artifact b = view.ToArtifact();
  ASSERT_EQ(b.primitives.size(), 2u);
  EXPECT_EQ(b.primitives[1].radius, 0.02);
  EXPECT_EQ(b.primitives[0].polygon.size(), 4u);
  // Stored canonical (FORMAT.md): cos(pi/2) = 6e-17 comes back as 0.
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(b.grasps[1].X_OG.matrix()(r, c), CanonicalF64(a.grasps[1].X_OG.matrix()(r, c))) << r << "," << c;
  EXPECT_EQ(b.surface[3].normal, a.surface[3].normal);
  EXPECT_EQ(b.distance_grid.values, a.distance_grid.values);
  EXPECT_EQ(b.Meta("name"), "test_object");
  EXPECT_EQ(b.gripper.name, "test_gripper");
  EXPECT_EQ(view.major_version, 1);
  EXPECT_EQ(view.minor_version, 2);
}

TEST(FormatTest, LayoutIsLittleEndianAlignedAndPadded) {
  const std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  const unsigned char magic[8] = {0x89, 'G', 'R', 'A', 'S', 'P', 'D', 'B'};
  EXPECT_EQ(std::memcmp(bytes.data(), magic, 8), 0);
  EXPECT_EQ(testing::Get<uint16_t>(bytes, testing::kOffMajor), 1);
  EXPECT_EQ(testing::Get<uint64_t>(bytes, testing::kOffFileSize), bytes.size());
  EXPECT_EQ(bytes.size() % 8, 0u);
  for (const auto& s : testing::Directory(bytes)) {
    EXPECT_EQ(s.offset % 8, 0u) << s.tag;
    for (uint64_t p = s.offset + s.size; p % 8; ++p) EXPECT_EQ(bytes[p], 0) << "padding after " << s.tag;
  }
}

TEST(FormatTest, MetaIsSortedWhateverTheInputOrder) {
  Artifact a = MakeMinimalArtifact();
  std::reverse(a.meta.begin(), a.meta.end());
  EXPECT_EQ(Serialize(a), Serialize(MakeMinimalArtifact()));
}

// The same artifact computed on two machines: one gives -0.0 where the
// other gives +0.0, and values one unit in the last place apart (glibc's
// FMA and non-FMA code paths of sin and cos). Both must store the same bytes.
TEST(FormatTest, ValuesThatDifferOnlyInTheirLastBitsGiveTheSameBytes) {
  Artifact a = MakeMinimalArtifact();
  Artifact b = a;
  auto next = [](double v) { return std::nextafter(v, 2 * v + 1); };
  a.symmetries[0].axis = Eigen::Vector3d(0.0, 0.0, 1.0);
  b.symmetries[0].axis = Eigen::Vector3d(-0.0, -0.0, next(1.0));
  a.primitives[1].position.x() = 0.0;
  b.primitives[1].position.x() = -0.0;
  a.primitives[1].radius = 0.0123456789012345;
  b.primitives[1].radius = next(a.primitives[1].radius);
  a.grasps[0].width = 0.0412345678901234;
  b.grasps[0].width = std::nextafter(a.grasps[0].width, 0.0);
  a.edges[0].distance = 1e-17;  // a zero computed with round-off on one machine
  b.edges[0].distance = -1e-17;
  a.surface[0].position.x() = 0.0f;
  b.surface[0].position.x() = -0.0f;
  ASSERT_NE(std::signbit(b.symmetries[0].axis.x()), std::signbit(a.symmetries[0].axis.x()));
  EXPECT_EQ(Serialize(a), Serialize(b));
  // And the stored zero is +0.0: no byte of its f64 is set.
  ArtifactView view;
  const std::vector<unsigned char> bytes = Serialize(b);
  ASSERT_TRUE(ParseArtifact(bytes.data(), bytes.size(), {}, &view));
  EXPECT_FALSE(std::signbit(view.symmetries[0].axis.x()));
  EXPECT_FALSE(std::signbit(view.primitives[1].position.x()));
  EXPECT_FALSE(std::signbit(view.surface[0].position.x()));
  EXPECT_EQ(view.edges[0].distance, 0.0);
}

TEST(FormatTest, CanonicalValuesKeepShortDecimalsAndAreStable) {
  for (double v : {0.085, 0.01, -0.02, 1.0, 0.123456789, 250.5, 0.0})
    EXPECT_EQ(CanonicalF64(v), v) << v;  // what a person typed is stored as typed
  for (double v : {0.1234567890123456, -3.14159265358979, 1e-11, 7.77e4})
    EXPECT_EQ(CanonicalF64(CanonicalF64(v)), CanonicalF64(v)) << v;
  EXPECT_NEAR(CanonicalF64(M_PI), M_PI, 0.5e-10);
  EXPECT_FALSE(std::signbit(CanonicalF64(-0.0)));
  EXPECT_FALSE(std::signbit(CanonicalF64(-4e-11)));  // rounds to zero: +0.0
  EXPECT_EQ(CanonicalF64(1e6 + 1e-9), 1e6 + 1e-9);   // beyond 1e5: kept as it is
  EXPECT_FALSE(std::signbit(CanonicalF32(-0.0f)));
}

TEST(FormatTest, EmptyFileIsTruncated) {
  const LoadResult r = Parse({});
  EXPECT_EQ(r.status, LoadStatus::kTruncated);
}

TEST(FormatTest, EveryTruncationIsRefusedWithoutCrashing) {
  const std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  for (size_t n = 0; n < bytes.size(); ++n) {
    const std::vector<unsigned char> prefix(bytes.begin(), bytes.begin() + long(n));
    const LoadResult r = Parse(prefix);
    ASSERT_FALSE(r) << "a " << n << "-byte prefix was accepted";
    EXPECT_TRUE(r.status == LoadStatus::kTruncated || r.status == LoadStatus::kBadMagic) << n << ": " << r.message;
  }
}

TEST(FormatTest, EverySingleBitFlipIsDetected) {
  const std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  for (size_t byte = 0; byte < bytes.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<unsigned char> damaged = bytes;
      damaged[byte] ^= static_cast<unsigned char>(1u << bit);
      EXPECT_FALSE(Parse(damaged)) << "flip of bit " << bit << " of byte " << byte << " went unnoticed";
    }
  }
}

TEST(FormatTest, ChecksumMismatchNamesTheSection) {
  std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  const auto dir = testing::Directory(bytes);
  const auto* grasps = Find(dir, "GRSP");
  ASSERT_NE(grasps, nullptr);
  bytes[grasps->offset + 50] ^= 0x10;
  const LoadResult r = Parse(bytes);
  EXPECT_EQ(r.status, LoadStatus::kChecksumMismatch);
  EXPECT_NE(r.message.find("GRSP"), std::string::npos) << r.message;
}

TEST(FormatTest, WrongMagicIsNotAnArtifact) {
  std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  bytes[1] = 'X';
  EXPECT_EQ(Parse(bytes).status, LoadStatus::kBadMagic);
  const std::string text = "solid cube\nfacet normal 0 0 1\n";
  EXPECT_EQ(Parse(std::vector<unsigned char>(text.begin(), text.end())).status, LoadStatus::kBadMagic);
}

TEST(FormatTest, FutureMajorVersionIsUnsupported) {
  std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  testing::Put<uint16_t>(&bytes, testing::kOffMajor, 2);
  Reseal(&bytes);
  const LoadResult r = Parse(bytes);
  EXPECT_EQ(r.status, LoadStatus::kUnsupportedVersion);
  EXPECT_NE(r.message.find("format 2.2"), std::string::npos) << r.message;
}

// A later minor version may append a section this reader does not know.
std::vector<unsigned char> WithExtraSection(std::vector<unsigned char> bytes, uint16_t minor) {
  const auto dir = testing::Directory(bytes);
  const uint32_t count = uint32_t(dir.size());
  // Rebuild with one more directory entry: shift all sections by 32 bytes.
  std::vector<unsigned char> out(bytes.begin(),
                                 bytes.begin() + long(testing::kHeaderSize + count * testing::kEntrySize));
  out.resize(out.size() + testing::kEntrySize, 0);
  const size_t body_start = dir.front().offset;
  const size_t shift = (testing::kHeaderSize + (count + 1) * testing::kEntrySize + 7) / 8 * 8 - body_start;
  out.resize((testing::kHeaderSize + (count + 1) * testing::kEntrySize + 7) / 8 * 8, 0);
  out.insert(out.end(), bytes.begin() + long(body_start), bytes.end());
  for (uint32_t i = 0; i < count; ++i)
    testing::Put<uint64_t>(&out, testing::kHeaderSize + i * testing::kEntrySize + 8, dir[i].offset + shift);
  const uint64_t extra_offset = out.size();
  const unsigned char payload[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  out.insert(out.end(), payload, payload + 8);
  const size_t e = testing::kHeaderSize + count * testing::kEntrySize;
  std::memcpy(out.data() + e, "XTRA", 4);
  testing::Put<uint64_t>(&out, e + 8, extra_offset);
  testing::Put<uint64_t>(&out, e + 16, 8);
  testing::Put<uint32_t>(&out, e + 24, 8);
  testing::Put<uint32_t>(&out, e + 28, 1);
  testing::Put<uint32_t>(&out, testing::kOffSectionCount, count + 1);
  testing::Put<uint64_t>(&out, testing::kOffFileSize, out.size());
  testing::Put<uint16_t>(&out, testing::kOffMinor, minor);
  Reseal(&out);
  return out;
}

TEST(FormatTest, LaterMinorVersionWithAppendedSectionLoads) {
  const std::vector<unsigned char> bytes = WithExtraSection(Serialize(MakeMinimalArtifact()), 3);
  ArtifactView view;
  const LoadResult r = ParseArtifact(bytes.data(), bytes.size(), {}, &view);
  ASSERT_TRUE(r) << r.message;
  EXPECT_EQ(view.minor_version, 3);
  EXPECT_EQ(view.grasps.size(), 2u);
}

TEST(FormatTest, UnknownSectionInThisMinorVersionIsRefused) {
  for (const uint16_t minor : {0, 1, 2}) {
    const LoadResult r = Parse(WithExtraSection(Serialize(MakeMinimalArtifact()), minor));
    EXPECT_EQ(r.status, LoadStatus::kBadDirectory);
    EXPECT_NE(r.message.find("XTRA"), std::string::npos) << r.message;
  }
}

// The minimal artifact with `value` written at byte `at` of record `record`
// of section `tag`, checksums recomputed so that the value checks are reached.
template <typename T>
LoadResult ParsePatched(const std::string& tag, size_t record, size_t at, T value) {
  std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  const auto dir = testing::Directory(bytes);
  const auto* section = Find(dir, tag);
  testing::Put<T>(&bytes, section->offset + record * section->record_size + at, value);
  Reseal(&bytes);
  return Parse(bytes);
}

TEST(FormatTest, NonFiniteValueBehindAValidChecksumIsABadValue) {
  // Record 1 (the cylinder), field radius at byte 88.
  const LoadResult r = ParsePatched<double>("PRIM", 1, 88, std::nan(""));
  EXPECT_EQ(r.status, LoadStatus::kBadValue);
  EXPECT_NE(r.message.find("primitive 1"), std::string::npos) << r.message;
}

TEST(FormatTest, GraspPointingAtAMissingPrimitiveIsABadValue) {
  EXPECT_EQ(ParsePatched<uint32_t>("GRSP", 0, 4, 7).status, LoadStatus::kBadValue);
}

TEST(FormatTest, OversizedCountIsABadSectionNotAnOverread) {
  std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  const auto dir = testing::Directory(bytes);
  for (size_t i = 0; i < dir.size(); ++i) {
    if (dir[i].tag != "GRSP") continue;
    testing::Put<uint32_t>(&bytes, testing::kHeaderSize + i * testing::kEntrySize + 28, 0xFFFFFFFFu);
  }
  Reseal(&bytes);
  EXPECT_EQ(Parse(bytes).status, LoadStatus::kBadSection);
}

TEST(FormatTest, SkippingChecksumsStillValidatesStructure) {
  std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  const auto dir = testing::Directory(bytes);
  const auto* prim = Find(dir, "PRIM");
  testing::Put<uint32_t>(&bytes, prim->offset, 9);  // type 9 does not exist
  ReadOptions no_crc;
  no_crc.verify_checksums = false;
  EXPECT_EQ(Parse(bytes, no_crc).status, LoadStatus::kBadValue);
  EXPECT_EQ(Parse(bytes).status, LoadStatus::kChecksumMismatch);
}

// Random damage with the checksums off, so that the value checks behind
// them are reached: every damaged file is refused with a one-line reason, or
// accepted as an artifact that is whole again (it re-serialises and reads
// back to the same bytes, and dumps). Both must happen: a reader that refused
// everything, or nothing, would not be validating.
TEST(FormatTest, RandomCorruptionIsRefusedWithAReasonOrReadAsAWholeArtifact) {
  const std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  std::mt19937 rng(11);
  ReadOptions no_crc;
  no_crc.verify_checksums = false;
  int refused = 0, accepted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<unsigned char> damaged = bytes;
    const int edits = 1 + int(rng() % 8);
    for (int k = 0; k < edits; ++k) damaged[rng() % damaged.size()] = static_cast<unsigned char>(rng());
    ArtifactView view;
    const LoadResult r = ParseArtifact(damaged.data(), damaged.size(), no_crc, &view);
    if (!r) {
      ++refused;
      EXPECT_FALSE(r.message.empty()) << "trial " << trial;
      EXPECT_EQ(r.message.find('\n'), std::string::npos) << "trial " << trial << ": " << r.message;
      continue;
    }
    ++accepted;
    const Artifact a = view.ToArtifact();
    std::vector<unsigned char> again;
    std::string error;
    ASSERT_TRUE(SerializeArtifact(a, &again, &error)) << "trial " << trial << ": accepted but not writable: " << error;
    ArtifactView reread;
    ASSERT_TRUE(ParseArtifact(again.data(), again.size(), {}, &reread)) << "trial " << trial;
    EXPECT_EQ(Serialize(reread.ToArtifact()), again) << "trial " << trial;
  }
  EXPECT_GT(refused, 1000) << "the reader let " << accepted << " of 3000 damaged files through";
  EXPECT_GT(accepted, 0) << "every damaged file was refused: are value edits checked at all?";
}

TEST(WriterTest, RefusesAnInvalidArtifact) {
  Artifact a = MakeMinimalArtifact();
  a.grasps[0].width = std::nan("");
  std::vector<unsigned char> bytes;
  std::string error;
  EXPECT_FALSE(SerializeArtifact(a, &bytes, &error));
  EXPECT_NE(error.find("grasp 0"), std::string::npos) << error;
  EXPECT_TRUE(bytes.empty());
}

// Names in `dir` that look like one of WriteFilesAtomically's temporaries.
std::vector<std::string> Temporaries(const std::string& dir) {
  std::vector<std::string> found;
  if (DIR* d = ::opendir(dir.c_str())) {
    while (const dirent* e = ::readdir(d))
      if (std::string(e->d_name).find(".tmp.") != std::string::npos) found.push_back(e->d_name);
    ::closedir(d);
  }
  return found;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(WriterTest, InvalidArtifactLeavesTheOldFileIntact) {
  const std::string dir = testing::TempDir();
  const std::string path = dir + "/a.graspdb";
  std::string error;
  ASSERT_TRUE(WriteArtifactFile(path, MakeMinimalArtifact(), &error)) << error;
  const std::string before = Slurp(path);
  Artifact bad = MakeMinimalArtifact();
  bad.primitives[0].direction = Eigen::Vector3d(0, 0, 2);  // not a unit vector
  EXPECT_FALSE(WriteArtifactFile(path, bad, &error));
  EXPECT_EQ(Slurp(path), before);
  EXPECT_TRUE(Temporaries(dir).empty());
}

TEST(WriterTest, FailedRenameRemovesItsTemporaries) {
  // The second target is a directory: both temporaries get written, the
  // second rename fails, and nothing may be left behind.
  const std::string dir = testing::TempDir();
  const std::string blocked = dir + "/b.txt";
  ASSERT_EQ(::mkdir(blocked.c_str(), 0755), 0);
  std::string error;
  EXPECT_FALSE(WriteFilesAtomically({{dir + "/c.txt", "one"}, {blocked, "two"}}, &error));
  EXPECT_NE(error.find("b.txt: cannot rename"), std::string::npos) << error;
  EXPECT_TRUE(Temporaries(dir).empty()) << ::testing::PrintToString(Temporaries(dir));
}

// The second of two renames fails: the first target was already replaced,
// so the pair was half new, half old. Now the first is put back.
TEST(WriterTest, ARenameFailingHalfWayPutsTheEarlierTargetsBack) {
  const std::string dir = testing::TempDir() + "/halfway";
  ::mkdir(dir.c_str(), 0755);
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(dir + "/a.txt", std::string_view("old a"), &error)) << error;
  const std::string blocked = dir + "/b.txt";
  ASSERT_EQ(::mkdir(blocked.c_str(), 0755), 0);
  EXPECT_FALSE(WriteFilesAtomically({{dir + "/a.txt", "new a"}, {dir + "/new.txt", "new"}, {blocked, "two"}}, &error));
  EXPECT_EQ(Slurp(dir + "/a.txt"), "old a");
  EXPECT_NE(::access((dir + "/new.txt").c_str(), F_OK), 0) << "a new file of a failed set is removed";
  EXPECT_TRUE(Temporaries(dir).empty()) << ::testing::PrintToString(Temporaries(dir));
  // And a set that succeeds replaces all and leaves no backup.
  ASSERT_EQ(::rmdir(blocked.c_str()), 0);
  EXPECT_TRUE(WriteFilesAtomically({{dir + "/a.txt", "new a"}, {blocked, "two"}}, &error)) << error;
  EXPECT_EQ(Slurp(dir + "/a.txt"), "new a");
  EXPECT_EQ(Slurp(blocked), "two");
  EXPECT_TRUE(Temporaries(dir).empty()) << ::testing::PrintToString(Temporaries(dir));
}

TEST(WriterTest, FailedFirstWriteTouchesNoTarget) {
  const std::string dir = testing::TempDir();
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(dir + "/x.txt", std::string_view("old"), &error));
  EXPECT_FALSE(WriteFilesAtomically({{dir + "/x.txt", "new"}, {dir + "/missing/y.txt", "new"}}, &error));
  EXPECT_EQ(Slurp(dir + "/x.txt"), "old");
  EXPECT_TRUE(Temporaries(dir).empty());
}

TEST(WriterTest, UnwritableDirectoryIsAOneLineError) {
  std::string error;
  EXPECT_FALSE(WriteArtifactFile("/nonexistent_dir_graspdb/a.graspdb", MakeMinimalArtifact(), &error));
  EXPECT_NE(error.find("/nonexistent_dir_graspdb/a.graspdb"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
}

TEST(FormatTest, SectionsOutOfOrderAreRefused) {
  std::vector<unsigned char> bytes = Serialize(MakeMinimalArtifact());
  // Swap the tags of two equally shaped directory entries? They differ in
  // size, so swap the names only: the directory then lists EDGE before PPLY.
  const auto dir = testing::Directory(bytes);
  size_t ppl = 0, edg = 0;
  for (size_t i = 0; i < dir.size(); ++i) {
    if (dir[i].tag == "PPLY") ppl = i;
    if (dir[i].tag == "EDGE") edg = i;
  }
  std::memcpy(bytes.data() + testing::kHeaderSize + ppl * testing::kEntrySize, "EDGE", 4);
  std::memcpy(bytes.data() + testing::kHeaderSize + edg * testing::kEntrySize, "PPLY", 4);
  Reseal(&bytes);
  const LoadResult r = Parse(bytes);
  EXPECT_EQ(r.status, LoadStatus::kBadDirectory) << r.message;
  EXPECT_NE(r.message.find("expected PPLY"), std::string::npos) << r.message;
}

// Each invariant below is checked by the reader; the writer runs the reader,
// so serializing a violating artifact fails with the reader's message.
std::string WriteError(const Artifact& a) {
  std::vector<unsigned char> bytes;
  std::string error;
  EXPECT_FALSE(SerializeArtifact(a, &bytes, &error));
  return error;
}

TEST(FormatTest, GraspKindMustMatchItsPrimitive) {
  Artifact a = MakeMinimalArtifact();
  a.grasps[0].primitive = 0;  // a cylinder-side grasp on the plane
  EXPECT_NE(WriteError(a).find("cylinder_side grasp on a plane"), std::string::npos);
}

// The same bytes, tagged as a file of another minor version (checksums
// recomputed), parsed: what an older file holding them would give.
LoadResult ParseAsMinor(std::vector<unsigned char> bytes, uint16_t minor) {
  testing::Put<uint16_t>(&bytes, testing::kOffMinor, minor);
  Reseal(&bytes);
  return Parse(bytes);
}

// Format 1.1 added tilted cylinder side grasps (the third parameter): a 1.0
// file has none, a tilt is below 90 degrees either way, and the key names it.
TEST(FormatTest, ATiltedSideGraspIsRefusedInAFormat10FileAndKeyedByItsTilt) {
  Artifact a = MakeMinimalArtifact();
  const std::string untilted = a.grasps[0].Key();
  a.grasps[0].parameters.z() = M_PI / 6;
  EXPECT_EQ(a.grasps[0].Key(), untilted + "/tilt=+30.0");
  const std::vector<unsigned char> bytes = Serialize(a);
  ASSERT_TRUE(Parse(bytes)) << "a 1.1 reader reads its own tilts";
  const LoadResult r = ParseAsMinor(bytes, 0);
  EXPECT_EQ(r.status, LoadStatus::kBadValue);
  EXPECT_NE(r.message.find("tilted cylinder side grasp in a format 1.0 file"), std::string::npos) << r.message;
  a.grasps[0].parameters.z() = M_PI / 2;
  EXPECT_NE(WriteError(a).find("tilt must be in (-90, 90) degrees"), std::string::npos);
}

// Format 1.2 added tilted cylinder end grasps (their third parameter): a 1.1
// file has none, a tilt is below 90 degrees either way, and the key names it.
TEST(FormatTest, ATiltedEndGraspIsRefusedInAFormat11FileAndKeyedByItsTilt) {
  Artifact a = MakeMinimalArtifact();
  Grasp& end = a.grasps[0];
  end.kind = GraspKind::kCylinderEnd;
  end.parameters = Eigen::Vector3d(1, 0, 0);
  const std::string axial = end.Key();
  EXPECT_EQ(axial, "cylinder_end/p1/end=+1/roll=0.0");
  EXPECT_FALSE(end.Tilted());
  end.parameters.z() = -M_PI / 4;
  EXPECT_TRUE(end.Tilted());
  EXPECT_EQ(end.Key(), axial + "/tilt=-45.0");
  const std::vector<unsigned char> bytes = Serialize(a);
  ASSERT_TRUE(Parse(bytes)) << "a 1.2 reader reads its own tilts";
  const LoadResult r = ParseAsMinor(bytes, 1);
  EXPECT_EQ(r.status, LoadStatus::kBadValue);
  EXPECT_NE(r.message.find("tilted cylinder end grasp in a format 1.1 file (end grasp tilts came with 1.2)"), std::string::npos)
      << r.message;
  EXPECT_NE(ParseAsMinor(bytes, 0).message.find("in a format 1.0 file (end grasp tilts came with 1.2)"),
            std::string::npos);
  end.parameters.z() = -M_PI / 2;
  EXPECT_NE(WriteError(a).find("end grasp's tilt must be in (-90, 90) degrees"), std::string::npos);
  end.parameters = Eigen::Vector3d(0.3, 0, 0);
  EXPECT_NE(WriteError(a).find("end must be +1 or -1"), std::string::npos);
}

TEST(FormatTest, PreGraspMustBeTheStandoffBehindTheGrasp) {
  Artifact a = MakeMinimalArtifact();
  a.grasps[1].X_OPre = a.grasps[1].X_OG * Eigen::Translation3d(0, 0, -0.05);
  EXPECT_NE(WriteError(a).find("X_OPre is not X_OG moved back"), std::string::npos);
}

TEST(FormatTest, PolygonMustBeConvexAndCounterClockwise) {
  Artifact a = MakeMinimalArtifact();
  std::reverse(a.primitives[0].polygon.begin(), a.primitives[0].polygon.end());
  EXPECT_NE(WriteError(a).find("polygon"), std::string::npos);
  a = MakeMinimalArtifact();
  a.primitives[0].polygon.insert(a.primitives[0].polygon.begin() + 2, Eigen::Vector2d(0.0, 0.0));  // a dent
  EXPECT_NE(WriteError(a).find("not convex"), std::string::npos);
}

TEST(FormatTest, MetaValuesMustBeUtf8) {
  Artifact a = MakeMinimalArtifact();
  a.meta.emplace_back("note", std::string("caf\xC3", 4));  // cut-off two-byte sequence
  EXPECT_NE(WriteError(a).find("not UTF-8"), std::string::npos);
  a = MakeMinimalArtifact();
  a.meta.emplace_back("note", "Greifer \xC3\xBC\xE2\x9C\x93");
  std::vector<unsigned char> bytes;
  std::string error;
  EXPECT_TRUE(SerializeArtifact(a, &bytes, &error)) << error;
}

TEST(FormatTest, DiscreteSymmetryMustBeAWholeTurnInOrderSteps) {
  Artifact a = MakeMinimalArtifact();
  Symmetry s;
  s.kind = SymmetryKind::kDiscreteRotation;
  s.axis = Eigen::Vector3d::UnitX();
  s.order = 4;
  s.angle = 1.5 * M_PI;  // 270 degrees: three quarter turns, fine
  a.symmetries.push_back(s);
  std::vector<unsigned char> bytes;
  std::string error;
  EXPECT_TRUE(SerializeArtifact(a, &bytes, &error)) << error;
  a.symmetries.back().angle = 1.0;
  EXPECT_NE(WriteError(a).find("not a whole turn"), std::string::npos);
}

// The review's reproduction: an otherwise valid artifact whose symmetries
// made Pick build ~23 million candidates before any check.
TEST(FormatTest, SymmetriesAndGraspCopiesThatExplodeTheWorkAreRefused) {
  Artifact a = MakeMinimalArtifact();
  a.symmetries.clear();
  Symmetry s;
  s.kind = SymmetryKind::kDiscreteRotation;
  s.axis = Eigen::Vector3d::UnitZ();
  s.order = 1000;
  s.angle = 2 * M_PI / 1000;
  for (int i = 0; i < 23; ++i) a.symmetries.push_back(s);
  EXPECT_NE(WriteError(a).find("order in [2, 60]"), std::string::npos) << WriteError(a);
  // 59 non-identity elements of order up to 60 are a group's worth: fine.
  for (Symmetry& y : a.symmetries) y.order = 60, y.angle = 2 * M_PI / 60;
  while (a.symmetries.size() < 59) a.symmetries.push_back(a.symmetries.back());
  std::vector<unsigned char> bytes;
  std::string error;
  EXPECT_TRUE(SerializeArtifact(a, &bytes, &error)) << error;
  a.symmetries.push_back(a.symmetries.back());
  EXPECT_NE(WriteError(a).find("60 discrete and 0 continuous symmetries, at most 59 and 3"), std::string::npos)
      << WriteError(a);
  // 60 poses x 1700 grasps = 102 000 grasp copies.
  a.symmetries.pop_back();
  const Grasp g = a.grasps[0];
  while (a.grasps.size() < 1700) a.grasps.push_back(g);
  EXPECT_NE(WriteError(a).find("1700 grasps in 60 symmetric poses make 102000 grasp copies, at most 100000"),
            std::string::npos)
      << WriteError(a);
}

TEST(FormatTest, EdgeEndpointsAreOrderedByType) {
  Artifact a = MakeMinimalArtifact();
  std::swap(a.primitives[0], a.primitives[1]);  // cylinder now p0, plane p1: edge p0-p1 is cylinder-plane
  for (auto& g : a.grasps) g.primitive = 0;
  EXPECT_NE(WriteError(a).find("type of a must not exceed type of b"), std::string::npos);
}

// The minimal artifact written to `path` and loaded from it.
std::shared_ptr<const LoadedArtifact> WriteAndLoad(const std::string& path) {
  std::string error;
  EXPECT_TRUE(WriteArtifactFile(path, MakeMinimalArtifact(), &error)) << error;
  std::shared_ptr<const LoadedArtifact> loaded;
  EXPECT_TRUE(LoadedArtifact::Open(path, {}, &loaded));
  return loaded;
}

TEST(LoadedArtifactTest, OpensAFileAndReportsMissingOnes) {
  const std::string path = testing::TempDir() + "/m.graspdb";
  std::shared_ptr<const LoadedArtifact> loaded = WriteAndLoad(path);
  ASSERT_NE(loaded, nullptr);
  EXPECT_EQ(loaded->view().Meta("name"), "test_object");
  EXPECT_EQ(loaded->view().surface.size(), 4u);
  EXPECT_NEAR(loaded->view().distance_grid.SignedDistance(Eigen::Vector3d(0, -0.03, -0.01)), -0.01, 1e-6);
  EXPECT_EQ(loaded->view().distance_grid.SignedDistance(Eigen::Vector3d(std::nan(""), 0, 0)), INFINITY);

  const LoadResult missing = LoadedArtifact::Open(path + ".nope", {}, &loaded);
  EXPECT_EQ(missing.status, LoadStatus::kCannotOpen);
  EXPECT_NE(missing.message.find(".nope"), std::string::npos);
  const LoadResult directory = LoadedArtifact::Open("/tmp", {}, &loaded);
  EXPECT_EQ(directory.status, LoadStatus::kCannotOpen);
}

// The runtime keeps a loaded artifact for hours while tools may rewrite the
// file: overwriting it in place or truncating it must not change what was
// loaded (a MAP_PRIVATE mapping showed the new bytes, and SIGBUS after a
// truncation).
TEST(LoadedArtifactTest, RewritingOrTruncatingTheFileLaterChangesNothingLoaded) {
  const std::string path = testing::TempDir() + "/rewritten.graspdb";
  const std::shared_ptr<const LoadedArtifact> loaded = WriteAndLoad(path);
  ASSERT_NE(loaded, nullptr);
  std::string error;
  const std::string before = testing::ReadFile(path);
  // In place: the same inode, every byte but the first flipped.
  {
    std::string flipped = before;
    for (size_t i = 1; i < flipped.size(); ++i) flipped[i] = char(~flipped[i]);
    const int fd = ::open(path.c_str(), O_WRONLY);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::pwrite(fd, flipped.data(), flipped.size(), 0), ssize_t(flipped.size()));
    ::close(fd);
  }
  EXPECT_EQ(loaded->view().Meta("name"), "test_object");
  EXPECT_EQ(loaded->view().surface.size(), 4u);
  ASSERT_EQ(::truncate(path.c_str(), 0), 0);
  // Every stored value is still readable and the same.
  EXPECT_NEAR(loaded->view().distance_grid.SignedDistance(Eigen::Vector3d(0, -0.03, -0.01)), -0.01, 1e-6);
  Artifact copy = loaded->view().ToArtifact();
  std::vector<unsigned char> again;
  ASSERT_TRUE(SerializeArtifact(copy, &again, &error)) << error;
  EXPECT_EQ(std::string(again.begin(), again.end()), before);
}

}  // namespace
}  // namespace graspdb::schema

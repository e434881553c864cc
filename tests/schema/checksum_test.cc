// CRC-32C: known answer and agreement of the hardware and table paths.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "graspdb/schema/checksum.h"

namespace graspdb::schema {
namespace {

TEST(Crc32cTest, MatchesTheStandardCheckValue) {
  const std::string check = "123456789";
  EXPECT_EQ(Crc32c(check.data(), check.size()), 0xE3069283u);
  EXPECT_EQ(detail::Crc32cPortable(check.data(), check.size()), 0xE3069283u);
  EXPECT_EQ(Crc32c(nullptr, 0), 0u);
}

TEST(Crc32cTest, HardwareAndTablePathsAgreeOnEveryLengthAndAlignment) {
  std::mt19937 rng(7);
  std::vector<unsigned char> data(4096 + 16);
  for (auto& b : data) b = static_cast<unsigned char>(rng());
  for (size_t offset = 0; offset < 8; ++offset)
    for (size_t length : {0u, 1u, 7u, 8u, 9u, 63u, 64u, 1000u, 4096u})
      EXPECT_EQ(Crc32c(data.data() + offset, length), detail::Crc32cPortable(data.data() + offset, length))
          << "offset " << offset << " length " << length;
}

TEST(Crc32cTest, ContinuesAcrossChunks) {
  const std::string text = "shape primitives in a transport box";
  const uint32_t whole = Crc32c(text.data(), text.size());
  const uint32_t first = Crc32c(text.data(), 10);
  EXPECT_EQ(Crc32c(text.data() + 10, text.size() - 10, first), whole);
}

}  // namespace
}  // namespace graspdb::schema

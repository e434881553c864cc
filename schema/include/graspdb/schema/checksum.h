// CRC-32C (Castagnoli), the per-section checksum of the artifact format.
#pragma once

#include <cstddef>
#include <cstdint>

namespace graspdb::schema {

// CRC-32C of `size` bytes, continuing from `crc` (0 to start). Uses the SSE4.2
// instruction where the CPU has it, a table otherwise; both give equal values.
uint32_t Crc32c(const void* data, std::size_t size, uint32_t crc = 0);

namespace detail {
// The table-driven path alone, so tests can check both paths agree.
uint32_t Crc32cPortable(const void* data, std::size_t size, uint32_t crc = 0);
}  // namespace detail

}  // namespace graspdb::schema

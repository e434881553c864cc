// Elapsed time in seconds, as every library reports its stages' times (the
// one helper for it; std only, like the rest of graspdb::schema).
#pragma once

#include <chrono>

namespace graspdb {

using Clock = std::chrono::steady_clock;

// Seconds from `since` to now.
inline double SecondsSince(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

}  // namespace graspdb

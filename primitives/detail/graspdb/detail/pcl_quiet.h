// Mutes PCL's console for a scope. PCL reports expected outcomes (a PCD
// file with no points, an ICP that found too few correspondences) on
// stderr; graspdb turns them into statuses and its callers' log instead.
//
// The level is one process-wide variable that PCL reads without a lock.
// Saving and restoring it in every scope raced between threads (issue 15:
// one thread's restore under another's read, and a restore of a level
// another scope had set). Now it is written only when the first scope opens
// and when the last one closes, under one mutex; the scopes in between
// change nothing. While any graspdb scope is open, PCL messages of every
// thread in the process are muted.
#pragma once

#include <mutex>

#include <pcl/console/print.h>

namespace graspdb::detail {

class ScopedPclQuiet {
 public:
  ScopedPclQuiet() {
    Shared& s = State();
    const std::lock_guard<std::mutex> lock(s.mutex);
    if (s.open++ == 0) {
      s.saved = pcl::console::getVerbosityLevel();
      pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    }
  }
  ~ScopedPclQuiet() {
    Shared& s = State();
    const std::lock_guard<std::mutex> lock(s.mutex);
    if (--s.open == 0) pcl::console::setVerbosityLevel(s.saved);
  }
  ScopedPclQuiet(const ScopedPclQuiet&) = delete;
  ScopedPclQuiet& operator=(const ScopedPclQuiet&) = delete;

 private:
  struct Shared {
    std::mutex mutex;
    int open = 0;  // scopes open now, on all threads
    pcl::console::VERBOSITY_LEVEL saved = pcl::console::L_INFO;
  };
  // One per process: an inline function's static is unique across the
  // shared libraries that include this header (recognition and io).
  static Shared& State() {
    static Shared shared;
    return shared;
  }
};

}  // namespace graspdb::detail

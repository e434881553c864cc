// Mutes PCL's console for a scope. PCL reports expected outcomes (a PCD
// file with no points, an ICP that found too few correspondences) on
// stderr; graspdb turns them into statuses and its callers' log instead.
// The level is process-wide: PCL messages of another thread may be muted
// for that moment.
#pragma once

#include <pcl/console/print.h>

namespace graspdb::detail {

class ScopedPclQuiet {
 public:
  ScopedPclQuiet() : saved_(pcl::console::getVerbosityLevel()) {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  }
  ~ScopedPclQuiet() { pcl::console::setVerbosityLevel(saved_); }
  ScopedPclQuiet(const ScopedPclQuiet&) = delete;
  ScopedPclQuiet& operator=(const ScopedPclQuiet&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL saved_;
};

}  // namespace graspdb::detail

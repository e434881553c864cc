// Shared by the benchmarks' command lines.
#pragma once

#include <cstring>

namespace graspdb::bench {

// Removes `flag` from argv if it is there (so the pairwise option parsers
// never see it) and says whether it was.
inline bool TakeFlag(int* argc, char** argv, const char* flag) {
  bool found = false;
  int kept = 1;
  for (int i = 1; i < *argc; ++i) {
    if (!std::strcmp(argv[i], flag))
      found = true;
    else
      argv[kept++] = argv[i];
  }
  *argc = kept;
  return found;
}

}  // namespace graspdb::bench

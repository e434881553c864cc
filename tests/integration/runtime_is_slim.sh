#!/usr/bin/env bash
# What a robot links, graspdb::runtime (recognition + grasping), must load no
# mesh importer, compiler, VTK, MuJoCo, report or io library, directly or
# through another library.
#   runtime_is_slim.sh LIBRARY...
set -euo pipefail
forbidden='assimp|graspdb_compiler|graspdb_io|graspdb_report|graspdb_sim|libvtk|mujoco|libpcl_io|libpng'
status=0
for lib in "$@"; do
  needed=$(readelf -d "$lib")
  grep -q NEEDED <<<"$needed" || { echo "$lib: readelf shows no dynamic section"; exit 1; }
  if bad=$(ldd "$lib" | grep -E "$forbidden"); then
    echo "$(basename "$lib") loads what the runtime must not:"
    echo "$bad"
    status=1
  fi
done
((status == 0)) && echo "runtime is slim: $(for l in "$@"; do basename "$l"; done | tr '\n' ' ')"
exit $status

#!/usr/bin/env bash
# Installs graspdb into a scratch prefix, builds tests/cmake_export against
# it, runs the consumer (load; with a simulator, also detect and pick on a
# simulated scan in one library call), and checks that graspdb_add_model
# rebuilds exactly when the mesh, the gripper or the options change. Works
# for shared and static builds, with or without the simulator.
#   cmake_export_test.sh BUILD_DIR SOURCE_DIR WORK_DIR CXX [GRASPSIM]
set -euo pipefail
build=$1 src=$2 work=$3 cxx=$4 graspsim=${5:-}
rm -rf "$work" && mkdir -p "$work/inputs"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
# The consumer compiles its own copies, so this test can touch them.
cp "$src/models/objects/dumbbell.stl" "$src/models/grippers/parallel_jaw.json" "$work/inputs/"

configure() {
  cmake -S "$src/tests/cmake_export" -B "$work/consumer" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" \
        -DCMAKE_PREFIX_PATH="$prefix" -DINPUTS="$work/inputs" "$@" >"$work/configure.log"
}
build() { cmake --build "$work/consumer" >"$work/build.log"; }
mtime() { stat -c %.9Y "$work/consumer/dumbbell.graspdb"; }

configure -DCONSUMER_SAMPLES=20000
build
"$work/consumer/robot_app" | tee "$work/run.log"
grep -q "^loaded dumbbell: 3 primitives" "$work/run.log"
if [[ -n $graspsim ]]; then
  # A scan of a simulated pile of dumbbells, made by this build's simulator.
  "$graspsim" scene --objects dumbbell:3 --seed 4 -o "$work/scene" >"$work/scene.log"
  "$work/consumer/robot_app" "$work/scene/scan.pcd" "$prefix/share/graspdb/models/robots/iiwa14_graspdb.urdf" |
    tee "$work/run.log"
  grep -Eq "^detected [1-9][0-9]* objects; pick: ok dumbbell by .*, 5 segments, 3 gripper commands" "$work/run.log"
fi

t0=$(mtime); build; [[ $(mtime) == "$t0" ]] || { echo "rebuilt with nothing changed"; exit 1; }
sleep 1; touch "$work/inputs/parallel_jaw.json"; build
t1=$(mtime); [[ $t1 != "$t0" ]] || { echo "not rebuilt after the gripper changed"; exit 1; }
sleep 1; touch "$work/inputs/dumbbell.stl"; build
t2=$(mtime); [[ $t2 != "$t1" ]] || { echo "not rebuilt after the mesh changed"; exit 1; }
sleep 1; configure -DCONSUMER_SAMPLES=25000; build
t3=$(mtime); [[ $t3 != "$t2" ]] || { echo "not rebuilt after an option changed"; exit 1; }
sleep 1; touch "$prefix/bin/graspc"; build
t4=$(mtime); [[ $t4 != "$t3" ]] || { echo "not rebuilt after graspc changed"; exit 1; }

# pkg-config: what a robot links, for a build without CMake.
export PKG_CONFIG_PATH=$(dirname "$(find "$prefix" -name graspdb-runtime.pc)")
cat >"$work/pc.cc" <<'CC'
#include "graspdb/grasping/pick.h"
int main() { return graspdb::grasping::DefaultPickWorld(7).q_start.size() == 7 ? 0 : 1; }
CC
# shellcheck disable=SC2046
"$cxx" -std=c++17 "$work/pc.cc" -o "$work/pc" $(pkg-config --cflags --libs --static graspdb-runtime) \
  "-Wl,-rpath,$(pkg-config --variable=libdir graspdb-runtime)"
"$work/pc"
echo "cmake_export: consumer built and ran; rebuilds follow mesh, gripper, options and compiler; pkg-config links"

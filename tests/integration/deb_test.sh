#!/usr/bin/env bash
# The Debian package of a build (cpack -G DEB) installs on this machine
# (apt resolves its dependencies from Debian's archive), and a consumer
# builds against it with find_package(graspdb) and with pkg-config, and runs.
# The package is removed again at the end. Needs root or sudo, like setup.sh.
#   deb_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work/inputs"
sudo_cmd=()
[[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)

(cd "$build" && cpack -G DEB >"$work/cpack.log") || { cat "$work/cpack.log"; exit 1; }
deb=$(realpath "$build"/graspdb_*.deb)
echo "deb_test: $(basename "$deb"), $(du -h "$deb" | cut -f1); depends: $(dpkg-deb -f "$deb" Depends | cut -c1-200)"
# What a robot installs: no simulator, report viewer or MuJoCo in it.
if dpkg-deb -c "$deb" | grep -E "graspdb_sim|graspdb_report|graspsim|mujoco"; then
  echo "deb_test: the robot package holds the simulator or the reports"; exit 1
fi
remove() { "${sudo_cmd[@]}" dpkg -r graspdb >/dev/null 2>&1 || true; }
trap remove EXIT
remove
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "$deb" >"$work/install.log" 2>&1 ||
  { cat "$work/install.log"; exit 1; }
dpkg -s graspdb | grep -q "^Status: install ok installed"

# The installed tools run and find the installed data.
/usr/bin/graspc --version
/usr/bin/grasprt --version
/usr/bin/graspc verify /usr/share/graspdb/databases/can.graspdb

# find_package(graspdb) from /usr: compile a model with the installed graspc, link the runtime.
cp "$src/models/objects/dumbbell.stl" "$src/models/grippers/parallel_jaw.json" "$work/inputs/"
cmake -S "$src/tests/cmake_export" -B "$work/consumer" -G Ninja -DINPUTS="$work/inputs" >"$work/configure.log"
cmake --build "$work/consumer" >"$work/build.log" || { cat "$work/build.log"; exit 1; }
"$work/consumer/robot_app" | tee "$work/run.log"
grep -q "^loaded dumbbell: 3 primitives" "$work/run.log"

# pkg-config graspdb-runtime.
cat >"$work/pc.cc" <<'CC'
#include "graspdb/grasping/pick.h"
int main() { return graspdb::grasping::DefaultPickWorld(7).q_start.size() == 7 ? 0 : 1; }
CC
# shellcheck disable=SC2046
c++ -std=c++17 "$work/pc.cc" -o "$work/pc" $(pkg-config --cflags --libs graspdb-runtime)
"$work/pc"
echo "deb_test: installed, consumer built with CMake and pkg-config, ran; removed"

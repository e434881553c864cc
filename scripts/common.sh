# Shared by demo.sh and test.sh: install what is missing, configure, build.
# Sourced, not run.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$repo/scripts/setup.sh"

# ccache keyed on paths relative to the checkout, so a fresh clone (CI) reuses
# what another clone on the same machine compiled.
export CCACHE_BASEDIR="$repo" CCACHE_NOHASHDIR=1

# configure BUILD_DIR [cmake options...]: quiet unless it fails.
configure() {
  local dir=$1; shift
  local launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  mkdir -p "$dir"
  cmake -S "$repo" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" "$@" >"$dir/configure.log" 2>&1 ||
    { cat "$dir/configure.log"; return 1; }
}

# build BUILD_DIR [targets...]: prints only what fails.
build() {
  local dir=$1; shift
  local targets=()
  (($#)) && targets=(--target "$@")
  cmake --build "$dir" -j "$(nproc)" "${targets[@]}" >"$dir/build.log" 2>&1 ||
    { grep -E -A12 "error|FAILED" "$dir/build.log" | head -80; echo "build failed: see $dir/build.log"; return 1; }
}

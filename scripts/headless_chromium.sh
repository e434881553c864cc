#!/usr/bin/env bash
# Debian's chromium, headless, with WebGL on SwiftShader (no GPU here), at the
# size the reports' screenshots and browser tests use. The profile goes to
# $GRASPDB_CHROMIUM_PROFILE (default: a fresh temporary directory).
#   scripts/headless_chromium.sh [chromium options...] URL
set -euo pipefail
profile=${GRASPDB_CHROMIUM_PROFILE:-}
if [[ -z $profile ]]; then
  profile=$(mktemp -d)
  trap 'rm -rf "$profile"' EXIT
fi
chromium --headless --no-sandbox --disable-gpu --use-angle=swiftshader --enable-unsafe-swiftshader \
  --window-size=1400,900 --virtual-time-budget=15000 --user-data-dir="$profile" "$@"

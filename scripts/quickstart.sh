#!/usr/bin/env bash
# The README's two commands:
#   scripts/quickstart.sh demo   set up, build, run the main job on the embedded default data
#   scripts/quickstart.sh test   set up, build, run the whole test suite
set -euo pipefail
cd "$(dirname "$0")/.."
what="${1:-demo}"
jobs="${STICKBOT_JOBS:-$(nproc)}"

scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$jobs"

case "$what" in
  demo) exec build/stickbot demo --out demo ;;
  test) exec ctest --test-dir build --output-on-failure -j "$jobs" ;;
  *) echo "usage: scripts/quickstart.sh demo|test" >&2; exit 2 ;;
esac

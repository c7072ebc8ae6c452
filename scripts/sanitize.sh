#!/usr/bin/env bash
# Debug build with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/, then every test
# except the slow learning tests (named *Slow*), which take minutes under the sanitizers.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${STICKBOT_JOBS:-$(nproc)}"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DSTICKBOT_SANITIZE=ON -DSTICKBOT_BENCH=OFF >/dev/null
cmake --build build-asan -j "$jobs"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Also left out: tests whose point is wall-clock behaviour or volume, which a Debug + ASan build
# (~40 ms per IK frame) cannot meet: input-silence timing and the 100,000-frame property test.
ctest --test-dir build-asan --output-on-failure -j "$jobs" -E 'Slow|SilenceOnALivePipe|HundredThousandAdversarialFrames'

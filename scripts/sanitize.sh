#!/usr/bin/env bash
# Builds the test suite with AddressSanitizer + UndefinedBehaviorSanitizer (gcc or
# clang, RelWithDebInfo at -O1) in build-asan and runs ctest there (with it the
# assimp importer corpus, lrc_assimp_corpus, through the sanitized lrc-bake).
#   scripts/sanitize.sh [ctest args...]
# Env: LRC_ASAN_JOBS (ninja -j, default 2), LRC_ASAN_BUILD (default build-asan),
#      LRC_SOAK_FRAMES (default here 3000: the soak test is slow under ASan).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LRC_ASAN_BUILD:-$root/build-asan}"
jobs="${LRC_ASAN_JOBS:-2}"
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DLRC_BUILD_DEMO=OFF -DLRC_BUILD_BENCH=OFF -DLRC_BUILD_TESTS=ON
fi
ninja -C "$build" -j"$jobs"
export LRC_SOAK_FRAMES="${LRC_SOAK_FRAMES:-3000}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
cd "$build"
ctest --output-on-failure "$@"

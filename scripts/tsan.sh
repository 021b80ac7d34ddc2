#!/usr/bin/env bash
# ThreadSanitizer stage: builds only the runtime and the thread tests
# (tests/threads/test_concurrent_jobs.cpp: several PoseJobs on one shared asset,
# per-thread workspaces; tests/threads/test_split_threads.cpp: one instance's ROIs
# solved concurrently through PoseJob::solve_roi in one workspace) with clang
# -fsanitize=thread in build-tsan, and runs them.
# Any data race the jobs make fails the stage (halt_on_error). About a minute.
#   scripts/tsan.sh
# Env: LRC_TSAN_BUILD (default build-tsan), LRC_TSAN_JOBS (ninja -j, default 2).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${LRC_TSAN_BUILD:-$root/build-tsan}"
jobs="${LRC_TSAN_JOBS:-2}"
san="-fsanitize=thread -fno-omit-frame-pointer"
if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" \
    -DLRC_WARNINGS_AS_ERRORS=ON -DLRC_BUILD_OFFLINE=OFF -DLRC_BUILD_TOOLS=OFF -DLRC_BUILD_DEMO=OFF \
    -DLRC_BUILD_BENCH=OFF -DLRC_BUILD_TESTS=ON -DLRC_INSTALL=OFF
fi
ninja -C "$build" -j"$jobs" lrc_thread_tests
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}"
"$build/tests/lrc_thread_tests" --no-intro=true --force-colors=false
echo "tsan: concurrent jobs on one shared asset ran clean under ThreadSanitizer"

#!/usr/bin/env bash
# The full test job (README's test command; .ci/run calls it): release build with
# warnings as errors and the doctest/CTest suite, the runtime consumer projects,
# then (unless LRC_QUICK=1) the sanitizer build and the fuzzers.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${LRC_JOBS:-$(nproc)}
build=${LRC_BUILD_DIR:-build}

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLRC_WARNINGS_AS_ERRORS=ON
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j 1

if [[ -x tests/consumer/run.sh ]]; then bash tests/consumer/run.sh "$build"; fi
if [[ ${LRC_QUICK:-0} == 1 ]]; then exit 0; fi
if [[ -x scripts/sanitize.sh ]]; then bash scripts/sanitize.sh; fi
if [[ -x scripts/run-fuzzers.sh ]]; then bash scripts/run-fuzzers.sh "${LRC_FUZZ_SECONDS:-60}"; fi
